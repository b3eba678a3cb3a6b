"""Simulation.step() releases the GIL while C++ steps (a Python controller takes it for its call
only), so Simulations in separate threads step at once; Ctrl-C still stops a long step(n), and
another thread's call into a Simulation that is stepping is refused rather than racing it. Every
wait here is on an event (the refusal seen, step() returned), none on time."""

import _thread
import threading

import numpy as np
import pytest

import ptnsb

LONG = {"duration": 3000}  # 3e6 steps: far longer than any of these tests lets it run


def watch_while_stepping(probe, action):
    """Starts a thread that calls probe() (sim.t, say) until it is refused (which it can only be
    while step() runs in the main thread without the GIL), then calls action(); returns (thread,
    record)."""
    record = {"refused": None, "finished": threading.Event()}

    def watch():
        while not record["finished"].is_set():
            try:
                probe()
            except RuntimeError as e:
                record["refused"] = str(e)
                action()
                return

    thread = threading.Thread(target=watch)
    thread.start()
    return thread, record


def interrupted_while_stepping(probe, step):
    """Runs step() while another thread calls probe() until it is refused, then presses Ctrl-C
    (interrupt_main): step() must raise KeyboardInterrupt. Returns what the probe was refused with
    (None if it never ran while step() ran)."""
    thread, record = watch_while_stepping(probe, _thread.interrupt_main)
    try:
        with pytest.raises(KeyboardInterrupt):
            step()
    finally:
        record["finished"].set()
        thread.join()
    return record["refused"]


@pytest.mark.parametrize("with_controller", [False, True])
def test_another_thread_runs_while_step_runs_and_ctrl_c_stops_it(paper_corrected, with_controller):
    scene = paper_corrected.with_overrides(LONG)
    controller = (lambda view: view.nominal) if with_controller else None
    sim = ptnsb.Simulation(scene, controller=controller)
    refused = interrupted_while_stepping(lambda: sim.t, lambda: sim.step(scene.step_count))
    assert refused is not None, "the other thread never ran while step() ran"
    assert "called from another thread while Simulation.step() runs" in refused
    assert 0 < sim.step_index < scene.step_count and not sim.done
    # The Simulation goes on where Ctrl-C stopped it, as one never interrupted would.
    at = sim.step_index
    fresh = ptnsb.Simulation(scene, controller=controller)
    fresh.step(at + 10)
    sim.step(10)
    assert np.array_equal(sim.positions, fresh.positions)


def test_another_threads_step_and_reset_are_refused_while_one_steps(paper_corrected):
    scene = paper_corrected.with_overrides(LONG)
    sim = ptnsb.Simulation(scene)
    refusals = []

    def then_try_to_change_it():
        for call in (lambda: sim.step(1), sim.reset, lambda: sim.set_leader_input(None),
                     sim.summary, lambda: sim.done, lambda: sim.reason, lambda: sim.positions):
            try:
                call()
            except RuntimeError as e:
                refusals.append(str(e))
        _thread.interrupt_main()

    thread, record = watch_while_stepping(lambda: sim.t, then_try_to_change_it)
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.step(scene.step_count)
    finally:
        record["finished"].set()
        thread.join()
    assert len(refusals) == 7, refusals
    assert all("from another thread" in r for r in refusals), refusals


def test_simulations_in_two_threads_equal_the_serial_ones(paper_corrected):
    serial = ptnsb.Simulation(paper_corrected)
    serial.step(paper_corrected.step_count)
    sims = [ptnsb.Simulation(paper_corrected) for _ in range(2)]
    start = threading.Barrier(2)

    def run(sim):
        start.wait()
        while not sim.done:
            sim.step(500)

    threads = [threading.Thread(target=run, args=(sim,)) for sim in sims]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for sim in sims:
        assert np.array_equal(sim.positions, serial.positions)
        assert sim.summary()["min_distance"] == serial.summary()["min_distance"]


def test_liveness_scenes_by_name_and_a_missing_path_suggests_its_stem():
    for name in ["swap-128", "doorway-narrow", "corridor-single-file", "crossing-4", "u-trap"]:
        assert name in ptnsb.shipped_scenes()
        assert ptnsb.load_scene(name).source == "<built-in %s>" % name
    with pytest.raises(ptnsb.SceneKeyError, match="did you mean 'doorway'\\?"):
        ptnsb.load_scene("/nowhere/scenes/doorway.yaml")
