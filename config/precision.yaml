# The paper's precision on w_c(inf): the default study with four times its piles at every size, so
# that the 95 % interval of w_c(inf) shrinks to about half the default's (goal: a half-width of at
# most 0.15, against the paper's 5.0 +- 0.1). About four times the default study's time on 2 cores:
#     snakemake --cores 2 --configfile config/precision.yaml
# Everything not written here is the default study's (config/config.yaml) or the package default.
piles: {25: 192, 50: 128, 75: 96, 100: 64, 125: 32}
# two chunks per size, so that both cores share each size's depositions and discharges
chunk_size: {25: 96, 50: 64, 75: 48, 100: 32, 125: 16}
