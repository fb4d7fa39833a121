# The laptop: local execution on 2 cores (snakemake --workflow-profile profiles/default).
cores: 2
rerun-incomplete: true
printshellcmds: false
