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
# the trade study at toy size: one value of a few knobs, 1 % strain. The reference is
# the accurate preset's settings, so the two share their runs; the particles knob is
# off, as a 30-sphere packing may keep a rattler in flight and never reach equilibrium
tradeoff:
  enabled: true
  particles:
    S1: 30
    S2: 60
  max_strain: 0.01
  seeds: [1, 2]
  reference:
    dt: 1.0e-4
    tolerance: 1.0e-5
    max_sweeps: 5000
  knobs:
    dt: [1.0e-3]
    tolerance: [1.0e-2]
    max_sweeps: [20]
    theta: []
    face_points: [1]
    margin: []
    velocity: []
    particles: []
extremes:
  steps_scale: 0.02
