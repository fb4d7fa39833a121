# Past the paper's sizes on a cluster: config/large.yaml and L = 500 (docs/beyond.md, "Past the paper's
# sizes"), under the default protocol unchanged.
#     snakemake --workflow-profile profiles/slurm --configfile config/large_cluster.yaml
# Everything not written here is config/large.yaml's rule, the default study's (config/config.yaml) or
# the package default; a configfile does not include another, so large.yaml's keys are repeated here.
lengths: [125, 175, 250, 500]
# L = 500 by the same rule as the other sizes: the forms' w_c(500) from 4.66 (i) to 9.93 (iv), delta
# 0.321, the 0.25 grid from 3.5 to 11.0 and the anchors 2.5 and 12.0.
widths:
  min: 2.5
  max: 12.0
  step: 0.25
  refine: null
  per_length:
    125: {min: 3.25, max: 5.75, anchors: [2.5, 6.75]}
    175: {min: 3.25, max: 6.75, anchors: [2.5, 7.75]}
    250: {min: 3.5, max: 8.0, anchors: [2.5, 9.0]}
    500: {min: 3.5, max: 11.0, anchors: [2.5, 12.0]}
# L = 500: 8 piles (docs/beyond.md gives how): the best finite and the best unbounded forms part there
# by 2.24 with prediction errors 0.078 and 0.193, so 3 combined standard errors need w_half(500) to
# within 0.71; the least error per pile the default study shows (0.50/sqrt(piles), at L = 75) gives
# that with one pile, and the collapse estimator gives an interval from 5 piles on: 8, the default's
# count at its largest size. One pile per job at L = 500 (a deposition predicted at about 11 min).
piles: {125: 24, 175: 32, 250: 32, 500: 8}
chunk_size: {125: 6, 175: 8, 250: 8, 500: 1}
figures:
  fig1: {length: 125, widths: [2.5, 4.0, 5.25]}
  fig2: {length: 125, widths: [2.5, 3.5, 4.0, 4.5, 5.0, 5.75]}
