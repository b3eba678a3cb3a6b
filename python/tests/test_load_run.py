"""ptnsb.load_run: pandas DataFrames when pandas is there, NumPy structured arrays otherwise."""

import sys

import numpy as np
import pytest

import ptnsb
from conftest import equals_csv


# Two followers that swap places through each other with the avoidance (6) switched off.
TOUCHING = """name: touching
time: {dt: 1.0e-3, duration: 3}
parameters: {avoidance: false}
leader: {start: [0, 0], input: ["0", "0"]}
disturbance: ["0", "0"]
followers:
  - {name: "a", start: [-1, 0.01], offset: [1, 0], radius: 0.1}
  - {name: "b", start: [1, 0], offset: [-1, 0], radius: 0.1}
graph:
  edges: [[L, "a"], [L, "b"]]
"""


@pytest.fixture(scope="module")
def touching(tmp_path_factory):
    """A run with Box2D contacts, written to a folder."""
    out = tmp_path_factory.mktemp("touching") / "run"
    result = ptnsb.run(ptnsb.load_scene_text(TOUCHING, "touching.yaml"), out=out)
    assert result.summary["contacts"] > 0, "this scene must touch for the test to mean anything"
    return result


def test_pandas_frames(python_run):
    pandas = pytest.importorskip("pandas")
    run = ptnsb.load_run(python_run.out)
    assert isinstance(run.trajectory, pandas.DataFrame)
    assert isinstance(run.contacts, pandas.DataFrame)
    assert list(run.trajectory.columns) == [
        "t", "agent", "x", "y", "u_x", "u_y", "phat_x", "phat_y", "formation_error",
        "nearest_distance", "conflict",
    ]
    assert len(run.trajectory) == python_run.positions.shape[0] * 5
    assert len(run.contacts) == 0
    assert run.summary == python_run.summary
    # Exactly the doubles the run wrote (round-trip parsing), not a nearby decimal.
    followers = run.trajectory[run.trajectory.agent == 2]
    assert equals_csv(python_run.positions[:, 2, 0], followers.x.to_numpy())
    assert np.array_equal(followers.u_y.to_numpy(), python_run.inputs[:, 2, 1])


def test_numpy_when_pandas_is_missing(python_run, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` raises ImportError
    with pytest.raises(ImportError):
        import pandas  # noqa: F401
    run = ptnsb.load_run(python_run.out)
    assert isinstance(run.trajectory, np.ndarray) and run.trajectory.dtype.names[:4] == (
        "t", "agent", "x", "y")
    assert run.trajectory["agent"].dtype == np.int64
    assert len(run.trajectory) == python_run.positions.shape[0] * 5
    assert isinstance(run.contacts, np.ndarray) and len(run.contacts) == 0
    rows = run.trajectory.reshape(-1, 5)
    assert equals_csv(python_run.positions[..., 0], rows["x"])
    assert run.summary == python_run.summary
    with pytest.raises(ImportError):
        ptnsb.load_run(python_run.out, use_pandas=True)


def same_contacts(read, expected):
    """Rows read back equal the run's contact dicts: same keys, integers and names exactly, the
    point's x and y as the CSV wrote them (equals_csv)."""
    assert len(read) == len(expected)
    for row, want in zip(read, expected):
        assert list(row) == list(want)
        for key, value in want.items():
            if isinstance(value, float):
                assert equals_csv([value], [row[key]]), (key, value, row[key])
            else:
                assert row[key] == value, key
    return True


def test_contacts_both_ways(touching, monkeypatch):
    expected = touching.contacts
    assert len(expected) == touching.summary["contacts"]
    first = list(expected[0].values())
    assert first[2:6] == [1, 2, "a", "b"]  # follower numbers and names
    frame = ptnsb.load_run(touching.out).contacts
    assert same_contacts(frame.to_dict("records"), expected)
    monkeypatch.setitem(sys.modules, "pandas", None)
    array = ptnsb.load_run(touching.out).contacts
    assert isinstance(array, np.ndarray)
    assert same_contacts([dict(zip(array.dtype.names, row)) for row in array.tolist()], expected)


def test_folder_without_trajectory(tmp_path):
    ptnsb.run("paper-corrected", out=tmp_path / "r", every=0)
    for use_pandas in (True, False):
        run = ptnsb.load_run(tmp_path / "r", use_pandas=use_pandas)
        assert run.trajectory is None and len(run.contacts) == 0
        assert run.summary["status"] == "completed"


def test_missing_folder(tmp_path):
    with pytest.raises(FileNotFoundError):
        ptnsb.load_run(tmp_path / "nothing")


def test_followers_table(python_run, monkeypatch):
    """followers.csv: one row per follower, its time_to_target the summary's, NaN when away."""
    monkeypatch.setitem(sys.modules, "pandas", None)
    run = ptnsb.load_run(python_run.out)
    table = run.followers
    assert table.dtype.names == (
        "agent", "name", "radius", "start_x", "start_y", "offset_x", "offset_y",
        "time_to_target", "final_formation_error", "deadlock_events",
    )
    assert list(table["agent"]) == list(range(1, len(python_run.agent_names)))
    assert list(table["name"]) == list(python_run.agent_names)[1:]
    expected = [np.nan if t is None else t for t in run.summary["time_to_target"]]
    assert np.array_equal(table["time_to_target"], np.array(expected), equal_nan=True)
    if run.summary["time_to_formation"] is not None:
        assert run.summary["time_to_formation"] == np.max(table["time_to_target"])
