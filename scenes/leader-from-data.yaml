# The paper's four followers (the diamond of offsets (1, 0), (-1, 0), (0, -1), (0, 1)) behind a
# leader that replays a recorded path: leader-from-data.csv, shipped beside this file, a figure
# eight sampled at 10 Hz for 20 s (x = 3 sin(0.4 t), y = 1.5 sin(0.8 t), 4 decimals; made by
#   python3 -c "import math; print('t,x,y'); [print(f'{k/10:g},{3*math.sin(0.4*k/10):.4f},{1.5*math.sin(0.8*k/10):.4f}') for k in range(201)]"
# ), read through the natural cubic spline (docs/scenes.md, "A leader from data"). u_L is the
# spline's derivative, whose components stay near 1.2 m/s: gamma = 1.5 bounds them (`ptnsb check
# leader-from-data` prints the spline's sup). `ptnsb run` copies the CSV into the run folder as
# leader-path.csv, which the folder's scene.yaml names.
name: leader-from-data
description: "the paper's four followers behind a leader replaying a recorded figure eight (CSV)"
time: {t0: 0, dt: 1.0e-3, duration: 20}
parameters:
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  gamma: 1.5
leader:
  path: {file: leader-from-data.csv, columns: [t, x, y], interpolate: cubic}
disturbance: ["0.2*sin(t)", "0.2*cos(t)"]
followers:
  - {name: "1", start: [0.5, 0.3], offset: [1, 0], radius: 0.1}
  - {name: "2", start: [0.0, 0.3], offset: [-1, 0], radius: 0.1}
  - {name: "3", start: [0.4, -0.2], offset: [0, -1], radius: 0.1}
  - {name: "4", start: [-0.3, -0.4], offset: [0, 1], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
