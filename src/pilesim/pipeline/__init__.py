"""What the workflow's scripts call: one module per rule file of ``workflow/rules/``, one function
per rule, plain values in, files out (written atomically).  The scripts only unpack ``snakemake``
and call ``pipeline.<rule>``; the logic lives in the layers below."""

from .beyond import beyond_analysis
from .collapse import collapse
from .comparison import paper_comparison
from .deposit import bank_table, compile_kernels, deposit_chunk, machine
from .discharge import concat_tables, discharge_chunk, fig1_pile, refine_widths
from .figures import collapse_probability, collapse_scaling, fig1, fig1_forces, fig2, fig3, fig4, fig5
from .logs import logged, setup_logging
from .movies import movie
from .report import config_used
from .statistics import cdf, critical_width, heights, peaks, regimes, summary, widening_note
from .verification import (
    verification_collapse_batches,
    verification_critical_width_batches,
    verification_critical_width_scatter,
    verification_critical_width_scatter_bank,
    verification_critical_width_vs_piles,
    verification_dt_defaults,
    verification_dt_defaults_length,
    verification_dt_observables,
    verification_dt_observables_length,
    verification_dt_stage,
    verification_dt_stage_length,
    verification_extreme_cases,
    verification_figures,
    verification_leaves_out,
    verification_pile_count,
    verification_rain_stop,
    verification_rain_stop_length,
    verification_refinement,
    verification_refinement_length,
    verification_sleep_bound,
    verification_stability,
    verification_statistical_accuracy,
    verification_stop_rule,
    verification_work_precision,
)

__all__ = [
    "logged",
    "setup_logging",
    "compile_kernels",
    "machine",
    "deposit_chunk",
    "bank_table",
    "discharge_chunk",
    "refine_widths",
    "concat_tables",
    "fig1_pile",
    "cdf",
    "heights",
    "regimes",
    "peaks",
    "critical_width",
    "collapse",
    "summary",
    "widening_note",
    "paper_comparison",
    "config_used",
    "fig1",
    "fig1_forces",
    "fig2",
    "collapse_probability",
    "collapse_scaling",
    "fig3",
    "fig4",
    "fig5",
    "verification_work_precision",
    "verification_critical_width_scatter_bank",
    "verification_collapse_batches",
    "verification_critical_width_batches",
    "verification_critical_width_scatter",
    "verification_statistical_accuracy",
    "verification_critical_width_vs_piles",
    "verification_stability",
    "verification_extreme_cases",
    "verification_leaves_out",
    "verification_sleep_bound",
    "verification_stop_rule",
    "verification_dt_observables_length",
    "verification_dt_defaults_length",
    "verification_dt_defaults",
    "verification_dt_observables",
    "verification_dt_stage_length",
    "verification_dt_stage",
    "verification_rain_stop_length",
    "verification_rain_stop",
    "verification_refinement_length",
    "verification_refinement",
    "verification_pile_count",
    "verification_figures",
    "beyond_analysis",
    "movie",
]
