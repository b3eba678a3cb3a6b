"""The build backend of `pip install .` (PEP 517, in-tree: pyproject.toml's backend-path).

It needs nothing but the interpreter's standard library, so pip's isolated build environment has
nothing to download: `pip install .` works offline with any python3 that has venv and pip (no
setuptools, no wheel). build_wheel:
  1. configures this checkout with CMake in build/python (beside build/release, the same depth,
     so that a ccache warmed by the release build serves it) with only the Python module on (no
     program, tests, benchmarks, renderer or install rules), Release, for the interpreter that
     runs this backend (the venv's);
  2. builds the one target ptnsb_python (-j2; CMAKE_BUILD_PARALLEL_LEVEL changes it);
  3. writes the wheel: ptnsb/*.py, ptnsb/_core*.so, the shipped scenes as ptnsb/scenes/*.yaml, and
     the .dist-info (METADATA, WHEEL, RECORD).
From the environment: CMAKE_ARGS (more configure arguments, split as a shell would), and
CMAKE_CXX_COMPILER_LAUNCHER (e.g. ccache; CMake reads it itself). The package's metadata is here
and nowhere else; its version is CMakeLists.txt's project(ptnsb VERSION ...).
"""

import base64
import glob
import hashlib
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NAME = "ptnsb"
SUMMARY = "Prescribed-time formation tracking with null-space collision avoidance, on Box2D"
REQUIRES_PYTHON = ">=3.8"
REQUIRES_DIST = ["numpy"]


class BuildError(Exception):
    """A build step that cannot go on: the message says what is missing and how to get it."""


def version():
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        match = re.search(r"project\(ptnsb VERSION ([0-9.]+)", f.read())
    if not match:
        raise BuildError("no `project(ptnsb VERSION x.y.z)` in %s/CMakeLists.txt" % ROOT)
    return match.group(1)


def wheel_tag():
    """cp311-cp311-linux_x86_64 for this interpreter: the module is built for it alone."""
    if sys.implementation.name != "cpython":
        raise BuildError("ptnsb's module is a CPython extension; this is %s" % sys.implementation.name)
    python = "cp%d%d" % sys.version_info[:2]
    abi = python + ("d" if hasattr(sys, "gettotalrefcount") else "")
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return "%s-%s-%s" % (python, abi, platform)


def dist_info_name():
    return "%s-%s.dist-info" % (NAME, version())


def metadata_text():
    lines = ["Metadata-Version: 2.1", "Name: " + NAME, "Version: " + version(),
             "Summary: " + SUMMARY, "License: MIT", "Requires-Python: " + REQUIRES_PYTHON]
    lines += ["Requires-Dist: " + requirement for requirement in REQUIRES_DIST]
    return "\n".join(lines) + "\n"


def wheel_text():
    return ("Wheel-Version: 1.0\nGenerator: ptnsb_backend\nRoot-Is-Purelib: false\nTag: %s\n"
            % wheel_tag())


def build_module():
    """Configures and builds ptnsb_python; returns the path of the built _core*.so."""
    cmake = shutil.which("cmake")
    if cmake is None:
        raise BuildError("cmake not found on PATH (Debian: apt-get install cmake, as .ci/setup does)")
    build_dir = os.path.join(ROOT, "build", "python")
    configure = [
        cmake, "-S", ROOT, "-B", build_dir,
        "-DCMAKE_BUILD_TYPE=Release",
        "-DPTNSB_BUILD_PYTHON=ON",
        "-DPTNSB_BUILD_APP=OFF",
        "-DPTNSB_BUILD_TESTS=OFF",
        "-DPTNSB_BUILD_BENCH=OFF",
        "-DPTNSB_BUILD_RENDER=OFF",
        "-DPTNSB_INSTALL=OFF",
        # The interpreter pip runs this backend with (the venv's): its headers, its extension suffix.
        "-DPython3_EXECUTABLE=" + sys.executable,
    ]
    configure += shlex.split(os.environ.get("CMAKE_ARGS", ""))
    jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
    build = [cmake, "--build", build_dir, "--target", "ptnsb_python", "-j", jobs]
    for step, command in (("configure", configure), ("build", build)):
        print("ptnsb_backend:", " ".join(shlex.quote(c) for c in command), flush=True)
        if subprocess.run(command).returncode != 0:
            raise BuildError("CMake's %s step failed (its messages above say why); build "
                             "directory %s" % (step, build_dir))
    suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
    built = glob.glob(os.path.join(build_dir, "python", "ptnsb", "_core" + suffix))
    if len(built) != 1:
        raise BuildError("expected python/ptnsb/_core%s in %s, found %s" % (suffix, build_dir, built))
    return built[0]


def wheel_files(core):
    """(path in the wheel, path on disk) of every file of the package."""
    files = [("ptnsb/" + os.path.basename(p), p)
             for p in sorted(glob.glob(os.path.join(ROOT, "python", "ptnsb", "*.py")))]
    files.append(("ptnsb/" + os.path.basename(core), core))
    scenes = sorted(glob.glob(os.path.join(ROOT, "scenes", "*.yaml")))
    if not scenes:
        raise BuildError("no scenes/*.yaml in " + ROOT)
    files += [("ptnsb/scenes/" + os.path.basename(p), p) for p in scenes]
    # The data files beside them (a leader's recorded path), so that the copies run as files.
    data = sorted(glob.glob(os.path.join(ROOT, "scenes", "*.csv")))
    files += [("ptnsb/scenes/" + os.path.basename(p), p) for p in data]
    liveness = sorted(glob.glob(os.path.join(ROOT, "scenes", "liveness", "*.yaml")))
    files += [("ptnsb/scenes/liveness/" + os.path.basename(p), p) for p in liveness]
    return files


def record_line(path, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return "%s,sha256=%s,%d" % (path, digest, len(data))


def write_dist_info(directory):
    path = os.path.join(directory, dist_info_name())
    os.makedirs(path, exist_ok=True)
    for name, text in (("METADATA", metadata_text()), ("WHEEL", wheel_text())):
        with open(os.path.join(path, name), "w", encoding="utf-8") as f:
            f.write(text)
    return os.path.basename(path)


# PEP 517 hooks.

def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    return write_dist_info(metadata_directory)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    try:
        core = build_module()
        entries = [(arcname, open(path, "rb").read()) for arcname, path in wheel_files(core)]
        info = dist_info_name()
        entries.append((info + "/METADATA", metadata_text().encode()))
        entries.append((info + "/WHEEL", wheel_text().encode()))
        license_file = os.path.join(ROOT, "LICENSE")
        if os.path.isfile(license_file):
            entries.append((info + "/LICENSE", open(license_file, "rb").read()))
        record = [record_line(arcname, data) for arcname, data in entries]
        record.append(info + "/RECORD,,")
        entries.append((info + "/RECORD", ("\n".join(record) + "\n").encode()))
        name = "%s-%s-%s.whl" % (NAME, version(), wheel_tag())
        os.makedirs(wheel_directory, exist_ok=True)
        partial = os.path.join(wheel_directory, name + ".part")
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as wheel:
            for arcname, data in entries:
                info_entry = zipfile.ZipInfo(arcname, date_time=(1980, 1, 1, 0, 0, 0))
                info_entry.external_attr = (0o755 if arcname.endswith(".so") else 0o644) << 16
                info_entry.compress_type = zipfile.ZIP_DEFLATED
                wheel.writestr(info_entry, data)
        os.replace(partial, os.path.join(wheel_directory, name))
        return name
    except BuildError as error:
        sys.exit("ptnsb_backend: " + str(error))
