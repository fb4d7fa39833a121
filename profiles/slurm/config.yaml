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

# Derived from the benchmark files of the default run (python -m pilesim.cost prints
# them for any configuration): per pile, deposition takes ~1 s (L=25), ~3.5 s (L=50),
# ~9 s (L=75) and grows ~L^2.2; a discharge ~0.1 / 0.35 / 1.1 s; peak RSS ~250 MB.
# Sized for config/paper.yaml (100 piles per chunk, L up to 125).
set-resources:
  deposit_compile_kernels:
    runtime: 15
    mem_mb: 1000
  deposit_chunk:
    runtime: 240             # 100 piles at L = 125: ~1 h predicted, 4x margin
    mem_mb: 2000
  discharge_chunk:
    runtime: 20              # per chunk; a group of 20 gets 20x this
    mem_mb: 1000
  discharge_snapshot:
    runtime: 15

# One cluster job runs 20 discharge chunks one after the other (tens of minutes at
# paper scale instead of seconds), on one core.
groups:
  discharge_chunk: discharges
group-components:
  discharges: 20
