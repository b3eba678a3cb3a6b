# Crowds of growing size: scenes/crowd-permutation.yaml (a jittered grid whose followers swap
# places, star graph, the safety layer on with max_speed 2) at N = 16 .. 144 followers, three
# random draws (generate.seed) each: 5 x 3 = 15 runs of 15 s at dt = 0.01.
#
#   ptnsb sweep sweeps/crowd-n.yaml --out sweeps-out/crowd-n --engine parallel
#   ptnsb collect sweeps-out/crowd-n --plot time_to_formation:generate.followers.count
name: crowd-n
scene: ../scenes/crowd-permutation.yaml
axes:
  generate.followers.count: {values: [16, 36, 64, 100, 144]}
repeat: 3
seed: generate.seed
