"""ptnsb.Batch: many worlds of one scene in one process. Each world is the scene run alone
(ptnsb.Simulation with the world's overrides and seed keys) bit for bit at any thread count; the
overrides are each world's own; the arrays are read-only views written in place; step() releases
the GIL; bad input names the world and the key. Every wait is on an event, none on time."""


import numpy as np
import pytest

import ptnsb
from test_gil import interrupted_while_stepping

# The seed keys a world's seed stands for, in each scene (the sections it has).
SEED_KEYS = {
    "paper-lossy": ["network.seed"],
    "crowd-noisy": ["generate.seed", "sensing.seed", "actuation.seed"],
}


def alone(scene, seed, **overrides):
    """A Simulation of `scene` with its seed keys set to `seed` by hand."""
    keys = {key: seed for key in SEED_KEYS.get(scene.name, [])}
    keys.update(overrides)
    return ptnsb.Simulation(scene.with_overrides(keys))


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("name", ["paper-lossy", "crowd-noisy"])
def test_each_world_is_the_scene_run_alone_with_its_seed(name, threads):
    scene = ptnsb.load_scene(name)
    seeds = [3, 11, 3]
    batch = ptnsb.Batch(scene, worlds=3, seeds=seeds, threads=threads)
    sims = [alone(scene, seed) for seed in seeds]
    differed = False
    chunk = scene.step_count // 20
    while not batch.done.all():
        batch.step(chunk)
        for w, sim in enumerate(sims):
            if not sim.done:
                sim.step(chunk)
            # Doubles compared exactly (row 0 of Simulation's arrays is the leader).
            assert np.array_equal(batch.positions[w], sim.positions[1:]), (w, sim.step_index)
            assert np.array_equal(batch.estimates[w], sim.estimates[1:]), (w, sim.step_index)
            assert np.array_equal(batch.leader_positions[w], sim.positions[0])
        differed = differed or not np.array_equal(batch.positions[0], batch.positions[1])
    assert differed, "the seeds changed nothing"
    assert all(sim.done for sim in sims)
    for verdict, sim in zip(batch.verdicts(), sims):
        summary = sim.summary()
        for key in ("status", "steps", "contacts", "time_to_formation", "formation_error_final",
                    "min_distance", "formation_error_at_prescribed_time"):
            assert verdict[key] == summary[key], key
        assert verdict.get("messages_dropped") == summary.get("messages_dropped")
        assert verdict["done"] is True


def test_reset_with_a_seed_gives_world_w_the_seed_plus_w():
    scene = ptnsb.load_scene("paper-lossy", overrides={"duration": 0.5})
    batch = ptnsb.Batch(scene, worlds=2, threads=2)
    batch.reset(seed=7)
    assert batch.seeds == [7, 8]
    batch.step(scene.step_count)
    for w, seed in enumerate([7, 8]):
        sim = alone(scene, seed)
        sim.step(scene.step_count)
        assert np.array_equal(batch.positions[w], sim.positions[1:])
    batch.reset()  # the same seeds again, from t0
    assert not batch.done.any() and batch.step_index.tolist() == [0, 0]


def test_per_world_overrides_are_each_worlds_own():
    scene = ptnsb.load_scene("paper-corrected", overrides={"duration": 0.5})
    batch = ptnsb.Batch(scene, worlds=3, overrides=[{"gamma": 6}, {"gamma": 9}, ["gamma=6"]],
                        threads=2)
    # gamma is the observer's gain (5): the estimates show it, step by step.
    differing = 0
    while batch.step(1) > 0:
        assert np.array_equal(batch.estimates[0], batch.estimates[2])
        assert np.array_equal(batch.positions[0], batch.positions[2])
        differing += not np.array_equal(batch.estimates[0], batch.estimates[1])
    assert differing > 10
    sim = alone(scene, None, gamma=9)
    sim.step(scene.step_count)
    assert np.array_equal(batch.estimates[1], sim.estimates[1:])


def test_the_arrays_are_read_only_views_written_in_place():
    scene = ptnsb.load_scene("paper-corrected", overrides={"duration": 0.1})
    batch = ptnsb.Batch(scene, worlds=2, plant="integrator")
    positions = batch.positions
    assert positions.shape == (2, 4, 2) and batch.formation_errors.shape == (2, 4)
    assert batch.done.dtype == np.bool_ and batch.done.shape == (2,)
    assert not positions.flags.writeable
    with pytest.raises(ValueError):
        positions[0, 0, 0] = 1.0
    at_t0 = positions.copy()
    batch.step(10)
    assert not np.array_equal(positions, at_t0)  # the same view, the new values
    assert np.array_equal(positions, batch.positions)
    assert np.shares_memory(positions, batch.positions)
    del batch  # the view keeps the batch's buffers alive
    assert positions.shape == (2, 4, 2) and np.isfinite(positions).all()


def test_commands_are_applied_as_simulations_commands():
    scene = ptnsb.load_scene("paper-corrected", overrides={"duration": 0.1})
    batch = ptnsb.Batch(scene, worlds=2, threads=2)
    commands = np.arange(16, dtype=float).reshape(2, 4, 2) / 10
    batch.step(5, commands=commands)
    batch.step(5)  # the scene's law again
    for w in range(2):
        sim = ptnsb.Simulation(scene)
        sim.step(5, commands=commands[w])
        sim.step(5)
        assert np.array_equal(batch.positions[w], sim.positions[1:])
        assert np.array_equal(batch.velocities[w], sim.velocities[1:])
    with pytest.raises(ValueError, match=r"shape \(worlds, followers, 2\) = \(2, 4, 2\), m/s, got "
                       r"shape \(4, 2\)"):
        batch.step(1, commands=commands[0])
    commands[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="the command of world 1, follower 2 is not finite"):
        batch.step(1, commands=commands)


def test_bad_input_names_the_world_and_the_key():
    scene = ptnsb.load_scene("paper")
    with pytest.raises(ValueError, match="batch: expected worlds >= 1, got 0"):
        ptnsb.Batch(scene, worlds=0)
    with pytest.raises(ValueError, match=r"one entry of overrides per world \(3\), got 2"):
        ptnsb.Batch(scene, worlds=3, overrides=[{}, {}])
    with pytest.raises(ValueError, match=r"one entry of seeds per world \(2\), got 1"):
        ptnsb.Batch(scene, worlds=2, seeds=[1])
    with pytest.raises(ValueError, match=r"seeds\[1\]: expected a seed >= 0, got -4"):
        ptnsb.Batch(scene, worlds=2, seeds=[1, -4])
    with pytest.raises(ptnsb.SceneKeyError) as error:
        ptnsb.Batch(scene, worlds=3, overrides=[None, {}, {"gama": 3}])
    assert str(error.value).startswith("overrides[2]['gama']: parameters.gama: unknown key")
    assert error.value.path == "parameters.gama"
    with pytest.raises(ptnsb.SceneError, match=r"overrides\[1\]\['followers\[\*\].radius'\]: "
                       r"followers\[0\].radius: expected a number > 0"):
        ptnsb.Batch(scene, worlds=2, overrides=[{}, {"followers[*].radius": -1}])
    with pytest.raises(TypeError, match=r"Batch: overrides\[1\]: overrides: expected"):
        ptnsb.Batch(scene, worlds=2, overrides=[{}, 5])
    with pytest.raises(ValueError, match="expected plant 'box2d' or 'integrator', got 'mujoco'"):
        ptnsb.Batch(scene, worlds=1, plant="mujoco")


def test_step_releases_the_gil_and_ctrl_c_stops_it():
    scene = ptnsb.load_scene("paper-corrected", overrides={"duration": 3000})  # 3e6 steps
    batch = ptnsb.Batch(scene, worlds=2)
    # Refused only while step() runs in the main thread without the GIL; then Ctrl-C.
    refused = interrupted_while_stepping(batch.verdicts, lambda: batch.step(scene.step_count))
    assert refused is not None, "the other thread never ran while step() ran"
    assert "called while Batch.step() runs in another thread" in refused
    steps = batch.step_index
    assert 0 < steps[0] < scene.step_count and steps[0] == steps[1]


def test_a_batch_that_would_not_fit_in_memory_is_refused_before_it_is_made(monkeypatch):
    scene = ptnsb.load_scene("paper", overrides={"duration": 0.01})
    estimate = ptnsb.Batch(scene, worlds=64).memory_estimate
    one = ptnsb.Batch(scene, worlds=1).memory_estimate
    assert 100e3 < one < 200e3  # the run's estimate for 4 followers, plus a b2World
    # the worlds, and the two tables of per-step values they share (33 bytes a step, 11 steps)
    assert estimate == pytest.approx(64 * one + 2 * 11 * 33, rel=1e-12)
    # a run longer than the tables' 2^18 steps shares none: its worlds alone
    long_run = scene.with_overrides({"duration": 300})  # 300000 steps
    assert ptnsb.Batch(long_run, worlds=2, plant="integrator").memory_estimate == pytest.approx(
        2 * ptnsb.Batch(long_run, worlds=1, plant="integrator").memory_estimate, rel=1e-12)
    assert ptnsb.Batch(scene, worlds=64, plant="integrator").memory_estimate < estimate
    monkeypatch.setenv("PTNSB_TEST_AVAILABLE_MEMORY_BYTES", "%.0f" % estimate)
    ptnsb.Batch(scene, worlds=64)  # fits exactly
    monkeypatch.setenv("PTNSB_TEST_AVAILABLE_MEMORY_BYTES", "%.0f" % (estimate - 1))
    with pytest.raises(MemoryError, match=r"^Batch: 64 worlds would need about .* per world of 4 "
                       r"followers on the box2d plant\), more than the .* available \(MemAvailable "
                       r"in /proc/meminfo\); at most 63 such worlds fit: make fewer worlds"):
        ptnsb.Batch(scene, worlds=64)
    with pytest.raises(MemoryError, match="at most 63 such worlds fit"):
        ptnsb.monte_carlo(scene, seeds=range(64))
