# Between the default and the paper: the paper's width grid (step 0.2) and all five of its
# sizes, with a few hundred piles at L <= 75 and tens beyond -- sized for a 16-core
# workstation overnight:  snakemake --cores 16 --configfile config/midsize.yaml
# Its predicted cost:     python -m pilesim.cost --configfile config/midsize.yaml --cores 16
# Everything not written here takes the package default (results/config_used.yaml).
lengths: [25, 50, 75, 100, 125]
widths: {min: 1.0, max: 7.0, step: 0.2, refine: null}  # the paper's grid: no refinement (the default's would merge in)
piles: {25: 600, 50: 400, 75: 300, 100: 60, 125: 30}
# Piles per job, per L, from `python -m pilesim.cost --configfile config/midsize.yaml --cores 16
# --group-size 1` (suggested_chunking; a local run groups no jobs): 257 jobs instead of 4 449, whose
# start-ups (about 1.1 s each) were a quarter of the study's 5.6 core-hours. Chunking enters no result.
chunk_size: {25: 600, 50: 200, 75: 100, 100: 60, 125: 30}
seed: 2010
figures:
  fig1: {length: 75}
  fig2: {length: 75, widths: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}
