# The default reduced study: the whole figure set on one small machine.
study: default
seed: 1
threads: 2
shapes:
  count: 1000
figures:
  dpi: 200
  gallery_shapes: 12
