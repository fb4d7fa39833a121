# Configuration helpers shared by the rules: the resolved configuration (every
# default from its one source, pilesim.config), one spelling per width and
# length, the chunk lists, and the wildcard constraints.
import os

from pilesim.core import kernel_hash
from pilesim.core.compile import pin_libraries
from pilesim.io import read_json
from pilesim.verification.settings import of_study
from pilesim.checks import check_config
from pilesim.config import (
    chunk_size_for,
    figure_length,
    scenario_config,
    format_length,
    format_width,
    length_chunks,
    piles_for,
    width_grid,
    widths_at_length,
)

# what the schema cannot say, before any job runs; then the configuration is the
# resolved whole (every default filled in), which is also what reports show
RESOLVED = check_config(config)
config.update(RESOLVED)
# read by pilesim.core.compile in every job, which inherits this process's environment
NUMERICS = RESOLVED["numerics"]
os.environ.update(PILESIM_NUMERICS=NUMERICS)
# NumPy's and OpenBLAS's run-time code choice held fixed in every job (portable mode)
LIBRARY_PINS = pin_libraries(os.environ)

LENGTHS = [format_length(length) for length in RESOLVED["lengths"]]
WIDTHS = [format_width(w) for w in width_grid(RESOLVED["widths"])]  # the coarse grid


def coarse_widths(length):
    """The coarse grid at L: WIDTHS, or the part of it widths.per_length gives that L."""
    return [
        format_width(w)
        for w in width_grid(widths_at_length(RESOLVED["widths"], float(length)))
    ]


PHYSICS = RESOLVED["params"]
DEPOSITION = RESOLVED["deposition"]
DISCHARGE = RESOLVED["discharge"]
STATS = RESOLVED["statistics"]
FIGS = RESOLVED["figures"]
VERIFY = RESOLVED["verification"]
KERNELS = "results/kernels.json"
KERNEL_HASH = kernel_hash()
FIGURES = expand(
    "figures/{name}.{ext}",
    name=[
        "fig1",
        "fig1_forces",
        "fig2",
        "fig3",
        "fig4",
        "fig5",
        "collapse_probability",
        "collapse_scaling",
    ],
    ext=["pdf", "png"],
)
COMPARISON = ["results/paper_comparison.csv", "results/paper_comparison.md"]


wildcard_constraints:
    L=r"[0-9]+(\.[0-9]+)?",
    w=r"[0-9]+\.[0-9]+",
    k=r"[0-9]+",


def chunk_ids(length):
    return list(range(len(length_chunks(config, float(length)))))


def piles_of_chunk(length, k):
    return length_chunks(config, float(length))[int(k)]


def bank_chunks(wildcards):
    return expand(
        "results/L{L}/piles/chunk{k}.parquet", L=wildcards.L, k=chunk_ids(wildcards.L)
    )


def coarse_chunks(wildcards):
    """The discharges of every pile on the coarse grid, by L: the refinement's checkpoint reads
    them all at once (one checkpoint for every L: see discharge.smk)."""
    return {
        f"L{length}": expand(
            "results/L{L}/discharge/w{w}/chunk{k}.parquet",
            L=length,
            w=coarse_widths(length),
            k=chunk_ids(length),
        )
        for length in LENGTHS
    }


def widths_at(length):
    """Every width discharged at L, in order: the coarse grid and, with widths.refine, the widths its
    checkpoint added inside the peak window (known once the coarse discharges are done). The
    checkpoint runs without widths.refine too (it adds none): Snakemake reruns a checkpoint whose
    settings changed, but never one that did not run, so switching the refinement on in a finished
    run would otherwise leave the figures on the coarse grid.
    """
    choice = checkpoints.discharge_refine_widths.get().output[LENGTHS.index(length)]
    added = [format_width(w) for w in read_json(choice)["added"]]
    return sorted(coarse_widths(length) + added, key=float)


def discharge_chunks(wildcards):
    return expand(
        "results/L{L}/discharge/w{w}/chunk{k}.parquet",
        L=wildcards.L,
        w=widths_at(wildcards.L),
        k=chunk_ids(wildcards.L),
    )


def timing_tables(stage):
    """The wall-time tables of every deposition or discharge job (benchmarks/timing/)."""
    if stage == "deposit":
        return [
            f"benchmarks/timing/deposit/L{L}_chunk{k}.parquet"
            for L in LENGTHS
            for k in chunk_ids(L)
        ]
    return [
        f"benchmarks/timing/discharge/L{L}_w{w}_chunk{k}.parquet"
        for L in LENGTHS
        for w in widths_at(L)
        for k in chunk_ids(L)
    ]


DT_LENGTHS = [format_length(length) for length in VERIFY["dt_lengths"]]
REFINE_LENGTHS = [format_length(length) for length in VERIFY["refine_lengths"]]
SCATTER_LENGTHS = [format_length(length) for length in VERIFY["scatter_lengths"]]


def study_piles(study, length):
    """Piles of a verification study ("dt", "refine", "scatter") at one of its lengths: its
    <study>_lengths and <study>_piles pair up."""
    lengths = [format_length(x) for x in VERIFY[f"{study}_lengths"]]
    return dict(zip(lengths, VERIFY[f"{study}_piles"]))[format_length(float(length))]


def shown_length(key):
    """The L a figure shows: its configured one (check_config made sure it is run), else L = 75 if run,
    else the largest."""
    return format_length(figure_length(FIGS[key]["length"], LENGTHS))


def fig1_widths():
    return [format_width(w) for w in FIGS["fig1"]["widths"]]


def bank_chunk_of_pile(length, pile_id):
    size = chunk_size_for(config, float(length))
    return f"results/L{length}/piles/chunk{int(pile_id) // size}.parquet"


def fig1_piles():
    """The bank piles Fig. 1 may show: the configured one, or the candidates of its rule."""
    given = FIGS["fig1"]["pile"]
    available = piles_for(config, float(shown_length("fig1")))
    return (
        [given]
        if given is not None
        else list(range(min(FIGS["fig1"]["candidates"], available)))
    )


def fig1_banks(wildcards=None):
    """The bank chunks holding Fig. 1's candidate piles, in order."""
    length = shown_length("fig1")
    return sorted({bank_chunk_of_pile(length, k) for k in fig1_piles()})


def fig1_snapshots(kind=""):
    """The snapshot tables of Fig. 1's pile, one per width ("_contacts": its contact forces)."""
    return [
        f"results/L{shown_length('fig1')}/fig1/w{w}{kind}.parquet"
        for w in fig1_widths()
    ]


def study_files(study):
    """The files of one study: the base's under results/, a scenario's under scenarios/<name>/."""
    cfg = config if study == "base" else scenario_config(config, study)
    root = "" if study == "base" else f"scenarios/{study}/"
    lengths = [format_length(length) for length in cfg["lengths"]]
    chunks = {L: range(len(length_chunks(cfg, float(L)))) for L in lengths}
    return {
        "config": f"{root}results/config_used.yaml",
        "banks": [f"{root}results/L{L}/bank.parquet" for L in lengths],
        "bank_chunks": [
            f"{root}results/L{L}/piles/chunk{k}.parquet"
            for L in lengths
            for k in chunks[L]
        ],
        "discharges": [f"{root}results/L{L}/discharges.parquet" for L in lengths],
        "peaks": f"{root}results/statistics/peaks.parquet",
        "critical": f"{root}results/statistics/critical_width.json",
        "replicates": f"{root}results/statistics/critical_width_bootstrap.parquet",
        "heights": f"{root}results/statistics/heights.parquet",
    }


def all_study_files(wildcards=None):
    files = []
    for study in STUDIES:
        for value in study_files(study).values():
            files += value if isinstance(value, list) else [value]
    return files
