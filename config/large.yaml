# Past the paper's sizes on a 2-core workstation: L = 125 and 175 under the default protocol unchanged,
# to test the joint fit's predictions of w_c(L) (docs/beyond.md, "Past the paper's sizes"), fixed
# with them before any pile larger than L = 125 is deposited. L = 250, first planned here, is cut
# before any run: from L = 200 on the default rain presses some of the bank's piles past the overlap
# limit (docs/beyond.md, "What the default protocol reaches").
#     snakemake --cores 2 --configfile config/large.yaml
# Everything not written here is the default study's (config/config.yaml) or the package default.
lengths: [125, 175]
# The widths, by the rule of docs/beyond.md fixed before the runs: at each L the 0.25-grid points from
# the smallest of the four forms' w_c(L) minus 3 delta(L) to the largest plus 3 delta(L) (delta of form
# (i): 0.293, 0.299 at L = 125, 175), rounded outwards, plus a clogged anchor at w = 2.5 and
# a collapsed one 1.0 above the last; no refinement (the grid is already the fine one).
widths:
  min: 2.5
  max: 7.75
  step: 0.25
  refine: null
  per_length:
    125: {min: 3.25, max: 5.75, anchors: [2.5, 6.75]}
    175: {min: 3.25, max: 6.75, anchors: [2.5, 7.75]}
# The piles, chosen with `python -m pilesim.cost` calibrated on the default study of 0.7.0 to finish
# within about 4 hours on 2 cores with L = 250 (docs/beyond.md gives the prediction), kept without it;
# per-pile seeds: L = 125's first 8 piles are the default study's own, L = 175's 32 are the piles whose
# rain docs/rain_overlap_piles.csv measured.
piles: {125: 24, 175: 32}
# four chunks per size: both cores busy at every size, and no deposition job longer than about 20 min
chunk_size: {125: 6, 175: 8}
figures:
  fig1: {length: 125, widths: [2.5, 4.0, 5.25]}
  fig2: {length: 125, widths: [2.5, 3.5, 4.0, 4.5, 5.0, 5.75]}
