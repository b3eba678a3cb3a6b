# 1000 random initial conditions of the paper's scene with gamma = 6 (paper-corrected): the
# followers' starts are drawn uniformly in [-1, 1]^2 by scenes/paper-random-starts.yaml, one draw
# per generate.seed = 1 .. 1000. Everything else (offsets, radii, graph, gains, dt = 1e-3, 6 s) is
# the paper's. docs/sweeps.md has the measured results.
#
#   ptnsb sweep sweeps/paper-random-starts.yaml --out sweeps-out/random-starts --engine parallel
#   ptnsb collect sweeps-out/random-starts --plot max_formation_error_after_prescribed_time:generate.seed
name: paper-random-starts
scene: ../scenes/paper-random-starts.yaml
repeat: 1000
seed: generate.seed
keep: {trajectory: false}
