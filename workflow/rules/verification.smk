# Verification (snakemake --cores 2 verification): one rule file per study under
# verification/, named after its study; their scripts call pilesim.pipeline.verification, which
# hands each to its study in pilesim.verification.  This target runs them all.


include: "verification/work_precision.smk"
include: "verification/statistical_accuracy.smk"
include: "verification/critical_width_vs_piles.smk"
include: "verification/stability.smk"
include: "verification/extreme_cases.smk"
include: "verification/leaves_out.smk"
include: "verification/stop_rule.smk"
include: "verification/dt_observables.smk"
include: "verification/dt_defaults.smk"
include: "verification/dt_stage.smk"
include: "verification/rain_stop.smk"
include: "verification/figures.smk"
include: "verification/pile_count.smk"
include: "verification/critical_width_scatter.smk"
include: "verification/critical_width_batches.smk"
include: "verification/collapse_batches.smk"
include: "verification/refinement.smk"
include: "verification/sleep_bound.smk"


rule verification:
    input:
        rules.verification_refinement.output,
        rules.verification_dt_defaults.output,
        rules.verification_pile_count.output,
        rules.verification_figures.output,
        rules.verification_stability.output,
        rules.verification_extreme_cases.output,
        rules.verification_leaves_out.output,
        rules.verification_stop_rule.output,
        rules.verification_dt_observables.output,
        rules.verification_rain_stop.output,
        rules.verification_critical_width_scatter.output,
        rules.verification_critical_width_batches.output,
        rules.verification_collapse_batches.output,
        rules.verification_sleep_bound.output,
        expand(
            "results/verification/dt_{stage}_verdict.csv",
            stage=["discharge", "relaxation", "rain"],
        ),
    localrule: True
