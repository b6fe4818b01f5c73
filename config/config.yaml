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
    # 2000 spheres run faster on one thread than on two (compression 1.27x, shear 1.19x:
    # docs/benchmarks.md), and the other core takes the trade study's jobs meanwhile
    threads: 1
shear:
  max_strain: 0.3
  snapshots: [0.05, 0.1, 0.2, 0.3]
  series_every: 10
figures:
  dpi: 200
  gallery_shapes: 12
# a small trade study (docs/tradeoff.md): 100 polyhedra, 200 spheres, 2 % strain, three
# values of each knob around the default physics. Measured (docs/tradeoff.md): the
# presets fast / accurate cost 0.18x / 4.1x (S1) and 0.30x / 6.3x (S2) of balanced;
# largest overlap 0.049 / 0.005 / 0.0007 d (S1, fast / balanced / accurate)
tradeoff:
  enabled: true
  particles:
    S1: 100
    S2: 200
  max_strain: 0.02
  seeds: [1, 2]
  reference:
    dt: 5.0e-5
    tolerance: 1.0e-6
    max_sweeps: 100000
  knobs:
    dt: [1.0e-4, 5.0e-4, 1.0e-3]
    tolerance: [1.0e-2, 1.0e-3, 1.0e-5]
    max_sweeps: [30, 100, 300]
    theta: [0.75, 1.0]
    face_points: [1, 4, 0]
    margin: [0.1, 1.0]
    velocity: [0.05, 0.2]
    particles: [0.5, 2]
extremes:
  steps_scale: 0.5
