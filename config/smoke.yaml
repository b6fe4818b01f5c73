# CI: tiny, seconds. Every stage runs for real on a toy problem.
study: smoke
seed: 7
threads: 2
shapes:
  count: 40
figures:
  dpi: 80
  gallery_shapes: 6
