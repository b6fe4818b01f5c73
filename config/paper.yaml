# Paper scale (Azema, Radjai & Saussine 2009): a 1000-grain library and
# 36 933 polyhedra (S1) and 19 998 spheres (S2).
study: paper
seed: 1
threads: 2
shapes:
  count: 1000
  min_vertices: 8
  max_vertices: 37
  mean_vertices: 19.5
samples:
  S1:
    particles: 36933
  S2:
    particles: 19998
deposit:
  diameters: [0.025, 0.0375, 0.05]
  fractions: [0.50, 0.34, 0.16]
physics:
  friction: 0.5
  wall_friction: 0
  confining: 1.0e+4
  dt: 2.0e-4
shear:
  velocity: 0.1
  max_strain: 0.3
  snapshots: [0.05, 0.1, 0.2, 0.3]
figures:
  dpi: 300
  gallery_shapes: 12
