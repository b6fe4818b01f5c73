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
  replicas:
    type: integer
    minimum: 1
    maximum: 1000
    default: 1
    description: >-
      runs of each sample from independent deposits (replica k drawn with seed + k - 1); the series figures
      and the reproduction table show their mean and spread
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
      generator:
        type: string
        enum: [cut, points]
        default: cut
        description: "cut: an ellipsoid cut by random planes, a dozen flat facets meeting at sharp edges (crushed rock); points: the hull of points on an ellipsoid, many small faces (a nearly smooth grain)"
      cut_depth:
        type: number
        minimum: 0
        maximum: 0.9
        default: 0.15
        description: "cut: the planes lie up to this fraction of the ellipsoid's support inside it"
      radial_jitter:
        type: number
        minimum: 0
        maximum: 0.3
        default: 0.03
        description: "points: relative radial noise of the hull points"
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
  samples:
    type: object
    additionalProperties: false
    default: {}
    description: the samples to prepare and shear, S1 polyhedra and S2 spheres, same size distribution
    properties:
      S1:
        type: object
        additionalProperties: false
        default: {}
        description: the polyhedron sample (shapes drawn uniformly from the shape library)
        properties:
          enabled:
            type: boolean
            default: true
            description: prepare and shear this sample
          particles:
            type: integer
            minimum: 10
            maximum: 10000000
            default: 2000
            description: number of polyhedra (paper 36 933)
          threads: &sample_threads
            type: [integer, "null"]
            minimum: 1
            maximum: 256
            default: null
            description: >-
              threads of this sample's compression and shear; null, the study's threads. Thread counts
              never change a result, only its wall time
          initial_solid_fraction:
            type: number
            minimum: 0.01
            maximum: 0.5
            default: 0.08
            description: >-
              true solid fraction of the polyhedra's deposit; their bounding spheres (d/2) must not overlap,
              so it is lower than the spheres' (a grain fills about a third of its bounding sphere)
          compaction_friction:
            type: [number, "null"]
            minimum: 0
            maximum: 10
            default: 0.12
            description: >-
              particle friction while compacting; the packing then settles again at physics.friction and
              sigma0 before the shear (lower packs denser, 0 the densest; null, one equilibrium at
              physics.friction). Default: what reaches the paper's solid fraction 0.60 (docs/samples.md)
      S2:
        type: object
        additionalProperties: false
        default: {}
        description: the sphere sample
        properties:
          enabled:
            type: boolean
            default: true
            description: prepare and shear this sample
          particles:
            type: integer
            minimum: 10
            maximum: 10000000
            default: 2000
            description: number of spheres (paper 19 998)
          threads: *sample_threads
          initial_solid_fraction:
            type: number
            minimum: 0.01
            maximum: 0.5
            description: solid fraction of the deposit; absent, deposit.initial_solid_fraction
          compaction_friction:
            type: [number, "null"]
            minimum: 0
            maximum: 10
            default: 0
            description: >-
              particle friction while compacting; the packing then settles again at physics.friction and
              sigma0 before the shear (lower packs denser, 0 the densest; null, one equilibrium at
              physics.friction). Default: what reaches the paper's solid fraction 0.60 (docs/samples.md)
  deposit:
    type: object
    additionalProperties: false
    default: {}
    description: the loose random placement before compression
    properties:
      diameters:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 100}
        minItems: 1
        default: [0.025, 0.0375, 0.05]
        description: diameters of the size classes in m (paper 2.5, 3.75, 5 cm)
      fractions:
        type: array
        items: {type: number, minimum: 0, maximum: 1}
        minItems: 1
        default: [0.50, 0.34, 0.16]
        description: number fraction of each size class, summing to 1 (paper 50/34/16 %)
      density:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 2700
        description: particle density in kg/m^3 (the study is quasistatic; recorded)
      initial_solid_fraction:
        type: number
        minimum: 0.01
        maximum: 0.5
        default: 0.25
        description: solid fraction of the deposit (well below the compressed ~0.6)
      target_solid_fraction:
        type: number
        minimum: 0.3
        maximum: 0.74
        default: 0.6
        description: solid fraction expected after compression; sizes the box
      aspect_ratio:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 2
        description: H/L after compression (paper 2)
      wall_mass_factor:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 1
        description: wall mass in units of one layer of particles over its face (mean mass x area / mean d^2)
  physics:
    type: object
    additionalProperties: false
    default: {}
    description: contact laws and time stepping shared by compression and shear
    properties:
      friction:
        type: number
        minimum: 0
        maximum: 1.0e+6
        default: 0.5
        description: particle-particle friction coefficient (paper 0.5)
      wall_friction:
        type: number
        minimum: 0
        maximum: 1.0e+6
        default: 0
        description: particle-wall friction coefficient (paper 0)
      restitution:
        type: number
        minimum: 0
        maximum: 1
        default: 0
        description: normal restitution coefficient (paper 0)
      confining:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+12
        default: 1.0e+4
        description: confining stress sigma0 in Pa (paper 1e4)
      dt:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 2.0e-4
        description: time step in s (paper 2e-4)
      theta:
        type: number
        minimum: 0.5
        maximum: 1
        default: 0.5
        description: theta of the Moreau-Jean scheme
      tolerance:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.666e-4
        description: NLGS tolerance (LMGC90's 1.666e-4) of its quadratic-mean test, Quad = sqrt(sum_c |dr_c|_W^2 / sum_c |r_c|_W^2), a sweep's impulse changes against the impulses in each contact's energy norm |x|_W^2 = x^T W_c x
      max_sweeps:
        type: integer
        minimum: 1
        maximum: 100000000
        default: 1000
        description: NLGS sweep cap per step
      sweep_method:
        type: string
        enum: [gauss_seidel, nncg]
        default: gauss_seidel
        description: >-
          how the NLGS sweeps are combined: gauss_seidel (plain sweeps, LMGC90's NLGS) or nncg
          (nonsmooth nonlinear conjugate gradients over the same sweeps: 2-2.5x faster to the same
          natural-map residual on the study's shears, but its critical-state q/p of 1000 spheres
          came out 0.011 higher, beyond the packings' scatter: docs/benchmarks.md)
      subspace_every:
        type: integer
        minimum: 0
        maximum: 100000000
        default: 10
        description: >-
          with gauss_seidel sweeps, every this many sweeps one conjugate-gradient solve of the sticking
          contacts (and of the normal impulses of the other closed ones), repaired by the sweeps that
          follow (subspace minimisation); 0: never (plain sweeps, the default before physics 5); nncg
          takes none. 10 reached plain sweeps' natural-map residual 1.4x (spheres) and 2.1x (polyhedra)
          faster on the default study's shear steps, one thread; whole shears of 1000 spheres and of 500
          polyhedra: q/p, eps_p and z within the packings' scatter. Thin grains: 10:10:1 boxes blew
          apart until conjugate gradients stopped on a curvature ratio of 1e-2 (docs/benchmarks.md)
      subspace_iterations:
        type: integer
        minimum: 1
        maximum: 100000
        default: 10
        description: conjugate-gradient products of each subspace solve (subspace_every)
      newton_points:
        type: integer
        minimum: 0
        maximum: 100000000
        default: 0
        description: >-
          a step whose sweeps stop at the cap with at most this many contact points is finished by a
          semismooth Newton on its assembled problem (a sparse LU per iteration); 0: never, the default.
          On the extremes table's friction-10 scene (64 spheres) 2000 left 3.8 % of the steps unconverged
          against 41 %, for 6x the wall time; on a 319-sphere FCC block it did not help and cost about a
          minute a step; the default study's steps (7000-15000 points) are above any useful limit
          (docs/benchmarks.md, "A Newton finish")
      gravity:
        type: number
        minimum: 0
        maximum: 1000
        default: 0
        description: gravity in m/s^2 along -z (paper 0)
      wall_speed_limit:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 0.25
        description: >-
          largest inward speed of a stress-driven wall in m/s (two opposite walls: half their closing
          speed, so that the box keeps its momentum); each impact overlaps by (1 - theta) dt speed, so
          0.25 keeps it under 1e-3 of the smallest grain at the default dt
      overlap_allowance:
        type: number
        exclusiveMinimum: 0
        maximum: .inf
        default: 0.02
        description: >-
          an overlap deeper than this fraction of the thinner body's thickness (a sphere's diameter, a
          polyhedron's least width) is undone at the end of the step by moving positions alone;
          .inf: never (docs/extremes.md, item 2)
      face_points:
        type: integer
        minimum: 0
        maximum: 4
        enum: [0, 1, 3, 4]
        default: 3
        description: >-
          polyhedra, points of a face-face or face-wall contact: 1 (centroid), 3 (largest triangle, the
          paper's), 4 (largest quadrilateral), 0 (the whole contact polygon)
      feature_tolerance:
        type: number
        minimum: 0
        maximum: 0.5
        default: 1.0e-3
        description: >-
          polyhedra, a vertex within this fraction of the hull's size of its support plane belongs to the
          contact feature, whose points carry the contact
      class_tolerance:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.1
        description: >-
          polyhedra, the contact classes (simple, double, triple) by LMGC90's rule: the vertices within this
          fraction of the smaller centre-to-support distance along the normal (plus half the overlap) make each
          body's feature (0.1, LMGC90's cundall_neighbor: faces within about 3 degrees are parallel); a label for
          the analysis, the points stay those of feature_tolerance; 0, the feature tolerance's class
      margin:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.3
        description: >-
          broad-phase skin (Verlet margin) in units of the smallest particle radius: pairs within the alert
          distance plus this skin are kept, so the pair search need not run every step
  physics_preset:
    type: string
    enum: [fast, balanced, accurate]
    default: balanced
    description: >-
      numerical settings of the study: the physics keys of tradeoff.presets.<name> laid over the schema's
      defaults; a key written under physics wins over the preset
  compress:
    type: object
    additionalProperties: false
    default: {}
    description: isotropic compression and its equilibrium criterion
    properties:
      kinetic_tolerance:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 1.0e-4
        description: kinetic energy per force-bearing particle over sigma0 d^3, at most
      stress_tolerance:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.01
        description: wall stresses and internal mean stress within this fraction of sigma0
      quiet_time:
        type: number
        minimum: 0
        maximum: 1.0e+6
        default: 0.02
        description: the criterion must hold this long (s of simulated time)
      max_time:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 60
        description: give up after this much simulated time (s; simulated, not wall time, which can be days for thousands of polyhedra; see max_wall_time)
      max_wall_time:
        type: number
        minimum: 0
        maximum: 1.0e+7
        default: 0
        description: stop after this many seconds of wall time, leaving a checkpoint that the rerun resumes from (0, no cap)
      checkpoint_every:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 300
        description: seconds of wall time between checkpoints
  shear:
    type: object
    additionalProperties: false
    default: {}
    description: the triaxial compression test
    properties:
      velocity:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 0.1
        description: downward speed of the top wall in m/s (paper 0.1)
      max_strain:
        type: number
        exclusiveMinimum: 0
        maximum: 0.9
        default: 0.3
        description: stop at this vertical strain dH/H0 (paper 0.3)
      snapshots:
        type: array
        items: {type: number, minimum: 0, maximum: 0.9}
        default: [0.05, 0.1, 0.2, 0.3]
        description: vertical strains dH/H0 at which every contact is stored
      series_every:
        type: integer
        minimum: 1
        maximum: 100000000
        default: 10
        description: steps between two rows of the time series
      checkpoint_every:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 300
        description: seconds of wall time between checkpoints
  extremes:
    type: object
    additionalProperties: false
    default: {}
    description: the stability table at the extremes (results/<study>/tradeoff/extremes.csv and .md)
    properties:
      enabled:
        type: boolean
        default: true
        description: run the extremes table as part of the study
      steps_scale:
        type: number
        minimum: 1.0e-4
        maximum: 100
        default: 1
        description: factor on every extreme scene's step count (1 = the documented table, a few minutes)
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
  tradeoff:
    type: object
    additionalProperties: false
    default: {}
    description: >-
      the speed/accuracy study (docs/tradeoff.md): small S1 and S2 samples run deposit, compression and shear at
      each knob value, one knob at a time around the study's physics, against a reference at the most
      accurate settings over several seeds
    properties:
      enabled:
        type: boolean
        default: false
        description: run the trade study as part of the whole study (rule all)
      particles:
        type: object
        additionalProperties: false
        default: {}
        description: sample size of the trade study's runs, per sample (the particles knob scales it)
        properties:
          S1:
            type: integer
            minimum: 10
            maximum: 10000000
            default: 200
            description: polyhedra in a trade-study S1 run
          S2:
            type: integer
            minimum: 10
            maximum: 10000000
            default: 400
            description: spheres in a trade-study S2 run
      max_strain:
        type: number
        exclusiveMinimum: 0
        maximum: 0.9
        default: 0.05
        description: vertical strain dH/H0 at which each trade-study shear stops (one snapshot there)
      series_every:
        type: integer
        minimum: 1
        maximum: 100000000
        default: 1
        description: steps between two series rows (1, so that the largest dt still gives rows to average)
      seeds:
        type: array
        items: {type: integer, minimum: 0, maximum: 9223372036854775807}
        minItems: 2
        uniqueItems: true
        default: [1, 2]
        description: >-
          deposit seeds of the reference and of the particles knob (at least 2, so that an error below the
          spread over seeds is reported as such); the other knobs run on the first knob_seeds of them
      knob_seeds:
        type: integer
        minimum: 1
        maximum: 1000
        default: 1
        description: >-
          how many of the seeds (the first ones) every other knob value, the default and each preset run on;
          a knob's effect gets a confidence interval, and can be resolved, only from 2 seeds on (at most
          len(seeds))
      reference:
        type: object
        additionalProperties: false
        default: {}
        description: the most accurate physics, laid over the study's; errors are measured against its mean over seeds
        properties:
          dt:
            $ref: "#/properties/physics/properties/dt"
            default: 5.0e-5
            description: time step of the reference (s)
          tolerance:
            $ref: "#/properties/physics/properties/tolerance"
            default: 1.0e-6
            description: NLGS tolerance of the reference
          max_sweeps:
            $ref: "#/properties/physics/properties/max_sweeps"
            default: 100000
            description: NLGS sweep cap of the reference
      knobs:
        type: object
        additionalProperties: false
        default: {}
        description: the values of each knob, swept one at a time around the study's physics (an empty list skips the knob)
        properties:
          dt:
            type: array
            items: {$ref: "#/properties/physics/properties/dt"}
            default: [5.0e-5, 1.0e-4, 2.0e-4, 5.0e-4, 1.0e-3, 2.0e-3]
            description: time steps (s)
          tolerance:
            type: array
            items: {$ref: "#/properties/physics/properties/tolerance"}
            default: [1.0e-2, 1.0e-3, 1.666e-4, 1.0e-5, 1.0e-6]
            description: NLGS tolerances
          max_sweeps:
            type: array
            items: {$ref: "#/properties/physics/properties/max_sweeps"}
            default: [10, 30, 100, 300, 1000]
            description: NLGS sweep caps
          theta:
            type: array
            items: {$ref: "#/properties/physics/properties/theta"}
            default: [0.5, 0.75, 1.0]
            description: theta of the Moreau-Jean scheme
          face_points:
            type: array
            items: {$ref: "#/properties/physics/properties/face_points"}
            default: [1, 3, 4, 0]
            description: points per face contact (S1 only; spheres have none)
          margin:
            type: array
            items: {$ref: "#/properties/physics/properties/margin"}
            default: [0.05, 0.1, 0.3, 1.0]
            description: broad-phase skins, in smallest radii
          subspace_every:
            type: array
            items: {$ref: "#/properties/physics/properties/subspace_every"}
            default: []
            description: sweeps between two subspace solves (0 off, plain Gauss-Seidel sweeps); empty by default, so a study measures it only when asked
          velocity:
            type: array
            items: {$ref: "#/properties/shear/properties/velocity"}
            default: [0.025, 0.05, 0.1, 0.2, 0.4]
            description: top-wall speeds (m/s), i.e. inertial numbers
          particles:
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 1000}
            default: [0.25, 0.5, 1, 2]
            description: sample sizes as factors of tradeoff.particles.<sample>, each run on every seed
      presets:
        type: object
        additionalProperties: false
        default: {}
        description: named numerical settings (physics overrides), measured as variants of the trade study and chosen for the whole study by physics_preset
        properties:
          fast:
            type: object
            additionalProperties: false
            # its walls may move 2.5x faster, as its step is 2.5x longer: a stress-driven
            # wall can exert at most m v_lim / (dt A), and the programs refuse a run whose
            # cap is below sigma0
            default: {dt: 5.0e-4, tolerance: 1.0e-3, max_sweeps: 200, wall_speed_limit: 0.625}
            description: coarser step and looser solver, for quick looks
            # the numerical keys a preset may set, each validated as its physics key
            properties: &preset_keys
              dt: {$ref: "#/properties/physics/properties/dt", description: "physics.dt of the preset"}
              theta: {$ref: "#/properties/physics/properties/theta", description: "physics.theta of the preset"}
              tolerance: {$ref: "#/properties/physics/properties/tolerance", description: "physics.tolerance of the preset"}
              max_sweeps: {$ref: "#/properties/physics/properties/max_sweeps", description: "physics.max_sweeps of the preset"}
              face_points: {$ref: "#/properties/physics/properties/face_points", description: "physics.face_points of the preset"}
              margin: {$ref: "#/properties/physics/properties/margin", description: "physics.margin of the preset"}
              wall_speed_limit: {$ref: "#/properties/physics/properties/wall_speed_limit", description: "physics.wall_speed_limit of the preset"}
          balanced:
            type: object
            additionalProperties: false
            default: {}
            description: "the default physics (empty: the schema's defaults)"
            properties: *preset_keys
          accurate:
            type: object
            additionalProperties: false
            default: {dt: 1.0e-4, tolerance: 1.0e-5, max_sweeps: 5000}
            description: finer step and tighter solver
            properties: *preset_keys
required: [study]
