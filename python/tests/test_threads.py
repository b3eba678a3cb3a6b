"""Runs of one ptnsb.Scene in several threads: ptnsb.run releases the GIL, and each run evaluates
the scene's formulas (muparser's variables t and i) through its own state, so four runs at once
give the serial run's numbers bit for bit. With one parser per formula shared by the Scene, two
threads gave max|u| 72.24 and a final error 0.0257 against 74.97 and 0.0143 serially."""

import threading

import numpy as np

import ptnsb


def test_four_threads_running_one_scene_equal_the_serial_run():
    # Formulas of t and i evaluated every step for every follower: a run that read another run's
    # t or i would change its inputs.
    scene = ptnsb.load_scene(
        "paper-corrected",
        overrides={"disturbance": ["0.2*sin(50*t + i)", "0.2*cos(30*t*i)"], "duration": 12},
    )
    serial = ptnsb.run(scene)
    results = [None] * 4
    start = threading.Barrier(len(results))

    def run(k):
        start.wait()
        results[k] = ptnsb.run(scene)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(len(results))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    for k, result in enumerate(results):
        assert result is not None, f"thread {k} did not finish"
        assert result.summary["status"] == "completed"
        assert np.array_equal(result.positions, serial.positions), f"thread {k}: positions differ"
        assert np.array_equal(result.inputs, serial.inputs), f"thread {k}: inputs differ"
        for key in ("max_input_norm", "formation_error_final", "min_distance"):
            assert result.summary[key] == serial.summary[key], f"thread {k}: {key}"
