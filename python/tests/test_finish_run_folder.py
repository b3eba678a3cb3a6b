"""A run folder is finished by the same code from Python and from the program
(workflow/finish_run_folder.hpp): a viewer.html that cannot be written fails the run in both, and
summary.json says so alike."""

import json
import subprocess

import pytest

import ptnsb


def blocked_folder(path):
    """A run folder whose viewer.html cannot be written: a non-empty directory is in its place."""
    (path / "viewer.html").mkdir(parents=True)
    (path / "viewer.html" / "keep").write_text("in the way\n")
    return path


def test_python_run_fails_as_the_program_when_the_viewer_fails(tmp_path, binary):
    scene = ptnsb.load_scene("paper-corrected", overrides={"duration": 0.2})
    with pytest.warns(RuntimeWarning, match="viewer"):
        result = ptnsb.run(scene, out=blocked_folder(tmp_path / "python"), force=True)
    summary = json.loads((tmp_path / "python" / "summary.json").read_text())
    assert result.summary["status"] == "failed"
    assert summary["status"] == "failed"
    assert summary["reason"] == summary["viewer_error"]

    cli = tmp_path / "cli"
    done = subprocess.run(
        [binary, "run", "paper-corrected", "--set", "duration=0.2", "--out",
         str(blocked_folder(cli)), "--force", "--no-video", "--no-figures", "-q"],
        capture_output=True, text=True,
    )
    assert done.returncode == 1, done.stderr
    cli_summary = json.loads((cli / "summary.json").read_text())
    assert cli_summary["status"] == "failed"
    assert "viewer_error" in cli_summary
    # The same failure, but for the folder's path in the message.
    assert cli_summary["viewer_error"].replace(str(cli), "DIR") == summary["viewer_error"].replace(
        str(tmp_path / "python"), "DIR"
    )
