"""ptnsb.ParallelEnv: one world of a scene behind the interface of PettingZoo's parallel API, so
that a multi-agent training loop written for it runs unchanged (docs/python.md, "Learning"),
without depending on PettingZoo or Gymnasium: the spaces are ptnsb.Box, shaped like
gymnasium.spaces.Box.

Each follower is an agent. Its action is its nominal velocity command (m/s) for the next step,
filtered as any controller's is (the safety stage when the scene has `safety: true`, the speed
limit, the disturbance w_i, the plant); the observation is what the follower has under limited
information, and the reward is a documented choice, -dt |p_i - p_L - delta_i| less a penalty per
overlapping neighbour.
"""
import numpy as np

# An agent's observation, in order: its estimated target error phat_i + delta_i - p_i (2), its
# velocity over the last step (2), its position p_i (2), t - t0 (1), and per nearest other
# follower (K of them, nearest first) p_j - p_i (2) and the gap |p_j - p_i| - r_i - r_j (1).
# Under a scene's sensing: section, p_i is where the follower measures itself (as (7) reads it)
# and the neighbours are where they are seen (as (6) and the safety layer see them).
OWN_FEATURES = 7
NEIGHBOUR_FEATURES = 3


class Box:
    """A box of R^shape with float64 values, shaped like gymnasium.spaces.Box: low, high, shape,
    dtype, sample(), contains(x), seed(s). A side with an infinite bound is sampled from a
    normal distribution, as Gymnasium does."""

    def __init__(self, low, high, shape):
        self.shape = tuple(int(n) for n in shape)
        self.dtype = np.dtype(np.float64)
        self.low = np.broadcast_to(np.asarray(low, dtype=np.float64), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=np.float64), self.shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: expected low <= high, got low %s, high %s"
                             % (self.low, self.high))
        self._random = np.random.default_rng()

    def seed(self, seed=None):
        """Seeds sample(); returns [seed]."""
        self._random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """A point of the box: uniform where both bounds are finite, else normal (shifted
        exponential on a half-bounded side)."""
        low, high = self.low, self.high
        value = self._random.normal(size=self.shape)
        bounded = np.isfinite(low) & np.isfinite(high)
        value[bounded] = self._random.uniform(low[bounded], high[bounded])
        below = np.isfinite(low) & ~np.isfinite(high)
        value[below] = low[below] + self._random.exponential(size=int(below.sum()))
        above = ~np.isfinite(low) & np.isfinite(high)
        value[above] = high[above] - self._random.exponential(size=int(above.sum()))
        return value

    def contains(self, x):
        """True when x has the box's shape and lies inside it."""
        x = np.asarray(x)
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    __contains__ = contains

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    def __repr__(self):
        return "Box(%s, %s, %s, float64)" % (self.low.min(), self.high.max(), self.shape)


class ParallelEnv:
    """One world of `scene` behind PettingZoo's parallel API (docs/python.md, "Learning"):

        env = ptnsb.ParallelEnv("paper-corrected")
        observations, infos = env.reset(seed=42)
        while env.agents:
            actions = {agent: policy(observations[agent]) for agent in env.agents}
            observations, rewards, terminations, truncations, infos = env.step(actions)

    scene: a ptnsb.Scene or a scene's name or file; overrides: as ptnsb.load_scene's; plant:
    'box2d' or 'integrator'; neighbours: K, the nearest other followers in each observation (at
    most N - 1; default min(3, N - 1)); overlap_penalty: subtracted from a follower's reward for
    each other follower whose disc overlaps its own after the step.

    Agents are the followers' names. An action is the follower's nominal velocity (2,) in m/s
    for the next step; its space is bounded by the scene's max_speed when it has one. A follower's
    observation (OWN_FEATURES + 3 K values): phat_i + delta_i - p_i, its velocity, p_i, t - t0,
    then for each of the K nearest followers p_j - p_i and the gap |p_j - p_i| - r_i - r_j, as
    the follower senses them under the scene's sensing: section (ptnsb.BatchView's own_positions
    for p_i in the first three, seen_positions for the neighbours' part). Its
    reward for a step: -dt |p_i - p_L - delta_i| - overlap_penalty x (overlapping followers).
    Truncation: the scene's last step taken; termination: the run stopped before (a non-finite
    value). infos[agent]: formation_error and t; at the end also verdict, summary.json's fields
    (ptnsb.Batch.verdicts()). Each step is one world of a ptnsb.Batch: bit for bit the scene run
    by ptnsb.Simulation with the same commands."""

    metadata = {"name": "ptnsb_formation_v0", "render_modes": [], "is_parallelizable": True}
    render_mode = None

    def __init__(self, scene, overrides=None, plant="box2d", neighbours=None,
                 overlap_penalty=1.0):
        from . import Batch, _scene  # the package's (an import cycle at module level)

        scene = _scene(scene)
        if overrides:
            scene = scene.with_overrides(overrides)
        self._batch = Batch(scene, worlds=1, plant=plant)
        self.scene = scene
        self.possible_agents = list(scene.follower_names)
        followers = len(self.possible_agents)
        if neighbours is None:
            neighbours = min(3, followers - 1)
        if not 0 <= int(neighbours) <= followers - 1:
            raise ValueError("ParallelEnv: expected 0 <= neighbours <= followers - 1 = %d, got %r"
                             % (followers - 1, neighbours))
        self.neighbours = int(neighbours)
        self.overlap_penalty = float(overlap_penalty)
        if not np.isfinite(self.overlap_penalty) or self.overlap_penalty < 0:
            raise ValueError("ParallelEnv: expected an overlap_penalty >= 0, got %r"
                             % overlap_penalty)
        max_speed = scene.parameters.get("max_speed")
        bound = float(max_speed) if max_speed else np.inf
        self._action_space = Box(-bound, bound, (2,))
        size = OWN_FEATURES + NEIGHBOUR_FEATURES * self.neighbours
        self._observation_space = Box(-np.inf, np.inf, (size,))
        self.action_spaces = {a: self._action_space for a in self.possible_agents}
        self.observation_spaces = {a: self._observation_space for a in self.possible_agents}
        extents = self._batch._controller_state()[3][0]  # r_i (+ l_i for a robot that turns)
        self._contact_distance = extents[:, None] + extents[None, :]
        self.agents = []

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    def reset(self, seed=None, options=None):
        """The world at t0 again; seed: an integer >= 0 sets the scene's seed keys (its random
        starts, network and sensing; nothing in a scene without them). Returns (observations,
        infos)."""
        if options:
            raise ValueError("ParallelEnv.reset: expected no options, got %r" % (options,))
        self._batch.reset(seed=None if seed is None else [int(seed)])
        self.agents = list(self.possible_agents)
        state = self._batch._controller_state()
        return self._observations(state), self._infos(state, done=False)

    def step(self, actions):
        """One step with every live agent's action; returns (observations, rewards,
        terminations, truncations, infos), each a dict by agent."""
        if not self.agents:
            raise RuntimeError("ParallelEnv.step: no agents left; call reset() first")
        commands = np.empty((1, len(self.possible_agents), 2))
        for i, agent in enumerate(self.possible_agents):
            if agent not in actions:
                raise KeyError("ParallelEnv.step: no action for agent '%s'; expected one for "
                               "each of env.agents" % agent)
            action = np.asarray(actions[agent], dtype=np.float64)
            if action.shape != (2,):
                raise ValueError("ParallelEnv.step: the action of '%s' must have shape (2,) "
                                 "(m/s), got shape %s" % (agent, action.shape))
            commands[0, i] = action
        unknown = sorted(set(actions) - set(self.possible_agents))
        if unknown:
            raise KeyError("ParallelEnv.step: no agent named %s; the agents are %s"
                           % (", ".join("'%s'" % a for a in unknown), ", ".join(self.agents)))
        try:
            self._batch.step(1, commands)
        except ValueError as e:  # a non-finite action: name the agent, not the batch's world
            message = str(e)
            for i, agent in enumerate(self.possible_agents):
                message = message.replace("world 0, follower %d " % i, "agent '%s' " % agent)
            raise ValueError(message.replace("Batch.step", "ParallelEnv.step")) from None
        errors = self._batch.formation_errors[0]
        overlaps = self._overlaps()
        dt = float(self.scene.dt)
        rewards = {a: float(-dt * errors[i] - self.overlap_penalty * overlaps[i])
                   for i, a in enumerate(self.possible_agents)}
        done = bool(self._batch.done[0])
        last = self._batch.step_index[0] >= self.scene.step_count
        truncations = {a: done and last for a in self.possible_agents}
        terminations = {a: done and not last for a in self.possible_agents}
        state = self._batch._controller_state()  # once a step
        observations, infos = self._observations(state), self._infos(state, done)
        if done:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def state(self):
        """The world's whole state as one array: every follower's position, velocity and
        estimate (N x 6, row-major), then the leader's position."""
        b = self._batch
        return np.concatenate([np.hstack([b.positions[0], b.velocities[0], b.estimates[0]])
                               .ravel(), b.leader_positions[0]])

    def render(self):
        """Nothing: a run's pictures come from ptnsb.run (docs/python.md)."""
        return None

    def close(self):
        pass

    def _overlaps(self):
        positions = self._batch.positions[0]
        apart = np.linalg.norm(positions[:, None, :] - positions[None, :, :], axis=2)
        touching = apart < self._contact_distance
        np.fill_diagonal(touching, False)
        return touching.sum(axis=1)

    def _observations(self, state):
        b = self._batch
        velocities = b.velocities[0]
        t, _, offsets, _, seen, own = state  # what each follower senses (the truth without it)
        positions, seen = own[0], seen[0]
        target_error = b.estimates[0] + offsets[0] - positions
        elapsed = np.full((len(positions), 1), t[0] - self.scene.t0)
        parts = [target_error, velocities, positions, elapsed]
        if self.neighbours:
            relative = seen[None, :, :] - seen[:, None, :]  # [i, j] = p_j - p_i
            distance = np.linalg.norm(relative, axis=2)
            np.fill_diagonal(distance, np.inf)
            nearest = np.argsort(distance, axis=1, kind="stable")[:, :self.neighbours]
            rows = np.arange(len(positions))[:, None]
            gaps = distance[rows, nearest] - self._contact_distance[rows, nearest]
            parts.append(np.concatenate([relative[rows, nearest], gaps[:, :, None]], axis=2)
                         .reshape(len(positions), -1))
        observation = np.hstack(parts)
        return {a: observation[i] for i, a in enumerate(self.possible_agents)}

    def _infos(self, state, done):
        b = self._batch
        t = float(state[0][0])
        infos = {a: {"formation_error": float(b.formation_errors[0, i]), "t": t}
                 for i, a in enumerate(self.possible_agents)}
        if done:
            verdict = b.verdicts()[0]
            for info in infos.values():
                info["verdict"] = verdict
        return infos
