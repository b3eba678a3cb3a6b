# crowd-antipodal's swap (RVO2's Circle benchmark, 16 followers through the centre) with imperfect
# information about the neighbours and an imperfect actuation (docs/imperfect-information.md,
# "Sensing the neighbours and obstacles" and "Actuation"): (6), the safety layer and the liveness
# rule see each follower where it was 20 ms (2 steps) ago, displaced uniformly within 1 cm, and each
# body follows its command through a first-order lag of 30 ms. The safety layer widens every pair's
# separation by 2 E and every obstacle's by E, E = 0.01 + 2 dt (S + k_w) = 0.06 m (`ptnsb check
# crowd-noisy` prints it), and solves for the command that gives the lagged velocity it needs. k_w
# is 0.5 rather than the paper's 2: with the lag only 1 - a = 0.28 of a command reaches the velocity
# within a step, 0.57 m/s of the speed limit, and the layer can counter no larger a disturbance
# bound inside its band (the disturbance of this scene is zero). Turn the inflation off with
# --set sensing.inflate=false; compare the ideal swap with `ptnsb run crowd-antipodal`.
name: crowd-noisy
description: "The Circle swap of crowd-antipodal with neighbours seen 20 ms late and within 1 cm, and a 30 ms actuation lag"
time: {t0: 0, dt: 1.0e-2, duration: 10}
parameters:
  T: 1
  h: 2
  alpha: 13
  c: 1.3
  gamma: 3
  c_io: 1.8
  k_io: 2.5
  R: 0.5
  k_w: 0.5                      # the layer counters it through the lag: (1 - a) S = 0.57 m/s
  c_if: 4.2
  k_if: 3
  sign_mode: implicit           # no chattering (docs/implementation.md, "sign() modes")
  safety: true                  # the sampled-data safety layer (docs/safety.md)
  max_speed: 2                  # m/s; the layer and the deadlock rule need a bound
leader:
  start: [0, 0]
  input: ["0", "0"]
generate:
  seed: 1
  followers:
    count: 16
    radius: 0.1
    offsets: {shape: antipodal}
    starts: {shape: circle, radius: 2, center: [0, 0]}
  graph: {type: star}
sensing:
  delay: 0.02                   # every neighbour and obstacle is seen where it was 2 steps ago
  position_noise: 0.01          # ... displaced uniformly within 1 cm
actuation:
  lag: 0.03                     # first-order lag from command to velocity: a = exp(-dt / lag)
