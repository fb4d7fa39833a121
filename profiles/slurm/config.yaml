# SLURM (snakemake-executor-plugin-slurm): snakemake --workflow-profile profiles/slurm --configfile config/paper.yaml
# The plugin finds your default account and partition itself; set them below (or pass
# --default-resources slurm_account=... slurm_partition=...) only where your site has no
# default or you must charge another account.  The cheap rules (tables, statistics,
# figures, report) are localrules in the Snakefile: they run on the submitting node.
executor: slurm
# The kernels' numerics (config key `numerics`, docs/model.md): portable, the same bits on every node
# whatever its CPU by construction, so a cluster run's files equal a laptop's. `native` gives the
# same bits (tested on each machine the tests run on) about 1.25x faster; `fast` (fused
# multiply-adds) would make each node's piles depend on its CPU model.
config:
  - numerics=portable
jobs: 200                    # cluster jobs in flight at once
# On a cluster --cores does not limit the jobs in flight (jobs: does); Snakemake uses it to size a
# group job. The plugin runs a group's chunks one after another (--jobs 1 inside the job), so a group
# must ask for one core and the sum of its chunks' runtimes. Without this line a group of 20 chunks
# asked for 20 cores, 20x the memory and one chunk's runtime: unschedulable on a small node, and at
# paper scale killed at its time limit. (It also caps threads: of the local rules, statistics_peaks
# then fits its bootstrap on one core of the submitting node.)
cores: 1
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
# job carries about the same work (its longest deposition chunk ~10 min, discharge chunk ~1 min).
set-resources:
  deposit_compile_kernels:
    runtime: 15
    mem_mb: 1000
  deposit_chunk:
    runtime: 60              # paper.yaml and paper_uniform.yaml: ~10 min predicted, 6x margin
    mem_mb: 2000
  discharge_chunk:
    runtime: 10              # per chunk (paper.yaml: ~1 min); a group of 13 (paper.yaml) gets 13x this
    mem_mb: 1000
  discharge_snapshot:
    runtime: 15

# One cluster job runs the discharges of one bank chunk at every width of the coarse grid, one after
# the other on one core (13 in paper.yaml, 5-9 min at paper scale instead of a minute each; the
# refined widths of that chunk make a second, smaller group after the checkpoint), and reads one bank
# file. The group is named by the chunk's wildcards, so it cannot hold more than that chunk's widths:
# with one group name for every chunk and group-components 20, Snakemake 9 merges the groups again at
# each update of its DAG (groups of 20 groups at the second; the real-SLURM test saw all 24 chunks of
# config/test.yaml in one group), and a group of hundreds of chunks asks for days.
groups:
  discharge_chunk: discharges_L{L}_k{k}
group-components:
  discharges_L{L}_k{k}: 1000 # every width of the chunk (limits.max_widths allows 400 by default)
