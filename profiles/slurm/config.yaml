# SLURM (snakemake-executor-plugin-slurm): snakemake --workflow-profile profiles/slurm --configfile config/paper.yaml
# The plugin finds your default account and partition itself; set them below (or pass
# --default-resources slurm_account=... slurm_partition=...) only where your site has no
# default or you must charge another account.  The cheap rules (tables, statistics,
# figures, report) are localrules in the Snakefile: they run on the submitting node.
executor: slurm
jobs: 200                    # cluster jobs in flight at once
latency-wait: 60
rerun-incomplete: true
retries: 1
# SLURM without an accounting database (sacct absent or empty) needs squeue; with
# squeue, slurm.conf must keep finished jobs for MinJobAge >= 120 s.
slurm-status-command: squeue
slurm-logdir: logs/slurm

default-resources:
  # slurm_account: "YOUR_ACCOUNT"
  # slurm_partition: "YOUR_PARTITION"
  runtime: 30                # minutes
  mem_mb: 1000
  cpus_per_task: 1

# From `python -m pilesim.cost --configfile config/paper.yaml --cores 256` calibrated on the
# default run (suggested_set_resources: the longest job of each kind with a 3x margin). Per pile,
# a deposition takes ~0.4 s at L = 25, ~2.5 s at 50, ~7 s at 75, ~14 s at 100 and ~24 s at 125; a
# discharge 0.03-3 s by L and w; peak RSS ~270 MB. paper.yaml sizes its chunks per L so that every
# job carries about the same work (its longest deposition chunk ~7 min, discharge chunk ~1 min).
set-resources:
  deposit_compile_kernels:
    runtime: 15
    mem_mb: 1000
  deposit_chunk:
    runtime: 60              # paper.yaml: ~7 min predicted (paper_uniform.yaml ~10), 6x margin or more
    mem_mb: 2000
  discharge_chunk:
    runtime: 10              # per chunk (paper.yaml: ~1 min); a group of 20 gets 20x this
    mem_mb: 1000
  discharge_snapshot:
    runtime: 15

# One cluster job runs 20 discharge chunks one after the other (some 15-20 min at paper
# scale instead of a minute), on one core. Groups mix chunks of any L, which is why paper.yaml's
# chunks carry equal work: with 100 piles at every L a group of L = 125 chunks took 2.2 h.
groups:
  discharge_chunk: discharges
group-components:
  discharges: 20
