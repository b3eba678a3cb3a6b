"""Your own controller in ptnsb's loop (docs/python.md, "Your own controller"): commands from
outside go through the same stages as the paper's law; ptnsb.safe_commands is the stage's filter."""

import json

import numpy as np
import pytest

import ptnsb


@pytest.fixture(scope="module")
def antipodal(source_dir):
    # 16 followers swap to their antipodes through the centre; 2 s is past the encounter.
    path = source_dir / "scenes/crowd-antipodal.yaml"
    return lambda **overrides: ptnsb.load_scene(path, overrides={"duration": 2, **overrides})


def straight_to_target(view, speed=2.0):
    """Each follower straight at its target at `speed` (slower within one step of it)."""
    error = view.targets - view.positions
    distance = np.linalg.norm(error, axis=1, keepdims=True)
    return error * np.minimum(speed, distance / view.dt) / np.maximum(distance, 1e-12)


def test_unfiltered_collides_and_the_safety_layer_keeps_it_contact_free(antipodal):
    unsafe = ptnsb.Simulation(antipodal(safety=False), controller=straight_to_target)
    unsafe.step(10**6)
    assert unsafe.done and unsafe.status == "completed"
    assert unsafe.contact_count > 0, "straight lines through the centre must collide"

    safe = ptnsb.Simulation(antipodal(safety=True), controller=straight_to_target)
    safe.step(10**6)
    assert safe.done and safe.status == "completed"
    assert safe.contact_count == 0, safe.contacts[:3]


def test_without_safety_the_commands_are_applied_as_given(antipodal):
    scene = antipodal(safety=False)
    given = []

    def f(view):
        u = straight_to_target(view, speed=1.5)  # within max_speed: the limit leaves it alone
        given.append(u)
        return u

    sim = ptnsb.Simulation(scene, controller=f)
    for k in range(30):
        sim.step()
        assert np.array_equal(sim.commands[1:], given[k])
        assert np.array_equal(sim.velocities[1:], given[k])  # w_i = 0 in this scene


def test_safe_commands_is_the_stages_output_bit_for_bit(antipodal):
    # The stage without the liveness rule, whose priorities are stage state (docs/liveness.md).
    scene = antipodal(safety=True, liveness=False)
    p = scene.parameters
    filtered = []

    def f(view):
        u = straight_to_target(view)
        filtered.append(
            (u, ptnsb.safe_commands(view.positions, view.radii, u, view.dt,
                                    margin=p["safety_margin"], max_speed=p["max_speed"],
                                    k_w=p["k_w"], kappa=p["safety_gain"])))
        return u

    sim = ptnsb.Simulation(scene, controller=f)
    changed = 0
    # Before t0 + 2 deadlock windows no deadlock turn can have begun: the stage is the filter alone.
    while sim.t + 1e-9 < 2 * p["deadlock_window"]:
        sim.step()
        nominal, expected = filtered[-1]
        assert np.array_equal(sim.commands[1:], expected), "step %d" % sim.step_index
        changed += int(np.any(expected != nominal))
    assert changed > 10, "the filter must have bound on some steps (%d)" % changed


def test_step_with_commands_then_the_papers_law_again(antipodal):
    scene = antipodal(safety=False)
    sim = ptnsb.Simulation(scene)
    u = np.tile([0.5, -0.25], (scene.follower_count, 1))
    assert sim.step(3, commands=u) == 3
    assert np.array_equal(sim.commands[1:], u)
    paper = ptnsb.Simulation(scene)
    paper.step(4)
    sim.step()  # the paper's law again: its commands differ from u
    assert not np.array_equal(sim.commands[1:], u)


def test_command_errors_say_what_was_expected(antipodal):
    sim = ptnsb.Simulation(antipodal())
    n = sim.scene.follower_count
    with pytest.raises(ValueError, match=r"shape \(16, 2\).*got shape \(15, 2\)"):
        sim.step(commands=np.zeros((n - 1, 2)))
    with pytest.raises(ValueError, match=r"got shape \(32,\)"):
        sim.step(commands=np.zeros(2 * n))
    with pytest.raises(TypeError, match="of floats, got dtype complex128"):
        sim.step(commands=np.zeros((n, 2), dtype=complex))
    bad = np.zeros((n, 2))
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"finite.*\(0\.0, nan\) in row 3 \(follower '4'\)"):
        sim.step(commands=bad)
    assert sim.step_index == 0, "a refused command takes no step"
    assert sim.step(commands=np.zeros((n, 2), dtype=np.int32)) == 1  # integers are numbers

    with pytest.raises(TypeError, match="controller: f\\(view\\) returned: expected .* got None"):
        ptnsb.Simulation(antipodal(), controller=lambda view: None).step()
    with pytest.raises(ValueError, match="has a controller"):
        ptnsb.Simulation(antipodal(), controller=straight_to_target).step(
            commands=np.zeros((n, 2)))
    with pytest.raises(TypeError, match="expected controller to be a function"):
        ptnsb.Simulation(antipodal(), controller=3)


def test_an_exception_in_the_controller_propagates_with_its_traceback(antipodal):
    def f(view):
        if view.step == 2:
            raise KeyError("my controller failed")
        return np.zeros((16, 2))

    sim = ptnsb.Simulation(antipodal(), controller=f)
    with pytest.raises(KeyError, match="my controller failed") as e:
        sim.step(10)
    assert e.traceback[-1].name == "f", "the traceback ends in the user's function"
    assert sim.step_index == 2 and not sim.done


def test_the_view_is_read_only_and_says_what_the_state_is(antipodal):
    scene = antipodal()
    seen = []

    def f(view):
        seen.append(view)
        with pytest.raises(ValueError, match="read-only"):
            view.positions[0, 0] = 1.0
        return np.ones((16, 2))

    sim = ptnsb.Simulation(scene, controller=f)
    sim.step(2)
    first, second = seen
    assert first.t == scene.t0 and first.step == 0 and second.step == 1
    assert np.array_equal(first.positions, ptnsb.Simulation(scene).positions[1:])
    assert np.array_equal(first.velocities, np.zeros((16, 2)))
    assert np.array_equal(second.velocities, np.ones((16, 2)))
    assert np.array_equal(first.targets, scene.offsets + scene.leader_start)
    assert first.estimates.shape == (16, 2) and first.radii.shape == (16,)
    # Neighbours within a radius, i excluded, ascending: on the start circle of radius 2 the two
    # next ones are 2 * 2 sin(pi / 16) = 0.78 away.
    assert list(first.neighbours(0, 0.8)) == [1, 15]
    assert list(first.neighbours(0, 0.5)) == []
    with pytest.raises(IndexError):
        first.neighbours(16, 1.0)


def test_step_past_the_end_raises_and_reset_starts_again(antipodal):
    short = antipodal(duration=0.05)
    sim = ptnsb.Simulation(short)
    assert sim.step(1000) == 5 and sim.done
    with pytest.raises(RuntimeError, match="the run has ended.*reset"):
        sim.step()
    end = sim.positions
    sim.reset()
    assert sim.step_index == 0 and not sim.done and sim.contact_count == 0
    assert sim.step(5) == 5 and np.array_equal(sim.positions, end), "the same run again"


def test_reset_with_a_seed_generates_the_procedural_scene_again(source_dir):
    scene = ptnsb.load_scene(source_dir / "scenes/crowd-permutation.yaml",
                             overrides={"duration": 0.1})
    sim = ptnsb.Simulation(scene)
    sim.reset(seed=7)
    again = ptnsb.load_scene(source_dir / "scenes/crowd-permutation.yaml",
                             overrides={"duration": 0.1, "generate.seed": 7})
    assert np.array_equal(sim.scene.offsets, again.offsets)
    assert not np.array_equal(sim.scene.offsets, scene.offsets), "another seed, other targets"
    assert sim.step(3) == 3
    with pytest.raises(ValueError, match="procedural"):
        ptnsb.Simulation(ptnsb.load_scene("paper-corrected")).reset(seed=1)


def test_reset_with_a_seed_replaces_the_seed_it_gave_before(source_dir, tmp_path):
    scene = ptnsb.load_scene(source_dir / "scenes/crowd-permutation.yaml",
                             overrides={"duration": 0.01, "generate.seed": 3})
    sim = ptnsb.Simulation(scene)
    for seed in (5, 6, 7):
        sim.reset(seed=seed)
    ptnsb.run(sim.scene, out=tmp_path / "run", every=0)
    overrides = json.loads((tmp_path / "run" / "summary.json").read_text())["overrides"]
    seeds = [o for o in overrides if "generate.seed" in json.dumps(o)]
    assert len(seeds) == 1 and "7" in json.dumps(seeds[0]), overrides


def test_set_leader_input(antipodal):
    sim = ptnsb.Simulation(antipodal(), controller=lambda v: np.zeros((16, 2)))
    sim.set_leader_input([1.0, 0.5])
    sim.step(10)
    assert np.allclose(sim.positions[0], [0.1, 0.05]) and list(sim.commands[0]) == [1.0, 0.5]
    sim.set_leader_input(None)  # the scene's formula again: u_L = 0
    sim.step()
    assert list(sim.commands[0]) == [0.0, 0.0]
    with pytest.raises(ValueError, match=r"expected \(u_x, u_y\)"):
        sim.set_leader_input([1.0, float("nan")])
