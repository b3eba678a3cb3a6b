"""Errors reach Python as exceptions with the loader's and the check's words."""

import os

import pytest

import ptnsb

BAD_SCENE = """name: bad
time: {dt: 1.0e-3, duration: 1}
parameters:
  R: -0.5
followers:
  - {name: "1", start: [0, 0], offset: [1, 0]}
graph:
  edges: [[L, "1"]]
leader: {start: [0, 0], input: ["0", "0"]}
"""


def test_unknown_scene_names_the_builtins():
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.load_scene("no-such-scene")
    assert "not a shipped scene" in str(e.value)
    assert "paper-corrected" in str(e.value)
    assert isinstance(e.value, ValueError)


def test_file_error_has_file_line_column(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_SCENE)
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.load_scene(path)
    error = e.value
    assert str(error).startswith("%s:4:6: parameters.R: " % path), str(error)
    assert (error.file, error.line, error.column, error.path) == (str(path), 4, 6, "parameters.R")
    assert "expected" in error.message


def test_yaml_syntax_error_position(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("name: x\nfollowers: [\n")
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.load_scene(str(path))
    assert e.value.line >= 2 and str(e.value).startswith(str(path) + ":")


def test_text_error_names_its_source():
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.load_scene_text(BAD_SCENE, source="mine.yaml")
    assert str(e.value).startswith("mine.yaml:4:6: parameters.R:")


def test_bad_override_names_the_key():
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.load_scene("paper-corrected", overrides={"R": -1})
    assert e.value.path == "parameters.R"
    assert str(e.value).startswith("overrides['R']: parameters.R: "), str(e.value)
    with pytest.raises(ptnsb.SceneError):
        ptnsb.load_scene("paper-corrected", overrides={"no_such_parameter": 1})


def test_check_errors_refuse_the_run(tmp_path):
    # R = 0.15 is not above r_i + r_j = 0.2: an error of the check, as `ptnsb run` refuses it.
    scene = ptnsb.load_scene("paper-corrected", overrides={"R": 0.15})
    assert ptnsb.check(scene)["verdict"] == "errors"
    with pytest.raises(ptnsb.CheckError) as e:
        ptnsb.run(scene, out=tmp_path / "out")
    assert isinstance(e.value, ValueError)
    assert "R_not_above_rij" in [f["code"] for f in e.value.findings]
    assert "must exceed every r_i + r_j" in str(e.value), "the error, not a note, is quoted"
    assert not (tmp_path / "out").exists(), "nothing is written"
    with pytest.raises(ptnsb.CheckError):
        ptnsb.run(scene)


def test_strict_refuses_warnings():
    paper = ptnsb.load_scene("paper")  # gamma = 3 is below sup |u_L,x| = 5: a warning
    assert ptnsb.check(paper)["verdict"] == "warnings"
    with pytest.raises(ptnsb.CheckError) as e:
        ptnsb.run(paper, strict=True, every=0)
    assert "strict" in str(e.value)
    assert ptnsb.run(paper, every=0).summary["assumption_violations"]


def test_out_folder_rules(tmp_path, paper_corrected):
    (tmp_path / "file").write_text("x")
    with pytest.raises(NotADirectoryError):
        ptnsb.run(paper_corrected, out=tmp_path / "file", every=0)
    full = tmp_path / "full"
    full.mkdir()
    (full / "other.txt").write_text("x")
    with pytest.raises(FileExistsError):
        ptnsb.run(paper_corrected, out=full, every=0)
    result = ptnsb.run(paper_corrected, out=full, every=0, force=True)
    assert sorted(os.listdir(full)) == ["contacts.csv", "followers.csv", "other.txt", "scene.yaml", "summary.json"]
    assert result.t is None and result.positions is None


def test_bad_arguments():
    with pytest.raises(ValueError):
        ptnsb.run("paper-corrected", threads=-1)
    with pytest.raises(ValueError):
        ptnsb.run("paper-corrected", threads=100000)
    with pytest.raises(ValueError):
        ptnsb.run("paper-corrected", every=-1)
    with pytest.raises(TypeError):
        ptnsb.run(42)
    with pytest.raises(ValueError):
        ptnsb.Simulation("paper-corrected").step(-1)
    with pytest.raises(ptnsb.SceneError):
        ptnsb.Simulation("no-such-scene")


def test_ctrl_c_stops_the_run_and_keeps_the_outputs(tmp_path):
    import _thread
    import json
    import threading

    # 3e6 steps, far longer than the test lets it run; a SIGINT-like interrupt once the run has
    # written its first rows (an event, not a time: how fast the run steps does not matter).
    scene = ptnsb.load_scene("paper-corrected", overrides={"duration": 3000})
    trajectory = tmp_path / "r/trajectory.csv"
    finished = threading.Event()

    def interrupt_once_stepping():
        while not finished.is_set():
            if trajectory.exists() and trajectory.stat().st_size > 0:
                _thread.interrupt_main()
                return

    watcher = threading.Thread(target=interrupt_once_stepping)
    watcher.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            ptnsb.run(scene, out=tmp_path / "r", every=100)
    finally:
        finished.set()
        watcher.join()
    summary = json.loads((tmp_path / "r/summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert 0 < summary["steps"] < scene.step_count
    lines = (tmp_path / "r/trajectory.csv").read_text().splitlines()
    assert len(lines) > 1 and all(line.count(",") == 10 for line in lines)


@pytest.mark.parametrize(
    "argument, follower, expected",
    [
        ("positions", 1, r"safe_commands: positions\[1\] \(follower 1\) is \(1e\+308, 0\): "
         r"expected finite coordinates with \|x\|, \|y\| <= 1e6 m"),
        ("nominal", 2, r"safe_commands: nominal\[2\] \(follower 2\) is \(1e\+308, 0\): "
         r"expected finite components"),
        ("radii", 0, r"safe_commands: radii\[0\] \(follower 0\) is 1e\+308: expected a finite "
         r"radius in \[0, 1e6\] m"),
    ],
)
def test_safe_commands_names_the_argument_and_follower_out_of_range(argument, follower, expected):
    # Positions at 1e308 made the neighbour grid's extent infinite, and the error was "cannot
    # create std::vector larger than max_size()".
    arrays = {
        "positions": [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
        "nominal": [[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]],
        "radii": [0.1, 0.1, 0.1],
    }
    arrays[argument][follower] = 1e308 if argument == "radii" else [1e308, 0.0]
    with pytest.raises(ValueError, match=expected):
        ptnsb.safe_commands(arrays["positions"], arrays["radii"], arrays["nominal"], dt=0.01)
