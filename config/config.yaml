# The default reduced study: the whole figure set on one small machine.
study: default
seed: 1
threads: 2
shapes:
  count: 1000
samples:
  S1:
    particles: 2000
  S2:
    particles: 2000
shear:
  max_strain: 0.3
  snapshots: [0.05, 0.1, 0.2, 0.3]
  series_every: 10
figures:
  dpi: 200
  gallery_shapes: 12
extremes:
  steps_scale: 0.5
