# The full speed/accuracy trade study (docs/tradeoff.md): every knob over its whole range,
# one at a time around the default physics, against a reference at dt 5e-5, NLGS
# tolerance 1e-6, every run on three seeds (so that each knob's effect has a confidence
# interval). Run just the trade study with
#   snakemake -c2 results/tradeoff/tradeoff/tradeoff.csv --configfile config/tradeoff.yaml
# (rule all also runs this file's main study, kept small: 200 polyhedra, 400 spheres).
study: tradeoff
seed: 1
threads: 2
physics_preset: balanced
shapes:
  count: 1000
samples:
  S1:
    particles: 200
  S2:
    particles: 400
shear:
  max_strain: 0.1
  snapshots: [0.05, 0.1]
  series_every: 10
figures:
  dpi: 200
  gallery_shapes: 12
tradeoff:
  enabled: true
  particles:
    S1: 500
    S2: 1000
  max_strain: 0.1
  series_every: 1
  seeds: [1, 2, 3]
  knob_seeds: 3
  reference:
    dt: 5.0e-5
    tolerance: 1.0e-6
    max_sweeps: 100000
  knobs:
    dt: [5.0e-5, 1.0e-4, 2.0e-4, 5.0e-4, 1.0e-3, 2.0e-3]
    tolerance: [1.0e-2, 1.0e-3, 1.666e-4, 1.0e-5, 1.0e-6]
    max_sweeps: [10, 30, 100, 300, 1000, 3000]
    theta: [0.5, 0.6, 0.75, 1.0]
    face_points: [1, 3, 4, 0]
    margin: [0.05, 0.1, 0.3, 1.0]
    subspace_every: [0, 25]
    velocity: [0.025, 0.05, 0.1, 0.2, 0.4]
    particles: [0.25, 0.5, 1, 2]
  presets:
    # the schema's fast preset: its walls may move 2.5x faster as its step is 2.5x longer
    fast: {dt: 5.0e-4, tolerance: 1.0e-3, max_sweeps: 200, wall_speed_limit: 0.625}
    balanced: {}
    accurate: {dt: 1.0e-4, tolerance: 1.0e-5, max_sweeps: 5000}
