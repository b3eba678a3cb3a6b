"""Simulation.step() runs Python code between its steps: the controller f, and signal handlers.
A call from there that changes or frees the stepper (step, reset, set_leader_input) is refused
with a RuntimeError, and the Simulation is left usable. Before, reset() in a SIGALRM handler freed
the Stepper that step()'s guard then wrote to (a use after free), step(1) inside a controller made
the outer step(1) take 2 steps, and reset() inside a controller made step(5) return 5 at
step_index 1. Every signal here is sent by the test itself, from code step() runs, so the handler
runs at a known point (os.kill runs the handlers of a signal sent to this process before it
returns): nothing depends on timing."""

import os
import signal

import numpy as np
import pytest

import ptnsb

REFUSED = r"called while Simulation\.step\(\) is running \(from a controller or a signal handler\)"


@pytest.fixture
def scene(paper_corrected):
    return paper_corrected


@pytest.fixture
def alarm_handler():
    """Installs a SIGALRM handler for the test and puts the old one back after it."""
    old = signal.getsignal(signal.SIGALRM)
    yield lambda handler: signal.signal(signal.SIGALRM, handler)
    signal.signal(signal.SIGALRM, old)


def zeros(sim):
    return np.zeros((sim.positions.shape[0] - 1, 2))


def test_step_inside_a_controller_is_refused(scene):
    sim = None

    def f(view):
        sim.step(1)
        return np.zeros((len(view.positions), 2))

    sim = ptnsb.Simulation(scene, controller=f)
    with pytest.raises(RuntimeError, match=r"Simulation\.step\(\) " + REFUSED):
        sim.step(1)
    assert sim.step_index == 0


def test_reset_inside_a_controller_is_refused_and_the_simulation_goes_on(scene):
    calls = []
    sim = None

    def f(view):
        calls.append(view.step)
        if len(calls) == 3:  # at step 2, once
            sim.reset()
        return np.zeros((len(view.positions), 2))

    sim = ptnsb.Simulation(scene, controller=f)
    with pytest.raises(RuntimeError, match=r"Simulation\.reset\(\) " + REFUSED):
        sim.step(5)
    assert sim.step_index == 2  # steps 0 and 1 were taken; f stopped step 2
    assert sim.step(3) == 3 and sim.step_index == 5
    sim.reset()  # outside step(): allowed
    assert sim.step_index == 0


def test_set_leader_input_inside_a_controller_is_refused(scene):
    sim = None

    def f(view):
        sim.set_leader_input([1.0, 0.0])
        return np.zeros((len(view.positions), 2))

    sim = ptnsb.Simulation(scene, controller=f)
    with pytest.raises(RuntimeError, match=r"Simulation\.set_leader_input\(\) " + REFUSED):
        sim.step(1)


def test_reset_in_a_signal_handler_during_a_controllers_step_is_refused(scene, alarm_handler):
    sim = None
    sent = []
    alarm_handler(lambda signum, frame: sim.reset())

    def f(view):
        if view.step == 3 and not sent:
            sent.append(view.step)
            os.kill(os.getpid(), signal.SIGALRM)  # its handler runs before os.kill returns
        return np.zeros((len(view.positions), 2))

    sim = ptnsb.Simulation(scene, controller=f)
    with pytest.raises(RuntimeError, match=r"Simulation\.reset\(\) " + REFUSED):
        sim.step(150000)
    assert sim.step_index == 3
    assert sim.step(2) == 2 and sim.step_index == 5


class SignalOnConversion:
    """Commands that send SIGALRM when step() converts them, which is inside step()."""

    def __init__(self, values):
        self.values = values

    def __array__(self, dtype=None, copy=None):
        os.kill(os.getpid(), signal.SIGALRM)
        return self.values


def test_reset_in_a_signal_handler_during_step_with_commands_is_refused(scene, alarm_handler):
    sim = ptnsb.Simulation(scene)
    alarm_handler(lambda signum, frame: sim.reset())
    with pytest.raises(RuntimeError, match=r"Simulation\.reset\(\) " + REFUSED):
        sim.step(150000, commands=SignalOnConversion(zeros(sim)))
    assert sim.step_index == 0
    # The scene's own law is back: the same steps as a Simulation that never had commands.
    fresh = ptnsb.Simulation(scene)
    assert sim.step(20) == 20 and fresh.step(20) == 20
    assert np.array_equal(sim.positions, fresh.positions)


def test_a_handler_that_only_reads_is_allowed(scene, alarm_handler):
    seen = []
    sim = None
    alarm_handler(lambda signum, frame: seen.append(sim.step_index))

    def f(view):
        if view.step == 4:
            os.kill(os.getpid(), signal.SIGALRM)
        return np.zeros((len(view.positions), 2))

    sim = ptnsb.Simulation(scene, controller=f)
    assert sim.step(10) == 10 and sim.step_index == 10
    assert seen == [4]
