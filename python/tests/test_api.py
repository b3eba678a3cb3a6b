"""Shapes, types and copies of what the module hands out; the scene object."""

import math

import numpy as np
import pytest

import ptnsb


def test_scene_properties(paper_corrected):
    s = paper_corrected
    assert s.name == "paper-corrected"
    assert s.source == "<built-in paper-corrected>"
    assert (s.dt, s.duration, s.t0) == (1e-3, 6.0, 0.0)
    assert (s.follower_count, s.agent_count, s.step_count) == (4, 5, 6000)
    assert s.follower_names == ("1", "2", "3", "4")
    assert s.agent_names == ("leader", "1", "2", "3", "4")
    assert s.parameters["gamma"] == 6 and s.parameters["sign_mode"] == "implicit"
    assert s.radii.shape == (4,) and s.starts.shape == (4, 2) and s.offsets.shape == (4, 2)
    assert list(s.starts[0]) == [0.5, 0.3]
    assert "paper-corrected" in repr(s)
    assert "paper-corrected" in ptnsb.builtin_scenes()


def test_scene_is_immutable(paper_corrected):
    with pytest.raises(AttributeError):
        paper_corrected.dt = 1.0
    starts = paper_corrected.starts
    starts[0] = [99, 99]  # a copy: the scene does not change
    assert list(paper_corrected.starts[0]) == [0.5, 0.3]
    with pytest.raises(TypeError):  # read-only: it raised nothing and changed nothing
        paper_corrected.parameters["gamma"] = 0
    assert paper_corrected.parameters["gamma"] == 6


def test_overrides_of_every_kind():
    s = ptnsb.load_scene(
        "paper-corrected",
        overrides={"gamma": 6.5, "time.dt": 5e-4, "sign_mode": "sign", "safety": True,
                   "duration": 2, "max_speed": 3, "leader.start": [1, 2]},
    )
    assert s.parameters["gamma"] == 6.5 and s.parameters["sign_mode"] == "sign"
    assert s.parameters["safety"] is True and s.parameters["max_speed"] == 3
    assert (s.dt, s.duration, s.step_count) == (5e-4, 2.0, 4000)
    assert list(s.leader_start) == [1.0, 2.0]
    # A list of pairs works too, and numpy scalars.
    s2 = ptnsb.load_scene("paper-corrected", overrides=[("gamma", np.float64(7.25))])
    assert s2.parameters["gamma"] == 7.25
    # The YAML text of each kind of value (what `--set key=value` would say).
    text = ptnsb._override_text
    assert [text(True), text(5e-4), text(3), text(math.inf), text([1, 2.5]), text("sign")] == [
        "true", "0.0005", "3", ".inf", "[1, 2.5]", "sign"]
    with pytest.raises(ptnsb.SceneError) as e:
        ptnsb.load_scene("paper-corrected", overrides={"max_speed": math.inf})
    assert "parameters.max_speed" in str(e.value)


def test_check_is_the_programs_json(binary, paper_corrected):
    import json
    import subprocess

    cli = subprocess.run([binary, "check", "paper-corrected", "--json"], capture_output=True,
                         text=True, check=True)
    assert ptnsb.check(paper_corrected) == json.loads(cli.stdout)
    assert ptnsb.check("paper-corrected")["verdict"] == "notes"


def test_run_arrays(python_run, paper_corrected):
    r = python_run
    samples, agents = paper_corrected.step_count + 1, paper_corrected.agent_count
    assert r.t.shape == (samples,) and r.t.dtype == np.float64
    assert r.step.shape == (samples,) and r.step.dtype == np.int64
    for name in ("positions", "inputs", "estimates"):
        array = getattr(r, name)
        assert array.shape == (samples, agents, 2) and array.dtype == np.float64, name
        assert array.flags.c_contiguous and array.flags.owndata, name
    for name in ("formation_error", "nearest_distance"):
        assert getattr(r, name).shape == (samples, agents)
    assert r.conflict.shape == (samples, agents) and r.conflict.dtype == np.bool_
    assert r.agent_names == ("leader", "1", "2", "3", "4")
    assert r.t[0] == 0 and r.t[-1] == 6.0 and list(r.step[:2]) == [0, 1]
    assert np.all(r.formation_error[:, 0] == 0)
    # Theorem 1 on this scene: the formation error after t0 + 3T stays in the O(dt) band.
    assert r.formation_error[r.t >= 3.0].max() == r.summary["max_formation_error_after_prescribed_time"]
    assert r.contacts == [] and r.status == "completed"


def test_run_without_out_writes_nothing_and_agrees(tmp_path, python_run, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = ptnsb.run("paper-corrected")
    assert r.out is None and list(tmp_path.iterdir()) == []
    assert np.array_equal(r.positions, python_run.positions)
    for key in ("contacts", "min_distance", "max_input_norm", "formation_error_at_prescribed_time"):
        assert r.summary[key] == python_run.summary[key]


def test_threads_give_the_same_result(paper_corrected, python_run):
    r = ptnsb.run(paper_corrected, threads=0)
    assert np.array_equal(r.positions, python_run.positions)


def test_simulation_arrays_are_copies(paper_corrected):
    sim = ptnsb.Simulation(paper_corrected)
    assert sim.scene is paper_corrected and sim.agent_names[0] == "leader"
    p0 = sim.positions
    assert p0.shape == (5, 2) and sim.estimates.shape == (5, 2) and sim.commands.shape == (5, 2)
    # Box2D keeps positions in float: the starts as Box2D holds them.
    starts = paper_corrected.starts.astype(np.float32).astype(np.float64)
    assert np.array_equal(p0[1:], starts)
    assert np.all(sim.commands == 0)  # nothing computed yet
    sim.step(10)
    assert not np.array_equal(sim.positions, p0)
    assert np.array_equal(p0[1:], starts), "p0 kept the old values"
    p = sim.positions
    p[:] = 0  # writing to a copy does not move anything
    assert not np.array_equal(sim.positions, p)
    assert sim.t == pytest.approx(0.01) and sim.step_index == 10 and not sim.done
    assert sim.status == "running" and "step 10/6000" in repr(sim)


def test_simulation_stops_at_the_end(paper_corrected):
    short = ptnsb.load_scene("paper-corrected", overrides={"duration": 0.05})
    sim = ptnsb.Simulation(short)
    assert sim.step(1000) == 50
    assert sim.done and sim.status == "completed" and sim.t == pytest.approx(0.05)
