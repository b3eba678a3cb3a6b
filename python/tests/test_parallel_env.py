"""ptnsb.ParallelEnv (PettingZoo's parallel API without PettingZoo) and a controller over a
ptnsb.Batch: the API's contract as PettingZoo's own parallel_api_test checks it, each step bit for
bit the scene's run with the same commands (ptnsb.Simulation), rewards as documented, seeds that
reproduce, and bad actions named by agent."""

import numpy as np
import pytest

import ptnsb


def test_the_parallel_api_contract():
    env = ptnsb.ParallelEnv("paper-corrected", overrides={"duration": 0.05})
    assert env.agents == [] and env.possible_agents == ["1", "2", "3", "4"]
    assert env.metadata["name"] == "ptnsb_formation_v0" and env.render_mode is None
    observations, infos = env.reset(seed=3)
    assert env.agents == env.possible_agents and env.num_agents == env.max_num_agents == 4
    assert set(observations) == set(infos) == set(env.agents)
    for agent in env.agents:
        space = env.observation_space(agent)
        assert space is env.observation_spaces[agent] and space.shape == (7 + 3 * 3,)
        assert space.contains(observations[agent]) and observations[agent].dtype == np.float64
        assert env.action_space(agent).contains(env.action_space(agent).sample())
    steps = 0
    while env.agents:
        actions = {agent: env.action_space(agent).sample() for agent in env.agents}
        observations, rewards, terminations, truncations, infos = env.step(actions)
        steps += 1
        for out in (observations, rewards, terminations, truncations, infos):
            assert set(out) == set(env.possible_agents)
        assert all(isinstance(r, float) and np.isfinite(r) for r in rewards.values())
    assert steps == env.scene.step_count == 50
    assert all(truncations.values()) and not any(terminations.values())
    assert infos["1"]["verdict"]["status"] == "completed" and infos["1"]["t"] == pytest.approx(0.05)
    assert env.state().shape == (4 * 6 + 2,)
    with pytest.raises(RuntimeError, match="no agents left; call reset"):
        env.step({})
    env.reset()
    assert env.agents == env.possible_agents


def test_each_step_is_the_scenes_step_with_those_commands_and_the_rewards_as_documented():
    # No safety layer, so that commands driving followers into each other make them overlap.
    scene = ptnsb.load_scene("paper-corrected", overrides={"duration": 0.4, "safety": False})
    env = ptnsb.ParallelEnv(scene, overlap_penalty=2.5)
    sim = ptnsb.Simulation(scene)
    env.reset()
    names = env.possible_agents
    rng = np.random.default_rng(7)
    overlapping_steps = 0
    for k in range(scene.step_count):
        # every follower heads for the centre of the formation, to make them meet
        centre = sim.positions[1:].mean(axis=0)
        commands = 8 * (centre - sim.positions[1:]) + rng.normal(scale=0.1, size=(4, 2))
        observations, rewards, _, _, infos = env.step(dict(zip(names, commands)))
        sim.step(1, commands=commands)
        positions = sim.positions[1:]
        assert np.array_equal(env._batch.positions[0], positions), "step %d" % k
        offsets = np.asarray(scene.offsets)
        error = np.linalg.norm(positions - sim.positions[0] - offsets, axis=1)
        radii = np.asarray(scene.radii)
        for i, agent in enumerate(names):
            apart = np.linalg.norm(positions - positions[i], axis=1)
            overlaps = sum(1 for j in range(4) if j != i and apart[j] < radii[i] + radii[j])
            overlapping_steps += overlaps > 0
            assert rewards[agent] == pytest.approx(-scene.dt * error[i] - 2.5 * overlaps,
                                                   rel=1e-12, abs=1e-15)
            estimate = sim.estimates[1 + i]
            assert np.allclose(observations[agent][:7],
                               [*(estimate + offsets[i] - positions[i]), *sim.velocities[1 + i],
                                *positions[i], sim.t - scene.t0], rtol=0, atol=1e-12)
            nearest = np.argsort(np.where(np.arange(4) == i, np.inf, apart), kind="stable")[:3]
            for slot, j in enumerate(nearest):
                got = observations[agent][7 + 3 * slot:10 + 3 * slot]
                assert np.allclose(got, [*(positions[j] - positions[i]),
                                         apart[j] - radii[i] - radii[j]], rtol=0, atol=1e-12)
    assert overlapping_steps > 0  # the penalty was exercised


def test_a_seed_reproduces_a_random_world_and_another_seed_changes_it():
    env = ptnsb.ParallelEnv("paper-lossy", overrides={"duration": 0.3})

    def rollout(seed):
        observations, _ = env.reset(seed=seed)
        while env.agents:
            observations, *_ = env.step({a: -observations[a][2:4] for a in env.agents})
        return np.stack([observations[a] for a in env.possible_agents])

    first = rollout(5)
    assert np.array_equal(first, rollout(5))
    assert not np.array_equal(first, rollout(6))


def test_bad_actions_are_named_by_agent():
    env = ptnsb.ParallelEnv("paper-corrected", overrides={"duration": 0.01})
    env.reset()
    actions = {a: np.zeros(2) for a in env.agents}
    with pytest.raises(KeyError, match="no action for agent '3'"):
        env.step({a: v for a, v in actions.items() if a != "3"})
    with pytest.raises(ValueError, match=r"the action of '2' must have shape \(2,\)"):
        env.step({**actions, "2": np.zeros(3)})
    with pytest.raises(KeyError, match="no agent named 'leader'"):
        env.step({**actions, "leader": np.zeros(2)})
    with pytest.raises(ValueError, match="ParallelEnv.step: the command of agent '4' is not "
                                         "finite"):
        env.step({**actions, "4": np.array([0, np.nan])})
    with pytest.raises(ValueError, match="expected 0 <= neighbours <= followers - 1 = 3, got 4"):
        ptnsb.ParallelEnv("paper-corrected", neighbours=4)
    bounded = ptnsb.ParallelEnv("crowd-antipodal")  # max_speed 2
    space = bounded.action_space(bounded.possible_agents[0])
    assert space.contains(np.array([2.0, -2.0])) and not space.contains(np.array([2.01, 0]))


def straight_at(targets, positions):
    """2 m/s straight at each target, stopping on it: the same law over one world or a batch."""
    error = targets - positions
    distance = np.linalg.norm(error, axis=-1, keepdims=True)
    return error * np.minimum(2.0, distance / 1e-3) / np.maximum(distance, 1e-12)


def test_a_controller_over_the_batch_gives_each_world_the_run_alone(monkeypatch):
    scene = ptnsb.load_scene("crowd-noisy", overrides={"duration": 0.5})
    calls = []

    def law(view):
        calls.append(view.step.copy())
        assert view.positions.shape == (3, 16, 2) and view.targets.shape == (3, 16, 2)
        assert not view.targets.flags.writeable and not view.positions.flags.writeable
        assert np.array_equal(view.targets, view.leader_positions[:, None, :] + view.offsets)
        return straight_at(view.targets, view.positions)

    batch = ptnsb.Batch(scene, worlds=3, seeds=[4, 5, 6], threads=2, controller=law)
    assert batch.controller is law
    assert batch.step(10**6) == 3 * scene.step_count and batch.done.all()
    assert len(calls) == scene.step_count and np.array_equal(calls[1], [1, 1, 1])
    for w, seed in enumerate([4, 5, 6]):
        keys = {"generate.seed": seed, "sensing.seed": seed, "actuation.seed": seed}
        sim = ptnsb.Simulation(scene.with_overrides(keys),
                               controller=lambda v: straight_at(v.targets, v.own_positions))
        sim.step(10**6)
        assert np.array_equal(batch.positions[w], sim.positions[1:]), "world %d" % w
    with pytest.raises(ValueError, match="commands= given to a batch with a controller"):
        batch.step(1, commands=np.zeros((3, 16, 2)))
    inner = ptnsb.Batch(scene, worlds=1, controller=lambda view: inner.step(1))
    with pytest.raises(RuntimeError, match=r"Batch.step\(\) called from the batch's own controller"):
        inner.step(1)
    assert inner.step_index[0] == 0
    with pytest.raises(TypeError, match="controller must be callable as f\\(view\\), got 'int'"):
        ptnsb.Batch(scene, worlds=1, controller=3)


def test_a_controller_over_the_batch_reads_what_each_follower_senses():
    # Neighbours seen late and noisy, the own position noisy too: a law that reads the view's
    # seen_positions and own_positions is, in every world, the same law alone over
    # ControllerView.positions and own_positions, bit for bit.
    scene = ptnsb.load_scene("crowd-noisy", overrides={"duration": 0.3,
                                                       "sensing.localisation_noise": 0.01})
    seen_differs = []

    def batch_law(view):
        seen_differs.append(not np.array_equal(view.seen_positions, view.positions))
        assert view.seen_positions.shape == (2, 16, 2) and not view.own_positions.flags.writeable
        return straight_at(view.targets, view.own_positions) + 0.1 * view.seen_positions[:, ::-1]

    batch = ptnsb.Batch(scene, worlds=2, seeds=[7, 8], controller=batch_law)
    batch.step(10**6)
    assert all(seen_differs[1:]), "the seen positions were the true ones"
    for w, seed in enumerate([7, 8]):
        keys = {"generate.seed": seed, "sensing.seed": seed, "actuation.seed": seed}
        sim = ptnsb.Simulation(
            scene.with_overrides(keys),
            controller=lambda v: straight_at(v.targets, v.own_positions) + 0.1 * v.positions[::-1])
        sim.step(10**6)
        assert np.array_equal(batch.positions[w], sim.positions[1:]), "world %d" % w


def test_the_observation_is_what_each_follower_senses():
    # Under sensing: the own part of the observation is where the follower measures itself and
    # the neighbours' part where it sees them: ControllerView's own_positions and positions of
    # the same run (a Simulation driven by the same actions through a controller).
    scene = ptnsb.load_scene("crowd-noisy", overrides={"duration": 0.1,
                                                       "sensing.localisation_noise": 0.01})
    env = ptnsb.ParallelEnv(scene, neighbours=2)
    views, pending = [], {}

    def replay(view):  # also called after the last step, for the final row's commands
        views.append((view.own_positions, view.positions, view.estimates, view.offsets))
        return pending["commands"]

    sim = ptnsb.Simulation(scene, controller=replay)
    observations, _ = env.reset()
    names = env.possible_agents
    sensed_apart = 0
    for k in range(scene.step_count):
        pending["commands"] = np.stack([0.5 * observations[a][0:2] for a in names])
        sim.step(1)
        own, seen, estimates, offsets = views[k]
        sensed_apart += not np.array_equal(own, env._batch.positions[0])
        for i, agent in enumerate(names):
            observation = observations[agent]
            assert np.array_equal(observation[4:6], own[i]), agent
            assert np.array_equal(observation[0:2], estimates[i] + offsets[i] - own[i]), agent
            relative = seen - seen[i]
            distance = np.linalg.norm(relative, axis=1)
            distance[i] = np.inf
            nearest = np.argsort(distance, kind="stable")[0]
            assert np.array_equal(observation[7:9], relative[nearest]), agent
        observations, *_ = env.step(dict(zip(names, pending["commands"])))
    assert sensed_apart == scene.step_count, "the own positions were the true ones"
