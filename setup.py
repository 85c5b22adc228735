"""Builds the extension module discinterp._discinterp with the project's CMake build (see
pyproject.toml) and packages it with discinterp/__init__.py as CMake configures it.

The CMake build goes to a folder of setuptools' build tree, configured for the interpreter that
runs this (sys.executable: a venv's python finds numpy and pybind11 where that venv does), in
Release, without the tests and benchmarks. DGI_CMAKE_BUILD_DIR=<folder> uses an existing CMake
build instead (only its target _discinterp is brought up to date). DGI_CMAKE_ARGS adds
arguments to the configure step; CMAKE_BUILD_PARALLEL_LEVEL sets the build's jobs.
"""

import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def project_version():
    """The CMake project's version, the single source of the package's version."""
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(\s*DiscGuidedInterpolation\s+VERSION\s+([0-9.]+)", text)
    if not match:
        raise RuntimeError("no project(DiscGuidedInterpolation VERSION ...) in CMakeLists.txt")
    return match.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        existing = os.environ.get("DGI_CMAKE_BUILD_DIR")
        build = pathlib.Path(existing).resolve() if existing else pathlib.Path(self.build_temp).resolve() / "cmake"
        if not existing:
            build.mkdir(parents=True, exist_ok=True)
            configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                         "-DDGI_BUILD_TESTING=OFF", "-DDGI_BUILD_BENCHMARKS=OFF", "-DDGI_BUILD_PYTHON=ON",
                         "-DPython_EXECUTABLE=" + sys.executable]
            configure += shlex.split(os.environ.get("DGI_CMAKE_ARGS", ""))
            subprocess.run(configure, check=True)
        elif not (build / "CMakeCache.txt").is_file():
            raise RuntimeError("DGI_CMAKE_BUILD_DIR=%s is not a CMake build of this project" % existing)
        subprocess.run(["cmake", "--build", str(build), "--target", "_discinterp"], check=True)
        package = build / "python" / "discinterp"
        modules = sorted(package.glob("_discinterp*.so")) + sorted(package.glob("_discinterp*.pyd"))
        if not modules:
            raise RuntimeError("the CMake build made no _discinterp module in %s (is pybind11 found? see its "
                               "configure output)" % package)
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(modules[0], target)
        shutil.copyfile(package / "__init__.py", target.parent / "__init__.py")


setup(
    version=project_version(),
    packages=[],
    ext_modules=[Extension("discinterp._discinterp", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build-python"}, "egg_info": {"egg_base": "build-python"}},
    zip_safe=False,
)
