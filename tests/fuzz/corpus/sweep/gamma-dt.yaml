# The observer gain gamma against the sampling period dt on the paper's scene (paper-corrected):
# (5) needs gamma >= sup |u_L,k| = 5, so gamma = 3 and 4 should leave a formation error that does
# not shrink with dt, and gamma >= 5 an error of order dt. 6 x 3 = 18 runs of 6 s.
#
#   ptnsb sweep sweeps/gamma-dt.yaml --out sweeps-out/gamma-dt
#   ptnsb collect sweeps-out/gamma-dt --plot max_formation_error_after_prescribed_time:time.dt,gamma
name: gamma-dt
scene: paper-corrected
axes:
  gamma: {values: [3, 4, 5, 6, 8, 12]}
  time.dt: {from: 1.0e-3, to: 2.5e-4, count: 3, log: true}
