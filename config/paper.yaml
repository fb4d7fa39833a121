# The paper's statistics (Magalhaes, Moreira & Atman): its five sizes and its piles, 465 000
# discharges, on the default study's widths. Every pile is discharged on the 0.5 grid; then, at each
# L, at the two widths of the 0.25 grid beside the coarse sigma_h maximum (the workflow's checkpoint
# chooses them from these piles' own sigma_h).
#     snakemake --workflow-profile profiles/slurm --configfile config/paper.yaml --jobs 256
# What it gives up: Figs 2-4 have a point every 0.5 (0.25 at each peak), not every 0.2.
# What it keeps: on the same discharges of six independent banks, w_c within a few hundredths of the
# paper's uniform 0.2 grid's (+0.01 +- 0.04 at L = 50, -0.05 +- 0.04 at L = 75; README, "Paper scale"),
# for about 0.65 of its core-hours. The paper's own uniform 0.2 grid: config/paper_uniform.yaml.
# Everything not written here takes the package default (results/config_used.yaml).
lengths: [25, 50, 75, 100, 125]
widths: {min: 1.0, max: 7.0, step: 0.5, refine: {step: 0.25, half_width: 0.5}}
piles: {25: 10000, 50: 10000, 75: 5000, 100: 5000, 125: 1000}
# Piles per job, per L, from `python -m pilesim.cost --configfile config/paper.yaml --cores 256`
# (suggested_chunking): each job carries about the same work, so the cluster job that discharges one
# bank chunk at the 13 coarse widths (profiles/slurm) is about as long at L = 125 as at L = 25 (some
# 5-9 min). With 1000 / 125 / 50 / 25 / 10 (before b2b2b84) the wall on 256 cores was the
# same for 50 % more jobs (7 841 against 5 169). Chunking enters no result.
chunk_size: {25: 1250, 50: 250, 75: 50, 100: 40, 125: 20}
seed: 2010
figures:
  fig1: {length: 75}
  fig2: {length: 75, widths: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}
