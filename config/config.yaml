# The default study: minutes on 2 cores.  Paper scale: config/paper.yaml.
# Only this study's own choices are written here; every other value takes its
# default from the package (docs/model.md lists them, config/schema.yaml
# describes each key) and results/config_used.yaml records the resolved whole.
# The paper's five sizes in about a quarter of an hour on 2 cores. A pile with its 15 discharges
# costs 0.9, 3.6, 11, 32 and 65 CPU-s at L = 25 ... 125 (README, "The bank and the discharges"): 48 and
# 32 piles where they are cheap (with 32, w_c(25) had an interval of +-0.215; 48 cost 9 s of wall),
# fewer where they are not.
lengths: [25, 50, 75, 100, 125]
# The protocol the calibration rule chose from the paper's grains per pile (docs/reproduction.md,
# "The rule applied"): the tensile normal force clipped, and "5 % dispersion" read as a standard
# deviation (d uniform in 1 +- 0.05 sqrt(3)). Params' own defaults are the literal reading (the
# scenario `literal` below); every configuration run with this file inherits these three values.
params: {clip_tensile: true, diameter_min: 0.9134, diameter_max: 1.0866}
# The 0.5 grid for every pile, then the two widths of the 0.25 grid beside each L's coarse sigma_h
# maximum (a checkpoint after every coarse discharge): at L = 75 ... 125 the whole drop of sigma_h
# falls between two or three coarse points, and on the coarse grid alone one sample fitted spikes
# (chi^2/dof 12-15) and lost w_c(100). Within 1.0 (four widths) measured no better on the same
# discharges and costs twice as much (README, "What the default study gives"; refinement.md of the
# verification). On the same coarse discharges with these widths: w_c at all five sizes.
widths: {min: 1.0, max: 7.0, step: 0.5, refine: {step: 0.25, half_width: 0.5}}
piles: {25: 48, 50: 32, 75: 24, 100: 16, 125: 8}
# Piles per job, per L: a job's start-up (interpreter, imports, kernel cache: about 1.3 s) cost more
# than the eight discharges of a job at L = 25 (0.03 s each), so every size runs all its piles in one
# job per width (5 deposition and 75 coarse discharge jobs instead of 16 and 208; the same results):
# two cores stay busy on the other sizes' jobs, and the refinement's 30 s of start-ups are saved.
chunk_size: {25: 48, 50: 32, 75: 24, 100: 16, 125: 8}
seed: 2010

figures:
  fig2: {widths: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}

# Beyond the paper (snakemake --cores 2 beyond; the default target does not run them).
# `literal`: the paper's open choices read literally (0.2.0's protocol: the force law unclipped,
# d uniform in [0.95, 1.05]) at every size with the study's piles, for the predictions side by side
# (docs/reproduction.md). The dispersion scenarios widen the study's size range at the same mean
# diameter, with half its piles at the three smaller sizes (their Figs 1 and 2 at L = 75 even
# under a configuration that draws the study's at another size).
scenarios:
  literal:
    params: {clip_tensile: false, diameter_min: 0.95, diameter_max: 1.05}
  dispersion_20:
    params: {diameter_min: 0.8, diameter_max: 1.2}
    lengths: [25, 50, 75]
    piles: {25: 32, 50: 16, 75: 16}
    chunk_size: {25: 32, 50: 16, 75: 8}
    figures: {fig1: {length: 75}, fig2: {length: 75}}
  dispersion_40:
    params: {diameter_min: 0.6, diameter_max: 1.4}
    lengths: [25, 50, 75]
    piles: {25: 32, 50: 16, 75: 16}
    chunk_size: {25: 32, 50: 16, 75: 8}
    figures: {fig1: {length: 75}, fig2: {length: 75}}
