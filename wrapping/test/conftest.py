"""Fixtures of the discinterp tests: the command-line tools built beside the package, and
phantoms written by DiscGuidedInterpolationPhantom.

CTest sets DGI_CLI, DGI_PHANTOM and PYTHONPATH; by hand, from the repository root:
    PYTHONPATH=build/python /usr/bin/python3 -m pytest wrapping/test -q
"""

import os
import pathlib
import subprocess

import pytest

REPOSITORY = pathlib.Path(__file__).resolve().parents[2]


def _tool(variable, name):
    path = pathlib.Path(os.environ.get(variable, REPOSITORY / "build" / "bin" / name))
    if not path.is_file():
        raise RuntimeError(f"{name} not found at {path}: build it, or set {variable}")
    return str(path)


@pytest.fixture(scope="session")
def cli():
    """Runs DiscGuidedInterpolation; returns the CompletedProcess (stdout, stderr as text)."""
    path = _tool("DGI_CLI", "DiscGuidedInterpolation")

    def run(*args, check=True):
        result = subprocess.run([path, *map(str, args)], capture_output=True, text=True, timeout=120)
        if check and result.returncode != 0:
            raise AssertionError(f"DiscGuidedInterpolation {' '.join(map(str, args))} failed: {result.stderr}")
        return result

    return run


@pytest.fixture(scope="session")
def phantom(tmp_path_factory):
    """phantom(shape, size, every, axis=2, spacing=1) -> (truth path, sparse path), cached."""
    path = _tool("DGI_PHANTOM", "DiscGuidedInterpolationPhantom")
    folder = tmp_path_factory.mktemp("phantoms")
    made = {}

    def make(shape, size, every, axis=2, spacing=1):
        key = (shape, size, every, axis, spacing)
        if key not in made:
            stem = folder / f"{shape}-{size}-{every}-{axis}-{spacing}"
            truth, sparse = f"{stem}-truth.nrrd", f"{stem}-sparse.nrrd"
            subprocess.run([path, "--shape", shape, "--size", str(size), "--every", str(every), "--axis", str(axis),
                            "--spacing", str(spacing), truth, sparse], check=True, capture_output=True, timeout=120)
            made[key] = (truth, sparse)
        return made[key]

    return make


@pytest.fixture(scope="session")
def fan(tmp_path_factory):
    """fan(shape, size, count) -> (truth path, folder with sections.txt, section00.nrrd ...,
    fan.seq.mha): the phantom cut exactly by a fan of planes (--fan), cached."""
    path = _tool("DGI_PHANTOM", "DiscGuidedInterpolationPhantom")
    folder = tmp_path_factory.mktemp("fans")
    made = {}

    def make(shape, size, count):
        key = (shape, size, count)
        if key not in made:
            stem = folder / f"{shape}-{size}-{count}"
            truth, sections = f"{stem}-truth.nrrd", stem
            subprocess.run([path, "--shape", shape, "--size", str(size), "--fan", str(count), truth, str(sections)],
                           check=True, capture_output=True, timeout=120)
            made[key] = (truth, sections)
        return made[key]

    return make


@pytest.fixture(scope="module")
def ybranch(phantom):
    """The y-branch phantom (48^3, every 4th slice along ITK axis 2): (array, spacing, origin, direction, path)."""
    import discinterp

    _, sparse = phantom("y-branch", 48, 4)
    return (*discinterp.read_image(sparse), sparse)
