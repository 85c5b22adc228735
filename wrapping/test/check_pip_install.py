"""discinterp installs like a Python package: pip into a venv (with the system's numpy), known to
pip and importlib.metadata, uninstalled by pip; and `python3 -m build` makes a wheel holding the
package. The C++ module comes from an existing CMake build (DGI_CMAKE_BUILD_DIR, see setup.py),
so that this check does not compile the project a second time.

    python3 check_pip_install.py SOURCE_DIR CMAKE_BUILD_DIR VERSION
"""

import os
import pathlib
import subprocess
import sys
import tempfile
import zipfile

source, build, version = sys.argv[1], sys.argv[2], sys.argv[3]
env = dict(os.environ, DGI_CMAKE_BUILD_DIR=build, PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_INDEX="1")
env.pop("PYTHONPATH", None)  # the venv must find discinterp where pip put it, not in the build tree


def run(*args, **kw):
    r = subprocess.run([str(a) for a in args], env=env, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit("failed (%d): %s\n%s\n%s" % (r.returncode, " ".join(map(str, args)), r.stdout[-3000:], r.stderr[-3000:]))
    return r.stdout


with tempfile.TemporaryDirectory(prefix="dgi-pip-") as tmp:
    venv = pathlib.Path(tmp) / "v"
    run(sys.executable, "-m", "venv", "--system-site-packages", venv)
    python, pip = venv / "bin" / "python", venv / "bin" / "pip"
    run(pip, "install", "--no-build-isolation", "--no-deps", source)
    probe = ("import discinterp, importlib.metadata, numpy as np\n"
             "print(discinterp.__file__)\n"
             "print(importlib.metadata.version('discinterp'))\n"
             "a = np.zeros((9, 12, 12), np.uint8); a[1, 3:9, 3:9] = a[7, 4:8, 4:8] = 1\n"
             "print(int((discinterp.interpolate(a) == 1).sum()))\n")
    where, installed, voxels = run(python, "-c", probe).split()
    assert pathlib.Path(where).resolve().is_relative_to(venv.resolve()), where
    assert installed == version, (installed, version)
    assert int(voxels) > 36 + 16, voxels  # the slices between were filled
    assert "Name: discinterp" in run(pip, "show", "discinterp")
    run(pip, "uninstall", "-y", "discinterp")
    left = run(python, "-c", "import importlib.util as u; s = u.find_spec('discinterp'); print(s.origin if s else '')")
    assert not left.strip().startswith(str(venv)), left
    # A wheel, where python3-build is installed (run.sh installs it).
    has_build = subprocess.run([sys.executable, "-c", "import build"], capture_output=True).returncode == 0
    if not has_build:
        sys.exit("python3 -m build is not available (Debian: apt install python3-build)")
    out = pathlib.Path(tmp) / "dist"
    run(sys.executable, "-m", "build", "--no-isolation", "--wheel", "--outdir", out, source)
    wheels = list(out.glob("discinterp-%s-*.whl" % version))
    assert len(wheels) == 1, wheels
    names = zipfile.ZipFile(wheels[0]).namelist()
    assert "discinterp/__init__.py" in names and any(n.startswith("discinterp/_discinterp") for n in names), names
print("pip installs discinterp %s into a venv, uninstalls it, and python3 -m build makes its wheel" % version)
