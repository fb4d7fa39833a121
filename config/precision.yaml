# The paper's precision on w_c(inf): the default study with five times its piles at every size (goal: a
# 95 % interval of w_c(inf) with a half-width of at most 0.15, against the paper's 5.0 +- 0.1).
# Why five, fixed before the run: with four times the piles (commit a0c6f38) the interval's half-width
# was 0.153 (0.159 below, 0.148 above); if an interval narrows as 1/sqrt(piles), 4.5x predicts 0.150
# below (not clear of the goal) and 5x 0.142 below, 0.132 above: the smallest half-step multiple whose
# prediction clears it on both sides. The result is reported as it fell, and the piles are not changed
# after it (docs/reproduction.md, "The paper's precision"). About five times the default's time:
#     snakemake --cores 2 --configfile config/precision.yaml
# Everything not written here is the default study's (config/config.yaml) or the package default.
# Per-pile seeds: the first 192/128/96/64/32 piles are those of the four-times run.
piles: {25: 240, 50: 160, 75: 120, 100: 80, 125: 40}
# two chunks per size, so that both cores share each size's depositions and discharges
chunk_size: {25: 120, 50: 80, 75: 60, 100: 40, 125: 20}
# The widening of every w_c(L) interval, measured on this study's own bank by the rule fixed in
# docs/reproduction.md ("The precision run's own error") before it was measured (commit ec74a7a): the
# bank split into five batches per L, their w_c's scatter in the whole bank's bootstrap error pooled
# over the five L, r = 1.439 on 20 degrees of freedom, s = max(1, r t/z) = 1.531
# (results/verification/critical_width_batches_summary.csv of this study). It replaces the default's
# 1.4 / 2.1, measured by independent banks at the default's piles.
statistics: {w_c_error_scale: 1.531}
