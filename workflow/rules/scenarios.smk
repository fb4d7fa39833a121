# Named scenarios: the study again, once per entry of `scenarios:`, with that entry's
# overrides merged into the study's configuration.  Each scenario is a Snakemake module
# of workflow/study.smk (the study's rules only: no verification, movies or beyond) under
# its own folder (scenarios/<name>/results, .../figures, .../logs), with rules renamed
# <name>_*; a scenario's jobs depend only on its own configuration, so adding one reruns
# nothing else.
import os

from pilesim.config import scenario_config, scenario_names

SCENARIOS = scenario_names(config)

for SCENARIO in SCENARIOS:
    # dynamic module and rule names (Snakemake resolves these two variables by value)
    SCENARIO_MODULE = f"scenario_{SCENARIO}"
    SCENARIO_RULES = f"{SCENARIO}_"
    workflow.module(
        name=SCENARIO_MODULE,
        snakefile=os.path.join(workflow.basedir, "workflow", "study.smk"),
        config=scenario_config(config, SCENARIO),
        prefix=f"scenarios/{SCENARIO}",
    )

    use rule * from SCENARIO_MODULE exclude deposit_compile_kernels as SCENARIO_RULES*

    # compiled once for every scenario, by the study's own job: no two jobs write the Numba cache at once
    use rule deposit_compile_kernels from SCENARIO_MODULE as SCENARIO_RULES* with:
        input:
            KERNELS,
