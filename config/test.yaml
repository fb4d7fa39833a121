# Tiny, for CI: every rule runs, all five figures are drawn, in about a minute.
lengths: [10, 15]
widths: {min: 1.0, max: 6.0, step: 1.0, refine: {step: 0.5, half_width: 1.0}}
piles: {10: 4, 15: 4}
chunk_size: 2
seed: 7
deposition: {min_layers: 10}
statistics: {bootstrap: 200}
figures:
  fig1: {length: 15, widths: [1.0, 4.0], outcomes: [clog, collapse], candidates: 4}
  fig2: {length: 15}
verification:
  length: 10
  piles: 3
  widths: [1.0, 2.0, 4.0]
  stiff_kn: [1.0e+3, 1.0e+5]
  kt_over_kn: [1.0]
  leaves_out_steps: 2000
  free_fall_length: 10
  seeds: 4
  stop_rule_lengths: [10]
  stop_rule_piles: 1
  stop_rule_margins: [3.0]
  stop_rule_creep: [0.001]
  dt_lengths: [10]
  dt_piles: [3]
  dt_safeties: [0.04, 0.16]
  dt_stage_safeties: [0.04, 0.16]
  rain_stop_windows: [10, 5]
  pile_count_lengths: [10]
  pile_count_piles: [2]
  scatter_lengths: [15]
  scatter_piles: [4]
  scatter_seeds: [3, 4]
  batches: 2
  sleep_bound_lengths: [10, 15]
  sleep_bound_piles: [1, 1]
  refine_lengths: [15]
  refine_piles: [4]
  refine_grids:
    uniform_0.5: {min: 1.0, max: 4.0, step: 0.5}
    refined_1.0_0.5: {min: 1.0, max: 4.0, step: 1.0, refine: {step: 0.5, half_width: 1.0}}
