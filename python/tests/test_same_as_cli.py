"""Python and the program give the same run, bit for bit, on paper-corrected."""

import hashlib
import json
import pathlib

import numpy as np
import pytest

import ptnsb
from conftest import equals_csv, run_cli

# summary.json fields that differ between two runs of the same scene: wall-clock and memory, and
# how the run was started (argv for the program, "python: ptnsb.run" from Python).
VOLATILE = {"wall_seconds", "render_seconds", "peak_rss_bytes", "command_line"}


def test_trajectory_csv_bytes_equal(cli_run, python_run):
    a = (cli_run / "trajectory.csv").read_bytes()
    b = pathlib.Path(python_run.out, "trajectory.csv").read_bytes()
    assert len(a) > 1_000_000
    assert a == b


def test_contacts_csv_bytes_equal(cli_run, python_run):
    assert (cli_run / "contacts.csv").read_bytes() == pathlib.Path(
        python_run.out, "contacts.csv"
    ).read_bytes()


def test_followers_csv_bytes_equal(cli_run, python_run):
    a = (cli_run / "followers.csv").read_bytes()
    assert a.count(b"\n") == 5  # the header and the four followers
    assert a == pathlib.Path(python_run.out, "followers.csv").read_bytes()


def test_trajectory_is_the_checked_in_one(python_run, source_dir):
    # tests/data holds the sha256 of the program's paper-corrected trajectory.csv.
    expected = (source_dir / "tests/data/paper-corrected.trajectory.sha256").read_text().split()[0]
    digest = hashlib.sha256(pathlib.Path(python_run.out, "trajectory.csv").read_bytes()).hexdigest()
    assert digest == expected


def test_summary_json_equal_but_clock_and_memory(cli_run, python_run):
    a = json.loads((cli_run / "summary.json").read_text())
    b = json.loads(pathlib.Path(python_run.out, "summary.json").read_text())
    for summary in (a, b):
        for key in VOLATILE:
            summary.pop(key)
    assert sorted(a) == sorted(b), "fields only one of them writes"
    for key in a:
        assert a[key] == b[key], key


def test_scene_yaml_is_the_programs_and_reproduces_the_run(binary, python_run, tmp_path):
    folder = pathlib.Path(python_run.out)
    assert python_run.summary["command_line"] == "python: ptnsb.run"
    again = tmp_path / "again"
    run_cli(binary, "run", str(folder / "scene.yaml"), "--out", str(again), "--no-video",
            "--no-figures")
    assert (again / "trajectory.csv").read_bytes() == (folder / "trajectory.csv").read_bytes()


def test_overrides_are_recorded_and_scene_yaml_carries_them(binary, tmp_path):
    scene = ptnsb.load_scene("paper-corrected", overrides={"gamma": 6.5, "time.duration": 0.5})
    result = ptnsb.run(scene, out=tmp_path / "B")
    assert result.summary["overrides"] == ["gamma=6.5", "time.duration=0.5"]
    run_cli(binary, "run", str(tmp_path / "B" / "scene.yaml"), "--out", str(tmp_path / "C"),
            "--no-video", "--no-figures")
    assert (tmp_path / "C" / "trajectory.csv").read_bytes() == (
        tmp_path / "B" / "trajectory.csv"
    ).read_bytes()


def test_returned_summary_is_the_written_one(python_run):
    written = json.loads(pathlib.Path(python_run.out, "summary.json").read_text())
    assert written == python_run.summary
    assert python_run.summary["status"] == "completed"
    assert python_run.summary["contacts"] == 0


def test_arrays_equal_the_csv(python_run):
    csv = ptnsb.load_run(python_run.out, use_pandas=False).trajectory
    agents = len(python_run.agent_names)
    rows = csv.reshape(-1, agents)
    assert np.array_equal(python_run.t, rows["t"][:, 0])
    assert equals_csv(python_run.positions[..., 0], rows["x"])
    assert equals_csv(python_run.positions[..., 1], rows["y"])
    assert np.array_equal(python_run.inputs[..., 0], rows["u_x"])
    assert np.array_equal(python_run.inputs[..., 1], rows["u_y"])
    assert np.array_equal(python_run.estimates[..., 0], rows["phat_x"])
    assert np.array_equal(python_run.estimates[..., 1], rows["phat_y"])
    assert np.array_equal(python_run.formation_error, rows["formation_error"])
    assert np.array_equal(python_run.nearest_distance, rows["nearest_distance"])
    assert np.array_equal(python_run.conflict, rows["conflict"] == 1)


@pytest.mark.parametrize("n", [1, 100, 2345])
def test_simulation_stepped_n_times_equals_csv_rows(cli_run, paper_corrected, n):
    rows = ptnsb.load_run(cli_run, use_pandas=False).trajectory.reshape(-1, 5)
    sim = ptnsb.Simulation(paper_corrected)
    assert sim.step(n) == n
    assert sim.step_index == n
    at_n = rows[n]
    assert sim.t == at_n["t"][0]
    assert equals_csv(sim.positions, np.stack([at_n["x"], at_n["y"]], axis=1))
    assert np.array_equal(sim.estimates, np.stack([at_n["phat_x"], at_n["phat_y"]], axis=1))
    # The commands applied during the last step are those of row n - 1.
    before = rows[n - 1]
    assert np.array_equal(sim.commands, np.stack([before["u_x"], before["u_y"]], axis=1))


def test_simulation_one_step_at_a_time_to_the_end(cli_run, paper_corrected):
    rows = ptnsb.load_run(cli_run, use_pandas=False).trajectory.reshape(-1, 5)
    sim = ptnsb.Simulation(paper_corrected)
    positions = [sim.positions]
    while not sim.done:
        if sim.step() == 1:
            positions.append(sim.positions)
    assert sim.status == "completed" and sim.reason == ""
    assert sim.step_index == paper_corrected.step_count == len(positions) - 1
    assert equals_csv(np.array(positions), np.stack([rows["x"], rows["y"]], axis=2))
    with pytest.raises(RuntimeError, match="the run has ended"):
        sim.step()  # done: no more steps
    assert sim.contact_count == 0 and sim.contacts == []


def test_every_k_equals_the_program(binary, tmp_path, paper_corrected):
    run_cli(binary, "run", "paper-corrected", "--out", str(tmp_path / "A"), "--every", "7",
            "--no-video", "--no-figures")
    result = ptnsb.run(paper_corrected, out=tmp_path / "B", every=7)
    assert (tmp_path / "A/trajectory.csv").read_bytes() == (tmp_path / "B/trajectory.csv").read_bytes()
    # steps 0, 7, ..., 5999 and the last one, 6000
    assert list(result.step[:3]) == [0, 7, 14] and result.step[-1] == 6000
    assert len(result.t) == 5999 // 7 + 2
