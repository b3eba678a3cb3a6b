"""Builds the Python module ptnsb with CMake, for `pip install .` (pyproject.toml).

build_ext configures this checkout with only the Python module on (no program, tests,
benchmarks, renderer or install rules), builds the one target `ptnsb_python` in Release with -j2,
and copies ptnsb/_core into the wheel; build_py adds the shipped scenes (scenes/*.yaml) as package
data, ptnsb/scenes/. From the environment:
  CMAKE_ARGS                  more arguments for the configure step (split as a shell would)
  CMAKE_CXX_COMPILER_LAUNCHER e.g. ccache (CMake reads it itself, as CMAKE_C_COMPILER_LAUNCHER)
  CMAKE_BUILD_PARALLEL_LEVEL  jobs of the build step (default 2)
"""

import glob
import os
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        match = re.search(r"project\(ptnsb VERSION ([0-9.]+)", f.read())
    if not match:
        sys.exit("setup.py: no `project(ptnsb VERSION x.y.z)` in CMakeLists.txt")
    return match.group(1)


class CMakeBuild(build_ext):
    """Builds ptnsb._core (python/CMakeLists.txt's ptnsb_python) in build_temp/cmake."""

    def build_extension(self, ext):
        cmake = shutil.which("cmake")
        if cmake is None:
            sys.exit("setup.py: cmake not found (Debian: apt-get install cmake, as .ci/setup does)")
        build_dir = os.path.join(os.path.abspath(self.build_temp), "cmake")
        configure = [
            cmake, "-S", ROOT, "-B", build_dir,
            "-DCMAKE_BUILD_TYPE=Release",
            "-DPTNSB_BUILD_PYTHON=ON",
            "-DPTNSB_BUILD_APP=OFF",
            "-DPTNSB_BUILD_TESTS=OFF",
            "-DPTNSB_BUILD_BENCH=OFF",
            "-DPTNSB_BUILD_RENDER=OFF",
            "-DPTNSB_INSTALL=OFF",
            # The interpreter pip runs (the venv's): its headers and its NumPy.
            "-DPython3_EXECUTABLE=" + sys.executable,
        ]
        configure += shlex.split(os.environ.get("CMAKE_ARGS", ""))
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        build = [cmake, "--build", build_dir, "--target", "ptnsb_python", "-j", jobs]
        for command in (configure, build):
            print("setup.py:", " ".join(shlex.quote(c) for c in command), flush=True)
            subprocess.run(command, check=True)
        built = glob.glob(os.path.join(build_dir, "python", "ptnsb", "_core*.so"))
        if len(built) != 1:
            sys.exit("setup.py: expected one python/ptnsb/_core*.so in %s, found %s" % (build_dir, built))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(built[0], target)


class BuildPyWithScenes(build_py):
    """The pure-Python package, and scenes/*.yaml as ptnsb/scenes/ (package data)."""

    def run(self):
        super().run()
        scenes = sorted(glob.glob(os.path.join(ROOT, "scenes", "*.yaml")))
        if not scenes:
            sys.exit("setup.py: no scenes/*.yaml in " + ROOT)
        target = os.path.join(self.build_lib, "ptnsb", "scenes")
        os.makedirs(target, exist_ok=True)
        for scene in scenes:
            shutil.copyfile(scene, os.path.join(target, os.path.basename(scene)))


setup(
    version=project_version(),
    packages=["ptnsb"],
    package_dir={"ptnsb": "python/ptnsb"},
    ext_modules=[Extension("ptnsb._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild, "build_py": BuildPyWithScenes},
    zip_safe=False,
)
