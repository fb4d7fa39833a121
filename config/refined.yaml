# The default study with widths where they matter: once every pile is discharged on the 0.5 grid,
# the widths of the 0.25 grid within 1.0 of each L's coarse sigma_h maximum are added (four per L).
#     snakemake --cores 2 --configfile config/refined.yaml
# results/verification/refinement.md: on the same discharges, the peak fits' chi2/dof halve
# (L = 50: 7.6 -> 4.7; L = 75: 16.0 -> 7.6) and the w_c(50) interval narrows from 0.41 to 0.29
# for 1.34x the CPU of the discharges. The default stays on the plain grid: its piles would have
# to be cut to keep it within a quarter of an hour.
widths: {min: 1.0, max: 7.0, step: 0.5, refine: {step: 0.25, half_width: 1.0}}
