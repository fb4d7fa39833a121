"""``pilesim``: the command line -- ``pilesim bench``, ``cost``, ``export``, ``readme``.

A user's mistake (a missing or damaged file, a pile that is not there, a bad flag) prints one line
naming what to change and exits with 2; only a fault of the program prints a traceback."""

from __future__ import annotations

import argparse
import json
import sys

from .errors import PileFileError

USAGE = """pilesim COMMAND [ARGS]   (pilesim --version)

commands:
  bench    the engine benchmark: one JSON line (pilesim bench --help)
  cost     predicted cost of a configuration, calibrated on a finished run (pilesim cost --help)
  export   a bank pile or the frames of a discharge as a LAMMPS dump (OVITO) or VTK file (ParaView)
  readme   rewrite the generated blocks of README.md and docs/ from a finished run
"""


class UsageError(Exception):
    """A mistake of the user's, said in one line."""


def readme(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(
        prog="pilesim readme",
        description="Rewrite every generated block of README.md and docs/ (results, headline figures, bank table, "
        "findings) from one finished run.",
    )
    ap.add_argument("--run", default=".", help="the finished run's folder, holding results/, figures/, benchmarks/")
    ap.add_argument("--repo", default=".", help="the checkout whose README.md and docs/ to rewrite")
    ap.add_argument("--commit", default=None, help="the commit the run ran (default: the run folder's git HEAD)")
    ap.add_argument(
        "--settings-only",
        action="store_true",
        help="rewrite only the blocks that need no run: config/README.md's settings table and "
        "docs/reproduction.md's calibration tables",
    )
    args = ap.parse_args(argv)

    from pathlib import Path

    from .generated import Run, git_commit, write_blocks, write_settings_tables

    if args.settings_only:
        json.dump({"written": write_settings_tables(Path(args.repo))}, sys.stdout)
        sys.stdout.write("\n")
        return 0
    run = Run.at(args.run)
    for needed in (run.results / "summary.md", run.results / "paper_comparison.md"):
        if not needed.exists():
            raise UsageError(f"--run {args.run}: no {needed}; run the study there first (snakemake --cores 2)")
    written = write_blocks(run, Path(args.repo), args.commit or git_commit(Path(args.run)))
    json.dump({"written": written}, sys.stdout)
    sys.stdout.write("\n")
    return 0


def export(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(
        prog="pilesim export",
        description="Write a bank pile, or the frames of one of its discharges, for OVITO (.dump) or ParaView (.vtp).",
    )
    ap.add_argument("bank", help="a bank file, e.g. results/L75/piles/chunk0.parquet")
    ap.add_argument("--pile", type=int, default=None, help="the pile id (default: the file's only pile)")
    ap.add_argument("--width", type=float, default=None, help="open a hole of this width and export its discharge")
    ap.add_argument("--last", action="store_true", help="with --width: only the final frame")
    ap.add_argument("-o", "--output", required=True, help="FILE.dump (LAMMPS text dump) or FILE.vtp (VTK)")
    args = ap.parse_args(argv)

    from .export import discharge_frames, pile_frame, write_frames
    from .io import read_pile

    pile = read_pile(args.bank, args.pile, name="--pile")  # a PileFileError is one line (main)
    if args.width is None:
        frames = [pile_frame(pile)]
        summary = {"pile": pile.pile_id, "L": pile.length, "grains": pile.n}
    else:
        frames, result = discharge_frames(pile, args.width)
        frames = frames[-1:] if args.last else frames
        summary = {
            "pile": pile.pile_id,
            "L": pile.length,
            "w": args.width,
            "avalanche_size": result.avalanche_size,
            "centre_height": result.centre_height,
            "arch": result.arch is not None or frames[-1].arch is not None,
        }
    summary["frames"] = len(frames)
    summary["written"] = write_frames(frames, args.output)
    json.dump(summary, sys.stdout)
    sys.stdout.write("\n")
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        sys.stdout.write(USAGE)
        return 0
    if argv[0] == "--version":
        from . import __version__

        sys.stdout.write(f"pilesim {__version__}\n")
        return 0
    command = argv[0]
    try:
        return _run(command, argv[1:])
    except (UsageError, PileFileError, ValueError, FileNotFoundError, IsADirectoryError, PermissionError) as err:
        # the user's to fix: one line, no traceback
        sys.stderr.write(f"pilesim {command}: {err}\n")
        return 2


def _run(command: str, rest: list[str]) -> int:
    if command == "bench":
        from .bench import main as bench

        return bench(rest)
    if command == "cost":
        from .cost.__main__ import main as cost

        return cost(rest)
    if command == "export":
        return export(rest)
    if command == "readme":
        return readme(rest)
    sys.stderr.write(f"pilesim: no command {command!r}\n\n{USAGE}")
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
