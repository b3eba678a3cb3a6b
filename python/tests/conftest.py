"""Fixtures of the ptnsb Python tests. ctest runs them with PYTHONPATH set to the built module
(build/release/python) and PTNSB_BINARY to the `ptnsb` program (python/CMakeLists.txt)."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import ptnsb


def equals_csv(values, column):
    """True if every double in `values` is the one trajectory.csv wrote in `column`, exactly.
    The CSV writes shortest round-trip decimals; a Box2D position, a float32 value, may be written
    as the float's shortest decimal, which reads back as a nearby double whose float32 is the same
    value: such a value is compared as float32 (which loses nothing for it)."""
    values, column = np.asarray(values, dtype=np.float64), np.asarray(column, dtype=np.float64)
    exact = values == column
    is_float = values.astype(np.float32).astype(np.float64) == values
    as_float = is_float & (column.astype(np.float32) == values.astype(np.float32))
    return values.shape == column.shape and bool(np.all(exact | as_float))


@pytest.fixture(scope="session")
def binary():
    path = os.environ.get("PTNSB_BINARY")
    if not path or not os.access(path, os.X_OK):
        pytest.fail("PTNSB_BINARY must name the built `ptnsb` program (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("PTNSB_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture(scope="session")
def paper_corrected():
    return ptnsb.load_scene("paper-corrected")


def run_cli(binary, *args):
    """Runs `ptnsb ARGS...`; fails the test with its stderr if it exits non-zero."""
    done = subprocess.run([binary, *args], capture_output=True, text=True)
    assert done.returncode == 0, "ptnsb %s exited %d:\n%s" % (
        " ".join(args),
        done.returncode,
        done.stderr,
    )
    return done


@pytest.fixture(scope="session")
def cli_run(binary, tmp_path_factory):
    """`ptnsb run paper-corrected --out A --no-video --no-figures`, once for the session."""
    out = tmp_path_factory.mktemp("cli") / "A"
    run_cli(binary, "run", "paper-corrected", "--out", str(out), "--no-video", "--no-figures")
    return out


@pytest.fixture(scope="session")
def python_run(tmp_path_factory, paper_corrected):
    """ptnsb.run(paper-corrected, out=B), once for the session."""
    out = tmp_path_factory.mktemp("python") / "B"
    return ptnsb.run(paper_corrected, out=out)
