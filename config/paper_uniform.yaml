# The paper's statistics (Magalhaes, Moreira & Atman) on the paper's own uniform 0.2 width grid:
# 961 000 discharges, about 1.5x the core-hours of config/paper.yaml (the same piles on the 0.5 grid,
# with the 0.25 widths beside each sigma_h peak). For Figs 2-4 with a point every 0.2 at every width.
# Everything not written here takes the package default (results/config_used.yaml).
lengths: [25, 50, 75, 100, 125]
widths: {min: 1.0, max: 7.0, step: 0.2, refine: null}  # the paper's grid: no refinement (the default's would merge in)
piles: {25: 10000, 50: 10000, 75: 5000, 100: 5000, 125: 1000}
# Piles per job, per L, from `python -m pilesim.cost --configfile config/paper_uniform.yaml --cores 256`
# (suggested_chunking): each job carries about the same work, so the cluster job that discharges one
# bank chunk at the 31 widths (profiles/slurm) is about as long at L = 125 as at L = 25. With 100 piles
# at every L a group of 20 chunks at L = 125 took 2.2 h and set a 2.9 h wall on 256 cores; these take
# about 0.55 h (groups of 13-22 min). Chunking enters no result.
chunk_size: {25: 1250, 50: 250, 75: 50, 100: 40, 125: 20}
seed: 2010
figures:
  fig1: {length: 75}
  fig2: {length: 75, widths: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}
