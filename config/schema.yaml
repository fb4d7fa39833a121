$schema: "https://json-schema.org/draft/2020-12/schema"
title: pilesim workflow configuration
description: >
  Lengths L, outlet widths w, piles per L and the physics, numerics and protocol
  values of pilesim.Params, DepositionProtocol and DischargeProtocol.  Unknown
  keys are errors, so a typo stops the run before any job.  The schema checks
  types and ranges only: every default has one source, the package's dataclass
  that uses it (pilesim.config.resolve fills them in).
type: object
additionalProperties: false
required: [lengths, widths, piles, chunk_size, seed]
properties:
  scenarios:
    type: object
    description: >
      name -> overrides of any key of this configuration (merged key by key into the study's);
      each runs as its own copy of the workflow under scenarios/<name>/ (target: beyond)
    additionalProperties: {type: [object, "null"]}
  beyond:
    type: object
    additionalProperties: false
    properties:
      bootstrap: {type: integer, minimum: 0, description: "replicates of the finite-or-vanishing fits"}
      style: {type: object, description: "matplotlib rcParams of figures/beyond/"}
  numerics:
    description: >
      how the kernels are compiled (pilesim.core.compile): portable (default) for LLVM's generic
      CPU without contraction, the same bits on every CPU by construction; native for the host's
      CPU without contraction, the same bits (tested) and faster; fast for the host with fused
      multiply-adds, whose piles are other samples of the same study on every other kind of CPU
    enum: [portable, native, fast]
  lengths:
    description: floor lengths L (in mean diameters)
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
  widths:
    description: outlet widths w = min, min + step, ..., max
    type: object
    additionalProperties: false
    required: [min, max, step]
    properties:
      min: {type: number, minimum: 0}
      max: {type: number, minimum: 0}
      step: {type: number, exclusiveMinimum: 0}
      per_length:
        description: >-
          L -> {min, max, anchors}: at that L only the grid's points between min and max are
          discharged (same step, same refinement), and the anchors (grid points outside them, e.g. a
          clogged and a collapsed end); the other sizes keep min ... max
        type: object
        additionalProperties:
          type: object
          additionalProperties: false
          required: [min, max]
          properties:
            min: {type: number, minimum: 0}
            max: {type: number, minimum: 0}
            anchors: {type: array, items: {type: number, minimum: 0}}
      refine:
        description: >-
          widths added inside each L's peak window after the coarse grid is discharged: every
          step within half_width of the coarse w of largest sigma_h (null = the coarse grid only)
        type: ["object", "null"]
        additionalProperties: false
        required: [step, half_width]
        properties:
          step: {type: number, exclusiveMinimum: 0, description: "divides widths.step a whole number of times"}
          half_width: {type: number, exclusiveMinimum: 0}
  piles:
    description: bank piles per L (a multiple of chunk_size)
    type: object
    additionalProperties: {type: integer, minimum: 1}
  chunk_size:
    description: >
      piles per deposition and per discharge job: one number for every L, or one per L
      (a job then carries about the same work at every size)
    oneOf:
      - {type: integer, minimum: 1}
      - {type: object, additionalProperties: {type: integer, minimum: 1}}
  seed:
    description: base seed; pile k at length L uses the stream (seed, L, k)
    type: integer
    minimum: 0
  params:
    description: pilesim.Params (contact law and numerics); omitted keys take the paper defaults
    type: object
    additionalProperties: false
    properties:
      kn: {type: number, exclusiveMinimum: 0}
      kt: {type: number, minimum: 0}
      mu: {type: number, minimum: 0}
      damping_ratio: {type: number, minimum: 0}
      clip_tensile: {type: boolean}
      gravity: {type: number, exclusiveMinimum: 0, description: the workflow rains grains; it needs gravity}
      diameter_min: {type: number, exclusiveMinimum: 0}
      diameter_max: {type: number, exclusiveMinimum: 0}
      dt: {type: [number, "null"], exclusiveMinimum: 0}
      dt_safety: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      skin: {type: number, exclusiveMinimum: 0}
      max_overlap: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.3}
      removal_depth: {type: number, exclusiveMinimum: 0}
      damping_mass: {enum: [pair, lightest, heaviest]}
      tangential_law: {enum: [truncated, printed]}
      force_unit: {enum: [grain, stack]}
  deposition:
    description: pilesim.deposition.DepositionProtocol
    type: object
    additionalProperties: false
    properties:
      grains_per_layer: {type: [integer, "null"], minimum: 1}
      layer_interval: {type: [number, "null"], exclusiveMinimum: 0}
      release_height: {type: [number, "null"], exclusiveMinimum: 0}
      stationary_window: {type: integer, minimum: 1}
      stationary_tolerance: {type: number, minimum: 0}
      min_layers: {type: integer, minimum: 1}
      max_layers: {type: [integer, "null"], minimum: 1}
      insert_margin: {type: number, minimum: 0}
      insert_interval: {type: number, exclusiveMinimum: 0}
      simulate_free_fall: {type: boolean}
      relax_dt_safety: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 1}
      rain_dt_safety: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 1}
      equilibrium: {$ref: "#/$defs/equilibrium"}
  discharge:
    description: pilesim.discharge.DischargeProtocol
    type: object
    additionalProperties: false
    properties:
      detect_arch: {type: boolean}
      stop: {enum: [static, answer], description: "static: the whole heap at rest; answer: the hole's neighbourhood"}
      answer_margin: {type: number, minimum: 0}
      dt_safety: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 1}
      hole_edges:
        enum: [exact, lattice]
        description: "exact: the hole's two border disks moved (at most d/20) so the free gap is w; lattice: whole floor sites removed only (0.3.0's hole)"
      equilibrium: {$ref: "#/$defs/equilibrium"}
  statistics:
    type: object
    additionalProperties: false
    properties:
      bootstrap: {type: integer, minimum: 20}
      confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      peak: {enum: [gaussian, lorentzian]}
      peak_window:
        description: fit sigma_h(w) within this distance of its largest point (null = all widths)
        type: [number, "null"]
        exclusiveMinimum: 0
      w_c_error_scale:
        description: >-
          every w_c(L) interval widened about its estimate by this factor over the pile bootstrap's
          (1 = the bootstrap as it is): one number, or one per L (an L not listed takes the nearest
          listed L's); measured by the verification study critical_width_scatter (independent banks), or on
          a study's own bank by critical_width_batches
        oneOf:
          - {type: number, minimum: 1, maximum: 10}
          - type: object
            minProperties: 1
            additionalProperties: {type: number, minimum: 1, maximum: 10}
      peak_weights:
        description: >-
          what the peak fits weight sigma_h(w) by, the piles' fit and every bootstrap replicate's:
          bootstrap (the pile bootstrap's error of sigma_h) or delta (the delta-method error from
          the piles' own moments, which does not move with the replicate count)
        enum: [bootstrap, delta]
      collapse_link:
        description: >-
          the link F of the collapse probability P_c = F((w - w_c(L)) / delta(L)): aic (the link of the
          smallest AIC summed over the sizes, docs/model.md "The collapse probability") or one named
        enum: [aic, logit, probit, cloglog]
  verification:
    description: the verification target (snakemake verification)
    type: object
    additionalProperties: false
    properties:
      length:
        description: "L of the statistical-accuracy study"
        type: number
        exclusiveMinimum: 0
      piles:
        description: "its piles"
        type: integer
        minimum: 2
      widths:
        description: "its widths: below, near and above the transition at L = 25"
        type: array
        items: {type: number, minimum: 0}
      stiff_kn:
        description: "k_n of the stability study"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      kt_over_kn:
        description: "k_t/k_n of the stability study"
        type: array
        items: {type: number, minimum: 0}
      leaves_out_steps:
        description: "steps of each leaves-out timing"
        type: integer
        minimum: 100
      free_fall_length:
        description: "L of the free-fall comparison"
        type: number
        exclusiveMinimum: 0
      seeds:
        description: "piles of the free-fall comparison (the two rains are different trajectories, so their wall times differ by chaos: with 4 piles a saving came out anywhere from +13 % to −43 %)"
        type: integer
        minimum: 2
      stop_rule_lengths:
        description: "L of the stop-rule study (every width of the grid): every size of the default study"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      stop_rule_piles:
        description: "its piles per L (6 × 5 L × 13 widths = 390 discharges by default)"
        type: integer
        minimum: 1
      stop_rule_margins:
        description: "the neighbourhood margins it tries (`discharge.answer_margin`)"
        type: array
        items: {type: number, minimum: 0}
      stop_rule_creep:
        description: "the creep tolerances it tries (in d̄: no grain moved more than this between two checks, none in the hole)"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      dt_lengths:
        description: "L of the time-step study of every observable"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      dt_piles:
        description: "its piles per L"
        type: array
        items: {type: integer, minimum: 2}
      pile_count_lengths:
        description: "L of the pile-count study (N under each open choice of the deposition protocol)"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      pile_count_piles:
        description: "its piles per L (the same piles under every choice)"
        type: array
        items: {type: integer, minimum: 2}
      pile_count_choices:
        description: "the named choices it deposits (pilesim.verification.pile_count.CHOICES, or two joined by +); stack_units is left out by default, its piles cost sqrt(N_stack(L)) times the steps (89 at L = 125)"
        type: array
        minItems: 1
        items: {type: string}
      scatter_lengths:
        description: "L of the study of w_c's bootstrap error: independent banks' scatter against their own errors (`results/verification/critical_width_scatter*.csv`), which measures `statistics.w_c_error_scale`"
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
      scatter_piles:
        description: "piles of each bank at each of those L (the default study's)"
        type: array
        items: {type: integer, minimum: 2}
      scatter_seeds:
        description: "one bank per seed and L, each discharged at every width; none is the study's own seed, so the default run's banks can be set against them"
        type: array
        items: {type: integer, minimum: 0}
        minItems: 2
        uniqueItems: true
      batches:
        description: "the disjoint batches of consecutive piles the study's own bank splits into at every L: each batch's w_c against the whole bank's bootstrap error and its own (`results/verification/critical_width_batches*.csv`; docs/reproduction.md, \"The precision run's own error\")"
        type: integer
        minimum: 2
      sleep_bound_lengths:
        description: "L of the study of what sleeping grains could save in the deposition (`results/verification/sleep_bound.csv`): the share of the rain's and the relaxation's grain-steps on grains that are still"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      sleep_bound_piles:
        description: "its piles per L (the bank's own: the same seed and protocol)"
        type: array
        items: {type: integer, minimum: 1}
      sleep_bound_speeds:
        description: "speed thresholds (sqrt(g d̄)): a still grain's speed and surface spin speed |ω| d/2 are below it"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      sleep_bound_forces:
        description: "force thresholds: a still grain's net force and torque changed by less than this many of its weight (and weight times radius) since the last sample"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      sleep_bound_rest_samples:
        description: "samples a grain must have been still before its grain-steps count as asleep (the time to fall asleep)"
        type: integer
        minimum: 0
      sleep_bound_sample_steps:
        description: "steps between two samples of the state"
        type: integer
        minimum: 1
      refine_lengths:
        description: "L of the study of what a refined width grid buys (`results/verification/refinement.csv`)"
        type: array
        items: {type: number, exclusiveMinimum: 0}
      refine_piles:
        description: "its piles per L (the same discharges serve every grid)"
        type: array
        items: {type: integer, minimum: 2}
      refine_grids:
        description: "the grids compared, each as the top-level `widths` (refined_<coarse step>_<fine step>_<half width>)"
        type: object
        additionalProperties: {type: object, required: [min, max, step], properties: {min: {type: number, minimum: 0}, max: {type: number, minimum: 0}, step: {type: number, exclusiveMinimum: 0}, refine: {type: [object, 'null']}}}
      dt_safeties:
        description: "its steps, as fractions of the stability bound; the finest is the reference"
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      dt_stage_safeties:
        description: "the steps of the three one-stage studies (`dt_discharge`: one bank discharged at each; `dt_relaxation`: one rain relaxed at each; `dt_rain`: independent rains at each; the banks of the last two discharged at every width), at `dt_lengths` with `dt_piles`; the finest is the reference"
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      rain_stop_windows:
        description: "the stationary windows (layers) of the rain's stop rule compared by `rain_stop` (one bank per window, each discharged at every width), at `dt_lengths` with `dt_piles`; the longest is the reference"
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: integer, minimum: 1}
  limits:
    description: >
      sane upper bounds that stop a mistyped value before it runs for days or
      hangs building the job graph; raise them to lift them
    type: object
    additionalProperties: false
    properties:
      max_length: {type: number, exclusiveMinimum: 0}
      max_widths: {type: integer, minimum: 1}
      max_piles: {type: integer, minimum: 1}
  figures:
    type: object
    additionalProperties: false
    properties:
      fig1:
        type: object
        additionalProperties: false
        properties:
          length: {type: [number, "null"], description: "the L shown; null: the largest L run"}
          widths: {type: array, items: {type: number, minimum: 0}}
          outcomes:
            type: array
            items: {enum: [clog, collapse]}
            description: "with pile null: how the discharge at each width must end for a pile to be shown"
          candidates: {type: integer, minimum: 1, description: "with pile null: bank piles 0 .. candidates-1 are tried"}
          pile: {type: [integer, "null"], minimum: 0, description: "null: chosen by rule (outcomes, candidates)"}
          style: {type: object}
      fig2:
        type: object
        additionalProperties: false
        properties:
          length: {type: [number, "null"], description: "the L shown; null: the largest L run"}
          widths: {type: [array, "null"], items: {type: number}, description: "null: every width run"}
          style: {type: object}
      fig3: {$ref: "#/$defs/figure"}
      fig4: {$ref: "#/$defs/figure"}
      fig5: {$ref: "#/$defs/figure"}
$defs:
  figure:
    type: object
    additionalProperties: false
    properties:
      style: {type: object, description: matplotlib rcParams for this figure only}
  equilibrium:
    type: object
    additionalProperties: false
    properties:
      force_tolerance: {type: number, minimum: 0}
      kinetic_tolerance: {type: number, minimum: 0}
      weight_tolerance: {type: number, minimum: 0}
      max_sliding: {type: integer, minimum: 0}
      check_interval: {type: number, exclusiveMinimum: 0}
      confirmations: {type: integer, minimum: 1}
      max_time: {type: number, exclusiveMinimum: 0}
