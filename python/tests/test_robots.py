"""Robots that turn from Python (docs/robots.md): headings, body positions and the (v, omega)
the plant applied, and a controller of one's own steering the controlled point."""

import numpy as np

import ptnsb


def test_headings_bodies_and_applied_unicycle_commands(source_dir):
    scene = ptnsb.load_scene(source_dir / "scenes/paper-unicycle.yaml", overrides={"duration": 1})
    sim = ptnsb.Simulation(scene)
    n = 4
    assert sim.headings.shape == (n,)
    assert np.array_equal(sim.unicycle_commands, np.zeros((n, 2)))
    sim.step(100)
    q, p, theta = sim.positions[1:], sim.body_positions[1:], sim.headings
    # q_i = p_i + l (cos theta_i, sin theta_i), l = 0.1, in Box2D's float precision.
    ahead = p + 0.1 * np.column_stack([np.cos(theta), np.sin(theta)])
    assert np.allclose(q, ahead, atol=1e-6)
    v, omega = sim.unicycle_commands[:, 0], sim.unicycle_commands[:, 1]
    assert np.all(np.isfinite(v)) and np.any(omega != 0)
    # The applied (v, omega) make the controlled point move with the command u:
    # (v, l omega) = R(theta)^T u, theta the heading the step started from.
    sim2 = ptnsb.Simulation(scene)
    sim2.step(99)
    theta0 = sim2.headings
    u = sim.commands[1:]
    e = np.column_stack([np.cos(theta0), np.sin(theta0)])
    e_perp = np.column_stack([-np.sin(theta0), np.cos(theta0)])
    assert np.allclose(v, np.sum(e * u, axis=1), rtol=1e-9, atol=1e-9)
    assert np.allclose(0.1 * omega, np.sum(e_perp * u, axis=1), rtol=1e-9, atol=1e-9)


def test_own_controller_steers_the_controlled_point_of_diff_drive_robots(source_dir):
    scene = ptnsb.load_scene(source_dir / "scenes/crowd-antipodal-diff-drive.yaml",
                             overrides={"duration": 3})
    seen = {}

    def straight(view):
        seen["headings"] = view.headings
        seen["extents"] = view.extents
        error = view.targets - view.positions
        distance = np.linalg.norm(error, axis=1, keepdims=True)
        return error * np.minimum(1.0, distance / view.dt) / np.maximum(distance, 1e-12)

    sim = ptnsb.Simulation(scene, controller=straight)
    steps = 0
    while not sim.done:
        sim.step()
        steps += 1
        # The wheel limit held at every step: |v| + |omega| b / 2 <= 1 m/s.
        v, omega = sim.unicycle_commands[:, 0], sim.unicycle_commands[:, 1]
        assert np.all(np.abs(v) + np.abs(omega) * 0.1 / 2 <= 1 + 1e-9), steps
    assert steps == 300
    assert sim.status == "completed" and sim.contact_count == 0
    assert seen["headings"].shape == (16,)
    assert np.allclose(seen["extents"], 0.1 + 0.05)
