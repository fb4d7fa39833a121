# The default study with a wider refinement: once every pile is discharged on the 0.5 grid, the
# widths of the 0.25 grid within 1.0 of each L's coarse sigma_h maximum are added (four per L; the
# default adds the two within 0.5).
#     snakemake --cores 2 --configfile config/refined.yaml
# On the default run's discharges (README, "What the default study gives") it fitted no better than the default's
# two widths, for twice their cost; results/verification/refinement.md compares both with the
# uniform 0.5 and 0.2 grids on the same discharges.
widths: {min: 1.0, max: 7.0, step: 0.5, refine: {step: 0.25, half_width: 1.0}}
