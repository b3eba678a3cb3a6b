"""Your own controller through the program's run folder: ptnsb.run(scene, controller=f) writes
the folder `ptnsb run` writes (the same C++ recorders and finish step), from f's commands; the
view gives the scene's law (view.nominal), u_L and the graph; Simulation.summary() is
summary.json so far."""

import json
import math
import os
import pathlib

import numpy as np
import pytest

import ptnsb
from conftest import run_cli
from test_same_as_cli import VOLATILE

FILES = ["contacts.csv", "followers.csv", "summary.json", "trajectory.csv", "viewer.html"]


def the_scenes_law(view):
    """The paper's law, as the scene runs it: its own commands, unchanged."""
    return view.nominal


def straight_to_target(view):
    """Every follower straight at its target at 2 m/s: a nominal law of its own."""
    error = view.targets - view.positions
    distance = np.linalg.norm(error, axis=1, keepdims=True)
    speed = np.minimum(2.0, distance / view.dt)
    return error * speed / np.maximum(distance, 1e-12)


def summary_without_volatile(folder):
    summary = json.loads((pathlib.Path(folder) / "summary.json").read_text())
    for key in VOLATILE:
        summary.pop(key)
    return summary


@pytest.fixture(scope="module")
def law_run(tmp_path_factory, paper_corrected):
    out = tmp_path_factory.mktemp("law") / "L"
    return ptnsb.run(paper_corrected, out=out, controller=the_scenes_law)


def test_the_laws_own_commands_give_the_programs_folder_byte_for_byte(cli_run, law_run):
    folder = pathlib.Path(law_run.out)
    assert sorted(os.listdir(folder)) == sorted(os.listdir(cli_run)) == sorted(FILES + ["scene.yaml"])
    for name in ["trajectory.csv", "contacts.csv", "followers.csv", "viewer.html"]:
        assert (folder / name).read_bytes() == (cli_run / name).read_bytes(), name
    assert summary_without_volatile(folder) == summary_without_volatile(cli_run)
    assert law_run.summary["command_line"] == "python: ptnsb.run(controller=the_scenes_law)"


def test_a_controller_of_its_own_gives_the_same_folder_twice_and_the_programs_files(
    binary, tmp_path
):
    scene = ptnsb.load_scene("crowd-antipodal", overrides={"duration": 2})
    a = ptnsb.run(scene, out=tmp_path / "a", controller=straight_to_target)
    b = ptnsb.run(scene, out=tmp_path / "b", controller=straight_to_target)
    run_cli(binary, "run", "crowd-antipodal", "--duration", "2", "--out", str(tmp_path / "cli"),
            "--no-video", "--no-figures", "-q")
    names = sorted(os.listdir(tmp_path / "cli"))
    assert sorted(os.listdir(tmp_path / "a")) == sorted(os.listdir(tmp_path / "b")) == names
    for name in FILES:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes() or (
            name == "summary.json"
        ), name
    assert summary_without_volatile(tmp_path / "a") == summary_without_volatile(tmp_path / "b")
    assert sorted(summary_without_volatile(tmp_path / "a")) == sorted(
        summary_without_volatile(tmp_path / "cli")
    )
    # f's commands, not the scene's law: the trajectory is another one, and Simulation's.
    assert (tmp_path / "a/trajectory.csv").read_bytes() != (tmp_path / "cli/trajectory.csv").read_bytes()
    sim = ptnsb.Simulation(scene, controller=straight_to_target)
    while not sim.done:
        sim.step(500)
    assert np.array_equal(sim.positions, a.positions[-1])
    assert np.array_equal(sim.commands, a.inputs[-1])


def test_an_exception_in_f_fails_the_run_finishes_the_folder_and_is_raised(tmp_path, paper_corrected):
    def breaks_at_step_50(view):
        if view.step == 50:
            raise ZeroDivisionError("the law divided by zero")
        return view.nominal

    with pytest.raises(ZeroDivisionError, match="the law divided by zero"):
        ptnsb.run(paper_corrected, out=tmp_path / "r", controller=breaks_at_step_50)
    summary = json.loads((tmp_path / "r/summary.json").read_text())
    assert summary["status"] == "failed" and summary["steps"] == 50
    assert summary["reason"] == (
        "controller f(view) raised at step 50: ZeroDivisionError: the law divided by zero"
    )
    rows = (tmp_path / "r/trajectory.csv").read_text().splitlines()
    assert len(rows) == 1 + 51 * 5  # steps 0..50, the last one the failed step's
    assert (tmp_path / "r/viewer.html").exists()


def test_a_keyboard_interrupt_in_f_interrupts_the_run(tmp_path, paper_corrected):
    import _thread

    def interrupted_at_step_30(view):
        if view.step == 30:
            _thread.interrupt_main()  # as Ctrl-C: KeyboardInterrupt at f's next bytecode
        return view.nominal

    with pytest.raises(KeyboardInterrupt):
        ptnsb.run(paper_corrected, out=tmp_path / "r", controller=interrupted_at_step_30)
    summary = json.loads((tmp_path / "r/summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert 30 <= summary["steps"] <= 31


def test_bad_controllers_are_refused(paper_corrected):
    with pytest.raises(TypeError, match="expected controller to be a function"):
        ptnsb.run(paper_corrected, controller=3)
    with pytest.raises(ValueError, match=r"expected an array of shape \(4, 2\)"):
        ptnsb.run(paper_corrected, controller=lambda view: np.zeros(3))


def test_view_nominal_is_the_laws_and_only_during_the_call(paper_corrected, law_run):
    kept = []

    def f(view):
        kept.append(view)
        return view.nominal if view.step % 2 else np.array(view.nominal)

    sim = ptnsb.Simulation(paper_corrected, controller=f)
    sim.step(10)
    # A copy of the law's rows is the same bits: the law's whole command, so the same run.
    assert np.array_equal(sim.positions, law_run.positions[10])
    assert np.array_equal(kept[3].nominal, law_run.inputs[3, 1:])  # read during its call: kept
    late = []
    sim2 = ptnsb.Simulation(paper_corrected, controller=lambda v: late.append(v) or np.zeros((4, 2)))
    sim2.step(1)
    with pytest.raises(RuntimeError, match="while f\\(view\\) is being called"):
        late[0].nominal


def test_view_has_the_leader_input_and_the_graph(paper_corrected, law_run):
    seen = []

    def f(view):
        seen.append((view.leader_input.copy(), view.graph))
        return view.nominal

    sim = ptnsb.Simulation(paper_corrected, controller=f)
    sim.step(200)
    inputs = np.array([u for u, _ in seen])
    assert np.array_equal(inputs, law_run.inputs[:200, 0])  # trajectory.csv's leader u
    t = law_run.t[:200]
    expected = np.stack([5 * np.sin(np.pi * t / 3), 5 * np.cos(np.pi * t / 3)], axis=1)
    assert np.allclose(inputs, expected, rtol=0, atol=1e-12)
    assert np.array_equal(paper_corrected.leader_input(t), inputs)
    assert paper_corrected.leader_input(0.0).shape == (2,)
    # graph: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]], followers numbered from 0
    graph = seen[0][1]
    for g in (graph, paper_corrected.graph):
        assert list(g.senders) == [0, 1, 2] and list(g.receivers) == [1, 2, 3]
        assert list(g.weights) == [1.0, 1.0, 1.0]
        assert list(g.leader_weights) == [1.0, 0.0, 0.0, 0.0]
        senders, weights = g.in_neighbours(2)
        assert list(senders) == [1] and list(weights) == [1.0]
        a = g.adjacency()
        assert a.shape == (4, 4) and a[1, 0] == 1.0 and a.sum() == 3.0


def test_a_consensus_law_from_the_graph_and_u_L_alone(paper_corrected):
    """A distributed law that reads neither neighbours nor the leader's motion from the scene
    file: each follower tracks its neighbours' estimates (graph) and u_L (view.leader_input)."""
    # Without the disturbance, which a law without its own compensation leaves as a lag of
    # |w| / gain per link of the chain.
    scene = paper_corrected.with_overrides({"duration": 3, "disturbance": ["0", "0"]})

    def consensus(view):
        g = view.graph
        p = view.positions - view.offsets  # each follower's idea of the leader's position
        pull = np.zeros_like(p)
        np.add.at(pull, g.receivers, g.weights[:, None] * (p[g.senders] - p[g.receivers]))
        pull += g.leader_weights[:, None] * (view.leader_position - p)
        return view.leader_input + 5.0 * pull

    sim = ptnsb.Simulation(scene, controller=consensus)
    while not sim.done:
        sim.step(1000)
    errors = np.linalg.norm(sim.positions[1:] - sim.positions[0] - scene.offsets, axis=1)
    assert errors.max() < 1e-3, errors


def test_simulation_summary_is_the_runs_summary_json(paper_corrected, python_run):
    sim = ptnsb.Simulation(paper_corrected)
    sim.step(100)
    early = sim.summary()
    assert early["status"] == "running" and early["steps"] == 100
    assert early["time_to_formation"] is None  # not formed at t = 0.1 (the run's: 0.257 s)
    assert early["contacts"] == 0 and early["min_distance"] > 0
    assert early["command_line"] == "python: ptnsb.Simulation"
    while not sim.done:
        sim.step(1000)
    final = sim.summary()
    written = dict(python_run.summary)
    for summary in (final, written):
        for key in VOLATILE:
            summary.pop(key)
    assert sorted(final) == sorted(written)
    for key in final:
        assert final[key] == written[key], key
    assert math.isfinite(final["time_to_formation"])


def test_video_and_figures_are_the_programs_default_folder(binary, tmp_path, paper_corrected):
    """video=True, figures=True (refused where ffmpeg, gnuplot or the render module is missing,
    so this fails loudly there) draw the files `ptnsb run` draws by default, byte for byte."""
    ptnsb.run(paper_corrected, out=tmp_path / "py", video=True, figures=True,
              controller=the_scenes_law)
    run_cli(binary, "run", "paper-corrected", "--out", str(tmp_path / "cli"), "-q")

    def files(folder):
        return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())

    names = files(tmp_path / "cli")
    assert "video.mp4" in names and "figures/fig3_formation_error.png" in names, names
    assert files(tmp_path / "py") == names
    for name in names:
        if name in ("scene.yaml", "summary.json"):  # the origin in the header; timings
            continue
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert summary_without_volatile(tmp_path / "py") == summary_without_volatile(tmp_path / "cli")
    with pytest.raises(ValueError, match="need a run folder"):
        ptnsb.run(paper_corrected, video=True)
    with pytest.raises(TypeError, match="expected False, True or 'auto'"):
        ptnsb.run(paper_corrected, out=tmp_path / "x", figures="yes")
