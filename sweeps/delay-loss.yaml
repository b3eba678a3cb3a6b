# The network's delay against its loss on the paper's scene (paper-corrected;
# docs/imperfect-information.md): every message delayed by network.delay and lost with
# probability network.loss. A delay is a lag, never instability: the formation error grows about
# linearly with the delay (the leader at 5 m/s, four links), and a loss adds a little lag on top
# (a share p lost adds p / (1 - p) steps per link). 5 x 4 = 20 runs of 6 s.
#
#   ptnsb sweep sweeps/delay-loss.yaml --out sweeps-out/delay-loss
#   ptnsb collect sweeps-out/delay-loss --plot max_formation_error_after_prescribed_time:network.delay,network.loss
name: delay-loss
scene: paper-corrected
axes:
  network.delay: {values: [0, 0.005, 0.01, 0.02, 0.05]}
  network.loss: {values: [0, 0.1, 0.3, 0.5]}
