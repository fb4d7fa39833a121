"""The blocking arch on the contact graph of a stopped discharge.

Definition.  With the hole [-w/2, w/2] open, call a grain *anchored left*
(*right*) when it touches a floor grain at x < 0 (x > 0).  The blocking arch
is the chain of mutually touching grains, from a grain anchored left to a
grain anchored right, that passes over the hole (at least one of its grains
lies above the hole, |x| < w/2) and is the lowest such chain: it minimises the
sum of the grains' heights, so it is the chain that closes the outlet and
carries the grains above it.  A single grain anchored on both sides (a hole
narrower than a grain) is an arch of one.  No such chain -- an empty hole, a
pile that drained away, no hole -- means no arch (None).
"""

from __future__ import annotations

import heapq

import numpy as np


def blocking_arch(x, y, pair_i, pair_j, floor_i, floor_site_x, hole_width: float) -> np.ndarray | None:
    """Indices (into x, y) of the blocking arch, ordered left to right, or None.

    ``pair_i``/``pair_j``: touching grain pairs; ``floor_i``/``floor_site_x``:
    grain-floor contacts and the x of the floor grain touched.
    """
    if hole_width <= 0:
        return None
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    n = x.size
    floor_i = np.asarray(floor_i, dtype=np.int64)
    site_x = np.asarray(floor_site_x, dtype=float)
    left = np.zeros(n, dtype=bool)
    right = np.zeros(n, dtype=bool)
    left[floor_i[site_x < 0]] = True
    right[floor_i[site_x > 0]] = True
    half = 0.5 * hole_width
    # a grain standing on both sides bridges a hole narrower than itself
    spanning = np.nonzero(left & right & (np.abs(x) < half + 0.5))[0]
    if spanning.size:
        return spanning[np.argmin(y[spanning])][None]
    if not left.any() or not right.any():
        return None
    neighbours: list[list[int]] = [[] for _ in range(n)]
    for a, b in zip(np.asarray(pair_i, dtype=np.int64), np.asarray(pair_j, dtype=np.int64)):
        neighbours[a].append(int(b))
        neighbours[b].append(int(a))
    over = np.abs(x) < half
    # Dijkstra on (grain, has the chain passed over the hole yet), cost = sum of heights
    best = {}
    heap = []
    for i in np.nonzero(left)[0]:
        state = (int(i), bool(over[i]))
        best[state] = y[i]
        heapq.heappush(heap, (y[i], state[0], state[1]))
    parent: dict[tuple[int, bool], tuple[int, bool] | None] = {s: None for s in best}
    while heap:
        cost, i, crossed = heapq.heappop(heap)
        if cost > best.get((i, crossed), np.inf):
            continue
        if crossed and right[i]:
            chain = []
            state: tuple[int, bool] | None = (i, crossed)
            while state is not None:
                chain.append(state[0])
                state = parent[state]
            chain = np.asarray(chain[::-1], dtype=np.int64)
            return chain
        for j in neighbours[i]:
            nxt = (j, crossed or bool(over[j]))
            c = cost + y[j]
            if c < best.get(nxt, np.inf):
                best[nxt] = c
                parent[nxt] = (i, crossed)
                heapq.heappush(heap, (c, nxt[0], nxt[1]))
    return None
