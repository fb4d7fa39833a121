"""A movie of one discharge."""

from __future__ import annotations

import logging

from ..config import make_discharge, make_params
from ..io import (
    read_pile,
)

log = logging.getLogger("pilesim")


def movie(bank: str, pile_id: int, w: float, physics: dict, protocol: dict, out: str) -> None:
    """The frames of one discharge drawn as a movie (frames are recorded here only)."""
    from ..export import discharge_frames
    from ..plots.movie import movie as draw

    pile = read_pile(bank, pile_id=pile_id)
    frames, r = discharge_frames(pile, w, make_params(physics), make_discharge(protocol))
    drawn = draw(frames, out)
    log.info(
        "L=%g w=%g pile %d: %d frames recorded, %d drawn; s=%d, arch: %s",
        pile.length,
        w,
        pile_id,
        len(frames),
        drawn,
        r.avalanche_size,
        frames[-1].arch is not None,
    )
