# The paper's piles (config/paper.yaml) on a refined width grid instead of the paper's 0.2 grid:
# every pile is discharged on the 0.5 grid, then at the widths of the 0.25 grid within 1.0 of each
# L's coarse sigma_h maximum (four per L).
#     snakemake --workflow-profile profiles/slurm --configfile config/paper_refined.yaml --jobs 256
# 98 core-hours (config/paper.yaml: 136), calibrated on the sixteenth landing's default run of the
# 2-core AMD EPYC (README, "Paper scale"). What it gives up: Figs 2-4 have points every 0.5 away from
# each peak, not every 0.2. What it keeps (results/verification/refinement.md, the same discharges for
# every grid): for 0.52-0.56x the discharge CPU of the 0.2 grid, the w_c interval is 0.44 against its
# 0.47 at L = 50 (32 piles) and 0.74 against 0.84 at L = 75 (16 piles).
lengths: [25, 50, 75, 100, 125]
widths: {min: 1.0, max: 7.0, step: 0.5, refine: {step: 0.25, half_width: 1.0}}
piles: {25: 10000, 50: 10000, 75: 5000, 100: 5000, 125: 1000}
# Piles per job, per L, from `python -m pilesim.cost --configfile config/paper_refined.yaml --cores 256`
# (suggested_chunking; config/paper.yaml says why): 0.39 h on 256 cores instead of 3.1 h.
chunk_size: {25: 1000, 50: 125, 75: 50, 100: 20, 125: 10}
seed: 2010
figures:
  fig1: {length: 75}
  fig2: {length: 75, widths: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}
