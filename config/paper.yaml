# Paper scale (Azema, Radjai & Saussine 2009): a 1000-grain library,
# 36 933 polyhedra (S1) and 19 998 spheres (S2).
study: paper
seed: 1
threads: 2
shapes:
  count: 1000
  min_vertices: 8
  max_vertices: 37
  mean_vertices: 19.5
figures:
  dpi: 300
  gallery_shapes: 12
