# CI: tiny, a couple of minutes. Every stage runs for real on a toy problem.
study: smoke
seed: 7
threads: 2
shapes:
  count: 40
samples:
  S1:
    particles: 80
  S2:
    particles: 200
shear:
  max_strain: 0.03
  snapshots: [0.01, 0.03]
  series_every: 5
figures:
  dpi: 80
  gallery_shapes: 6
extremes:
  steps_scale: 0.02
