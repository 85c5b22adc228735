"""memory_limit_mb: the command line's --memory-limit MB in discinterp (refused runs raise
ValueError with the command line's message, naming the keyword)."""

import pathlib
import re

import numpy as np
import pytest

import discinterp

from dgi_test_helpers import cli_message

REFUSAL = r"^this run needs about [0-9.]+ (KB|MB|GB) \(.*\), above the memory limit of 1\.0 MB \(memory_limit_mb\)$"


@pytest.fixture(scope="module")
def fan_sections(fan):
    truth, folder = fan("y-branch", 48, 8)
    return discinterp.read_image(truth), discinterp.read_sections(pathlib.Path(folder) / "sections.txt")


def test_interpolate_and_surface_refuse_a_run_above_the_limit(ybranch):
    array, spacing, origin, direction, _ = ybranch
    for run in (discinterp.interpolate, discinterp.surface):
        with pytest.raises(ValueError) as error:
            run(array, spacing, origin, direction, memory_limit_mb=1)
        assert re.match(REFUSAL, str(error.value)), str(error.value)


def test_sections_refuse_a_run_above_the_limit(fan_sections):
    reference, sections = fan_sections
    for run in (discinterp.interpolate_sections, discinterp.surface_sections):
        with pytest.raises(ValueError) as error:
            run(sections, reference=reference, memory_limit_mb=1)
        assert re.match(REFUSAL, str(error.value)), str(error.value)


def test_float_maps_count_the_package_copy(ybranch):
    array, spacing, origin, direction, _ = ybranch
    with pytest.raises(ValueError, match=r"copies [0-9.]+ (KB|MB)\), above the memory limit of 1\.0 MB"):
        discinterp.interpolate(array.astype(np.float32), spacing, origin, direction, memory_limit_mb=1)


def test_refusal_has_the_command_line_message(ybranch, cli, tmp_path):
    # The same sentence; the command line names its option (and counts its own resident memory).
    array, spacing, origin, direction, sparse = ybranch
    message = cli_message(cli(sparse, tmp_path / "dense.nrrd", "--surface", tmp_path / "s.vtk", "--memory-limit", "1",
                              check=False))
    with pytest.raises(ValueError) as error:
        discinterp.surface(array, spacing, origin, direction, memory_limit_mb=1)
    pattern = r"this run needs about [0-9.]+ (KB|MB|GB)( \(.*\))?, above the memory limit of 1\.0 MB \({}\)$"
    assert re.search(pattern.format("--memory-limit MB"), message), message
    assert re.match(pattern.format("memory_limit_mb"), str(error.value)), str(error.value)
    assert not list(tmp_path.iterdir())


def test_a_run_within_the_limit_is_unchanged(ybranch, fan_sections):
    array, spacing, origin, direction, _ = ybranch
    expected = discinterp.interpolate(array, spacing, origin, direction)
    for limit in (None, 0, 4096):
        assert np.array_equal(discinterp.interpolate(array, spacing, origin, direction, memory_limit_mb=limit),
                              expected)
    reference, sections = fan_sections
    dense, _ = discinterp.interpolate_sections(sections, reference=reference)
    assert np.array_equal(discinterp.interpolate_sections(sections, reference=reference, memory_limit_mb=4096)[0],
                          dense)
    surfaces = discinterp.surface_sections(sections, reference=reference, memory_limit_mb=4096)
    assert surfaces and all(s.closed for s in surfaces.values())


@pytest.mark.parametrize("value, error, message", [
    (-5, ValueError, "memory_limit_mb must be a number of megabytes between 1 and 2\\^40, or None \\(or 0\\) for 80% "
                     "of the physical memory; got -5"),
    (2 ** 41, ValueError, "memory_limit_mb must be a number of megabytes between 1 and 2\\^40"),
    (2 ** 70, ValueError, "memory_limit_mb .* is out of range"),
    (1.5, TypeError, "memory_limit_mb must be an integer; got 1.5"),
    ("lots", TypeError, "memory_limit_mb must be an integer; got 'lots'"),
])
def test_bad_limits(ybranch, value, error, message):
    array, spacing, origin, direction, _ = ybranch
    with pytest.raises(error, match=message):
        discinterp.interpolate(array, spacing, origin, direction, memory_limit_mb=value)
