"""``pilesim``: the command line -- ``pilesim bench``, ``pilesim cost``, ``pilesim export``."""

from __future__ import annotations

import argparse
import json
import sys

USAGE = """pilesim COMMAND [ARGS]

commands:
  bench    the engine benchmark: one JSON line (pilesim bench --help)
  cost     predicted cost of a configuration, calibrated on a finished run (pilesim cost --help)
  export   a bank pile or the frames of a discharge as a LAMMPS dump (OVITO) or VTK file (ParaView)
"""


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

    pile = read_pile(args.bank, args.pile)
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
    command, rest = argv[0], argv[1:]
    if command == "bench":
        from .bench import main as bench

        return bench(rest)
    if command == "cost":
        from .cost import main as cost

        return cost(rest)
    if command == "export":
        return export(rest)
    sys.stderr.write(f"pilesim: no command {command!r}\n\n{USAGE}")
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
