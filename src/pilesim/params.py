"""Physical and numerical parameters (docs/model.md), their validation and the time step."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

FLOOR_GRAIN_DIAMETER = 0.1  # d/10, the substrate of docs/model.md
#: whose mass sets a contact's dashpot: its own m_eff, or one mass for every contact
DAMPING_MASSES = ("pair", "lightest", "heaviest")
#: the Coulomb limit on the stored spring ("truncated") or on the applied force only ("printed")
TANGENTIAL_LAWS = ("truncated", "printed")
#: the unit k_n and k_t are given in: a grain's weight per d, or the weight of a complete stack on L
FORCE_UNITS = ("grain", "stack")
#: how the hole is cut: its two border disks moved so the free gap is w ("exact"), or only
#: whole lattice sites removed ("lattice", the hole of 0.3.0 and before: a gap within 0.1 of w)
HOLE_EDGES = ("exact", "lattice")


def stack_grains(length: float) -> int:
    """Grains of a complete stack in a triangular lattice on a base of L grains of diameter d:
    rows of L, L - 1, ..., 1 (docs/model.md, "Readings of the paper")."""
    base = int(round(length))
    return base * (base + 1) // 2


def check_stage_dt_safety(name: str, value) -> None:
    """A stage's own step as a fraction of the stability bound: None (the Params' step) or in (0, 1)."""
    if value is not None and (isinstance(value, bool) or not math.isfinite(value) or not 0 < value < 1):
        raise ValueError(f"{name} must be None or in (0, 1), got {value!r}")


@dataclass(frozen=True)
class Params:
    """Contact law and numerics, in the units of docs/model.md (d = 1, g = 1, m_max = 1).

    Physics (paper defaults): ``kn`` normal stiffness, ``kt`` tangential
    stiffness, ``mu`` Coulomb friction, ``damping_ratio`` (gamma =
    ratio * 2 sqrt(m_eff kn) per pair), ``clip_tensile`` (F_n = max(F_n, 0)),
    ``gravity``, and the grain population ``diameter_min``..``diameter_max``
    (masses m = d^2 / diameter_max^2, the largest grain has mass 1).

    Numerics: ``dt`` (None: ``dt_safety`` times the stability bound of the
    stiffest mode), ``skin`` of the Verlet list (in d: it changes which pairs are listed, never
    which touch, so only the cost; with 0.4 the default study ran in 0.945 of the time it took with
    0.3, one run after the other, docs/performance.md), ``max_overlap`` (an
    overlap beyond this fraction of the larger diameter of the pair (on the
    floor: of the mobile grain, so both paths agree) stops the run with
    StabilityError; the worst impacts of the paper's rain are those of the
    second and third layers at L = 125 (15.8 d/t from y = 125 onto a grain
    backed by the floor, or by a grain backed by it): 0.215 median, 0.255 at
    most over 48 piles, at most 0.19 once the heap is thicker
    (``Simulation.peak_overlap``, ``Pile.meta["peak_overlap"]``); hence 0.29,
    just inside the floor window's 0.3), ``removal_depth`` (a grain whose centre falls below
    y = -removal_depth has left the system).
    Readings of the paper left open (docs/model.md, "Contact forces"): ``damping_mass`` -- "pair":
    each contact critically damped for its own m_eff; "lightest" or "heaviest": one gamma_c =
    2 damping_ratio sqrt(m k_n) for every contact, m the lightest or the largest grain's mass;
    ``tangential_law`` -- "truncated": the stored spring truncated at mu|F_n|; "printed": Eqs. (2)
    and (4) as printed, only the applied force capped; ``force_unit`` -- "grain": k_n and k_t in units
    of m_max g / d; "stack": in units of the weight of a complete stack on the floor's L,
    N_stack(L) m_max g / d (:meth:`for_length` makes them absolute for one L).
    """

    kn: float = 1000.0
    kt: float = 750.0
    mu: float = 0.9
    damping_ratio: float = 1.0
    clip_tensile: bool = False
    gravity: float = 1.0
    diameter_min: float = 0.95
    diameter_max: float = 1.05
    dt: float | None = None
    dt_safety: float = 0.08
    skin: float = 0.4
    max_overlap: float = 0.29
    removal_depth: float = 1.05
    damping_mass: str = "pair"
    tangential_law: str = "truncated"
    force_unit: str = "grain"

    def __post_init__(self) -> None:
        nonneg = ("kt", "mu", "damping_ratio", "gravity")
        positive = ("kn", "diameter_min", "diameter_max", "skin", "max_overlap", "removal_depth")
        for name in nonneg + positive:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"Params.{name} must be a finite number, got {value!r}")
            if name in positive and value <= 0:
                raise ValueError(f"Params.{name} must be > 0, got {value!r}")
            if value < 0:
                raise ValueError(f"Params.{name} must be >= 0, got {value!r}")
        if self.damping_mass not in DAMPING_MASSES:
            raise ValueError(f"Params.damping_mass must be one of {DAMPING_MASSES}, got {self.damping_mass!r}")
        if self.force_unit not in FORCE_UNITS:
            raise ValueError(f"Params.force_unit must be one of {FORCE_UNITS}, got {self.force_unit!r}")
        if self.tangential_law not in TANGENTIAL_LAWS:
            raise ValueError(f"Params.tangential_law must be one of {TANGENTIAL_LAWS}, got {self.tangential_law!r}")
        if not isinstance(self.clip_tensile, bool):
            raise ValueError(f"Params.clip_tensile must be true or false, got {self.clip_tensile!r}")
        if self.diameter_min > self.diameter_max:
            raise ValueError("Params.diameter_min must not exceed Params.diameter_max")
        if not (0 < self.dt_safety < 1) or not math.isfinite(self.dt_safety):
            # the engine refuses a step equal to the bound, so 1 is not admissible either
            raise ValueError(f"Params.dt_safety must be in (0, 1), got {self.dt_safety!r}")
        if self.max_overlap >= 0.3:
            # the floor-spring window (core.floor.FLOOR_WINDOW) is sized for overlaps below 0.3 d
            raise ValueError(f"Params.max_overlap must be < 0.3, got {self.max_overlap!r}")
        if self.dt is not None and (
            not isinstance(self.dt, (int, float)) or not math.isfinite(self.dt) or self.dt <= 0
        ):
            raise ValueError(f"Params.dt must be None or a finite number > 0, got {self.dt!r}")

    @property
    def friction(self) -> bool:
        """Whether any tangential work is needed (mu > 0 and kt > 0)."""
        return self.mu > 0.0 and self.kt > 0.0

    def mass(self, diameter: float) -> float:
        return (diameter / self.diameter_max) ** 2

    @property
    def single_damping_mass(self) -> float:
        """The one mass every contact's dashpot is critical for, or 0.0: each contact's own m_eff."""
        return {"pair": 0.0, "lightest": self.mass(self.diameter_min), "heaviest": 1.0}[self.damping_mass]

    def stability_bound(self, lightest_mass: float | None = None) -> float:
        """Largest stable velocity-Verlet step of the stiffest two-body mode.

        For the lightest grain (mass m), a mode of frequency omega and damping
        ratio z is stable for dt < (2/omega)(sqrt(1 + z^2) - z).  Modes: the
        normal pair mode (m_eff = m/2, z = damping_ratio); a grain resting in a
        groove of the floor lattice (two floor contacts, omega^2 = 2 kn/m, and
        since floor dashpots use m_eff = m its ratio is sqrt(2) damping_ratio);
        a single floor contact (m_eff = m); the tangential-rotational pair mode,
        omega^2 = kt (2/m + 2 d^2/(4I)) = 6 kt/m since I = m d^2/8 (the groove's
        two tangential springs give the same).  Assemblies where a grain has
        many contacts are stiffer still: ``dt_safety`` covers them.
        """
        m = self.mass(self.diameter_min) if lightest_mass is None else lightest_mass
        z = self.damping_ratio
        modes = [
            (math.sqrt(self.kn / (0.5 * m)), z),
            (math.sqrt(2.0 * self.kn / m), math.sqrt(2.0) * z),
            (math.sqrt(self.kn / m), z),
        ]
        if self.damping_mass != "pair":
            # one gamma for every contact: each mode's ratio is z sqrt(m_damp / its own mass)
            md = self.single_damping_mass
            modes = [
                (math.sqrt(self.kn / (0.5 * m)), z * math.sqrt(md / (0.5 * m))),
                (math.sqrt(2.0 * self.kn / m), z * math.sqrt(2.0 * md / m)),
                (math.sqrt(self.kn / m), z * math.sqrt(md / m)),
            ]
        if self.kt > 0.0:
            modes.append((math.sqrt(6.0 * self.kt / m), 0.0))
        return min(2.0 / omega * (math.sqrt(1.0 + zeta * zeta) - zeta) for omega, zeta in modes)

    def for_length(self, length: float) -> Params:
        """These Params for a floor of length L, with k_n and k_t absolute: unchanged in grain units;
        in stack units multiplied by N_stack(L), and marked grain units so that it applies once."""
        if self.force_unit == "grain":
            return self
        n = stack_grains(length)
        return self.replace(kn=self.kn * n, kt=self.kt * n, force_unit="grain")

    def time_step(self, lightest_mass: float | None = None) -> float:
        return self.dt_safety * self.stability_bound(lightest_mass) if self.dt is None else float(self.dt)

    def replace(self, **changes: Any) -> Params:
        return dataclasses.replace(self, **changes)

    def at_dt_safety(self, dt_safety: float | None) -> Params:
        """These Params with a stage's own ``dt_safety`` (None: the base one); an explicit ``dt``
        still wins in :meth:`time_step`."""
        return self if dt_safety is None else self.replace(dt_safety=float(dt_safety))

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> Params:
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(values) - known
        if unknown:
            raise ValueError(f"unknown Params field(s): {sorted(unknown)}")
        return cls(**values)


@dataclass(frozen=True)
class Floor:
    """The substrate: touching fixed disks of diameter d/10 centred on y = 0, spanning x in
    [-length/2, length/2], with an outlet of hole_width at x = 0 (docs/model.md, "Discharge").

    ``hole_edges`` "exact": on each side the lattice site nearest to the hole's edge disk, at
    |x| = w/2 + d/20, is moved there (by at most half a substrate disk) and the sites between the
    two are removed, so the free gap between the edges of the disks that remain is w; "lattice":
    the sites whose centres lie within w/2 of x = 0 are removed and none is moved."""

    length: float
    hole_width: float = 0.0
    grain_diameter: float = field(default=FLOOR_GRAIN_DIAMETER)
    hole_edges: str = "exact"

    def __post_init__(self) -> None:
        for name in ("length", "hole_width", "grain_diameter"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"Floor.{name} must be a finite number, got {value!r}")
        if self.length <= 0:
            raise ValueError(f"Floor.length must be > 0, got {self.length!r}")
        if self.hole_width < 0:
            raise ValueError(f"Floor.hole_width must be >= 0, got {self.hole_width!r}")
        if self.grain_diameter <= 0:
            raise ValueError(f"Floor.grain_diameter must be > 0, got {self.grain_diameter!r}")
        if self.hole_edges not in HOLE_EDGES:
            raise ValueError(f"Floor.hole_edges must be one of {HOLE_EDGES}, got {self.hole_edges!r}")

    @property
    def n_sites(self) -> int:
        return int(math.floor(self.length / self.grain_diameter + 1e-9)) + 1

    @property
    def x_left(self) -> float:
        return -0.5 * self.length

    def _lattice_x(self):
        import numpy as np

        return self.x_left + self.grain_diameter * np.arange(self.n_sites)

    def _edge_sites(self) -> tuple[int, int] | None:
        """The lattice sites that become the hole's border disks under "exact" (None: no such hole)."""
        import numpy as np

        if self.hole_edges != "exact" or self.hole_width <= 0:
            return None
        x, edge = self._lattice_x(), 0.5 * (self.hole_width + self.grain_diameter)
        # the site within half a spacing of each edge, the outer one at a tie (a tolerance so that
        # the rounding of the lattice does not break a tie differently on the two sides)
        half = 0.5 * self.grain_diameter + 1e-9
        left, right = int(np.flatnonzero(x >= -edge - half)[0]), int(np.flatnonzero(x <= edge + half)[-1])
        if x[left] > -edge + half or x[right] < edge - half:
            return None  # the hole is as wide as the floor: no border disk to move
        return left, right

    def site_x(self):
        """x of every lattice site (the border disks moved under "exact")."""
        x = self._lattice_x()
        edges = self._edge_sites()
        if edges is not None:
            edge = 0.5 * (self.hole_width + self.grain_diameter)
            x[edges[0]], x[edges[1]] = -edge, edge
        return x

    @property
    def gap(self) -> float:
        """The hole as built: the free gap between the edges of the innermost floor disks that remain
        on either side of x = 0 (0 without a hole; the floor's length if none remains): w under
        "exact"; under "lattice" w - 0.1 at a whole w, w at x.5, w + 0.05 at x.25 and w - 0.05 at
        x.75 (docs/model.md, "Discharge")."""

        if self.hole_width <= 0:
            return 0.0
        x = self.site_x()[self.present().astype(bool)]
        left, right = x[x < 0], x[x > 0]
        if not left.size or not right.size:
            return float(self.length)
        return float(right.min() - left.max() - self.grain_diameter)

    def present(self):
        """uint8 mask of the lattice sites that still hold a floor grain."""
        import numpy as np

        edges = self._edge_sites()
        if edges is not None:
            k = np.arange(self.n_sites)
            return ((k <= edges[0]) | (k >= edges[1])).astype(np.uint8)
        # a tolerance so that a site exactly on the hole's edge stays, whatever the rounding
        return (np.abs(self._lattice_x()) >= 0.5 * self.hole_width - 1e-9).astype(np.uint8)
