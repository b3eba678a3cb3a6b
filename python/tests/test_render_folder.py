"""A run folder written from Python gets its viewer, and `ptnsb render` draws the rest from its
files alone (src/workflow/render_folder.hpp)."""

import pathlib
import subprocess

import ptnsb
from conftest import run_cli


def test_viewer_html_bytes_equal(cli_run, python_run):
    # the page holds no wall-clock field: the program's and Python's are the same bytes
    a = (cli_run / "viewer.html").read_bytes()
    b = pathlib.Path(python_run.out, "viewer.html").read_bytes()
    assert len(a) > 100_000
    assert a == b


def test_render_draws_a_python_run_folder(binary, tmp_path):
    out = tmp_path / "py"
    ptnsb.run(ptnsb.load_scene("paper-corrected", overrides={"time.duration": 0.5}), out=out)
    (out / "viewer.html").unlink()
    done = run_cli(binary, "render", str(out), "--viewer", "--figures", "--video", "--fps", "10")
    for name in ("viewer.html", "video.mp4", "figures/fig3_formation_error.png"):
        assert (out / name).is_file(), done.stderr
    assert "viewer.html" in done.stderr and "video.mp4" in done.stderr


def test_render_refuses_what_is_not_a_run_folder(binary, tmp_path):
    def render(*args):
        return subprocess.run([binary, "render", *args], capture_output=True, text=True)

    done = render(str(tmp_path / "missing"))
    assert done.returncode == 2 and "does not exist" in done.stderr
    (tmp_path / "empty").mkdir()
    done = render(str(tmp_path / "empty"))
    assert done.returncode == 2 and "is not a run folder: it has no summary.json" in done.stderr
    # a folder from a scene made from text has no scene.yaml: the viewer, not the video
    out = tmp_path / "text"
    yaml = (pathlib.Path(__file__).parents[2] / "scenes" / "paper-corrected.yaml").read_text()
    scene = ptnsb.load_scene_text(yaml.replace("duration: 6", "duration: 0.2"), "text")
    ptnsb.run(scene, out=out)
    assert not (out / "scene.yaml").exists()
    done = render(str(out), "--video")
    assert done.returncode == 2, done.stderr
    assert "has no scene.yaml, which --video needs" in done.stderr
    done = render(str(out), "--viewer")
    assert done.returncode == 0, done.stderr
    # without trajectory.csv: named, and nothing written
    (out / "viewer.html").unlink()
    (out / "trajectory.csv").unlink()
    done = render(str(out), "--viewer")
    assert done.returncode == 2 and "has no trajectory.csv, which --viewer needs" in done.stderr
    assert not (out / "viewer.html").exists()


def test_render_keeps_the_old_viewer_when_the_new_one_fails(binary, tmp_path):
    out = tmp_path / "run"
    ptnsb.run(ptnsb.load_scene("paper-corrected", overrides={"time.duration": 0.2}), out=out)
    before = (out / "viewer.html").read_bytes()
    with open(out / "trajectory.csv", "a") as f:
        f.write("0.3,0,x,0,0,0,0,0,0,0,0\n")
    done = subprocess.run([binary, "render", str(out), "--viewer"], capture_output=True, text=True)
    assert done.returncode != 0
    assert "trajectory.csv" in done.stderr
    assert (out / "viewer.html").read_bytes() == before
    assert not (out / "viewer.html.tmp").exists()
