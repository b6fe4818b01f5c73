$schema: "http://json-schema.org/draft-07/schema#"
title: polyshear study configuration
description: >
  One study: the shape library, the two samples (S1 polyhedra, S2 spheres), their
  preparation and shear, and the analysis. Every key has a type, a range and a default.
type: object
additionalProperties: false
properties:
  study:
    type: string
    pattern: "^[A-Za-z0-9_.-]+$"
    description: name of the study; outputs go to results/<study>/
  seed:
    type: integer
    minimum: 0
    maximum: 9223372036854775807
    default: 1
    description: master random seed (same seed, same results)
  threads:
    type: integer
    minimum: 1
    maximum: 256
    default: 2
    description: threads for each multi-threaded stage
  shapes:
    type: object
    additionalProperties: false
    default: {}
    description: the library of irregular convex polyhedra (the paper's 1000 scanned ballast grains)
    properties:
      count:
        type: integer
        minimum: 1
        maximum: 1000000
        default: 1000
        description: number of shapes in the library (paper 1000)
      min_vertices:
        type: integer
        minimum: 4
        maximum: 1000
        default: 8
        description: fewest vertices of a shape (paper 8)
      max_vertices:
        type: integer
        minimum: 4
        maximum: 1000
        default: 37
        description: most vertices of a shape (paper 37)
      mean_vertices:
        type: number
        minimum: 4
        maximum: 1000
        default: 19.5
        description: target mean vertex count of the library (paper 20; faces = 2 V - 4)
      elongation:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 2
        maxItems: 2
        default: [0.6, 0.9]
        description: "[min, max] of the ellipsoid axis ratio b/a the hull points lie on"
      flatness:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 2
        maxItems: 2
        default: [0.6, 0.9]
        description: "[min, max] of the ellipsoid axis ratio c/b"
      radial_jitter:
        type: number
        minimum: 0
        maximum: 0.3
        default: 0.03
        description: relative radial noise of the hull points
      min_face_angle_deg:
        type: number
        minimum: 0
        maximum: 30
        default: 4.0
        description: "sliver rule: smallest interior angle of every triangular face (degrees)"
      import:
        type: array
        items: {type: string, minLength: 1}
        default: []
        description: mesh files (OFF, OBJ, STL, PLY) of scanned grains; when given they replace generation
  figures:
    type: object
    additionalProperties: false
    default: {}
    description: figure rendering
    properties:
      dpi:
        type: integer
        minimum: 50
        maximum: 1200
        default: 200
        description: resolution of the PNG figures
      gallery_shapes:
        type: integer
        minimum: 1
        maximum: 100
        default: 12
        description: number of grains shown in figure 2
required: [study]
