# The paper-corrected scene over a bursty radio (docs/imperfect-information.md): each link loses
# messages by a Gilbert-Elliott chain, 2 % of messages moving it from its good state (no loss)
# to its bad one (every message lost) and 20 % back, so losses come in bursts of 5 messages on
# average and 1 in 11 is lost. A receiver holds the last value delivered; a burst costs lag while
# it lasts (the formation error peaks with the longest burst), never a divergence. seed picks the
# bursts; docs/imperfect-information.md has the measured numbers.
name: paper-lossy
description: "paper-corrected over bursty links (Gilbert-Elliott loss)"
time: {t0: 0, dt: 1.0e-3, duration: 6}
parameters:
  T: 1
  h: 2
  alpha: 13
  c: 1.3
  gamma: 6
  c_io: 1.8
  k_io: 2.5
  R: 0.5
  k_w: 2
  c_if: 4.2
  k_if: 3
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
leader:
  start: [0, 0]
  input: ["5*sin(pi*t/3)", "5*cos(pi*t/3)"]   # the paper prints cos(t pi t/3)
disturbance: ["sin(t)", "cos(t)"]
followers:
  - {name: "1", start: [0.5, 0.3], offset: [1, 0], radius: 0.1}
  - {name: "2", start: [0.0, 0.3], offset: [-1, 0], radius: 0.1}
  - {name: "3", start: [0.4, -0.2], offset: [0, -1], radius: 0.1}
  - {name: "4", start: [-0.3, -0.4], offset: [0, 1], radius: 0.1}
graph:
  edges: [[L, "1"], ["1", "2"], ["2", "3"], ["3", "4"]]
network:
  loss: {gilbert_elliott: {p_good_to_bad: 0.02, p_bad_to_good: 0.2, loss_good: 0, loss_bad: 1}}
  seed: 1
