# Configuration helpers shared by the rules: one spelling per width and length,
# the chunk lists, and the wildcard constraints.
from pilesim.core import kernel_hash
from pilesim.config import (
    check_config,
    format_length,
    format_width,
    pile_chunks,
    piles_for,
    width_grid,
)

check_config(config)  # what the schema cannot say, before any job runs

LENGTHS = [format_length(length) for length in config["lengths"]]
WIDTHS = [format_width(w) for w in width_grid(config["widths"])]
PHYSICS = config.get("params", {})
DEPOSITION = config.get("deposition", {})
DISCHARGE = config.get("discharge", {})
STATS = config.get("statistics", {})
FIGS = config.get("figures", {})
VERIFY = config.get("verification", {})
ENV = "../envs/pilesim.yaml"
KERNELS = "results/kernels.json"
KERNEL_HASH = kernel_hash()
FIGURES = expand("figures/fig{n}.{ext}", n=[1, 2, 3, 4, 5], ext=["pdf", "png"])


wildcard_constraints:
    L=r"[0-9]+(\.[0-9]+)?",
    w=r"[0-9]+\.[0-9]+",
    k=r"[0-9]+",


def chunk_ids(length):
    return list(
        range(len(pile_chunks(piles_for(config, float(length)), config["chunk_size"])))
    )


def piles_of_chunk(length, k):
    return pile_chunks(piles_for(config, float(length)), config["chunk_size"])[int(k)]


def bank_chunks(wildcards):
    return expand(
        "results/L{L}/piles/chunk{k}.parquet", L=wildcards.L, k=chunk_ids(wildcards.L)
    )


def discharge_chunks(wildcards):
    return expand(
        "results/L{L}/discharge/w{w}/chunk{k}.parquet",
        L=wildcards.L,
        w=WIDTHS,
        k=chunk_ids(wildcards.L),
    )


def figure_length(key):
    """The L a figure shows: its configured one if it is run, else the largest L."""
    wanted = FIGS.get(key, {}).get("length")
    if wanted is not None and format_length(wanted) in LENGTHS:
        return format_length(wanted)
    return max(LENGTHS, key=float)


def fig1_widths():
    return [
        format_width(w) for w in FIGS.get("fig1", {}).get("widths", [2.2, 4.2, 5.2])
    ]


def bank_chunk_of_pile(length, pile_id):
    size = config["chunk_size"]
    return f"results/L{length}/piles/chunk{int(pile_id) // size}.parquet"
