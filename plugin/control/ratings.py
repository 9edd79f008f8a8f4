"""Thrust ratings and the thrust lever of a FADEC turbofan (engines/<name>/ratings.toml).

Each rating (take-off / go-around, maximum continuous, maximum climb, maximum cruise) is a fan
speed scheduled on total air temperature (TAT, the engine face's T2) and pressure altitude, as an
airliner's FCOM tabulates it: rows of %N1 against TAT at a few altitudes. The rows are read in the
engine manufacturer's %N1 and converted once, at load, to this model's corrected fan speed (percent
of design N1 at T2 = 518.67 R): n1c = n1 * n1_scale / sqrt(T2 / 518.67). A row is then
interpolated linearly in TAT, held at its ends (constant corrected speed: on the cold side this is
what the tables do below their corner), and the rows linearly in altitude, held at the first and
last rows.

Flat rating follows from the tables themselves: below the corner temperature the take-off N1 rises
with sqrt(TAT) (constant corrected speed, constant thrust); above it N1 falls so that the EGT keeps
its margin to the red line.

The thrust lever (throttle_norm 0..1) asks a corrected N1 that is linear from the idle demand at 0
to the climb rating at [lever] climb, then to maximum continuous at [lever] continuous and
take-off / go-around at [lever] takeoff, held from there to the forward stop; each point is at
most the one above (climb <= maximum continuous <= take-off: the demand never falls as the lever
advances). Full forward is the take-off
rating up to [takeoff] full_alt_ft and maximum continuous from mct_alt_ft (linear between), as the
CF6-80C2's EEC gives (ratings.md section 5). The cruise rating is not on the lever: it is the
limit an autothrottle cruises against (reported by `python -m plugin ratings`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..config import Section
from ..jit import kernel
from ..units import T_SL_DEGR

RATINGS = ("takeoff", "continuous", "climb", "cruise")
TAKEOFF, CONTINUOUS, CLIMB, CRUISE = range(4)

# the packed form the kernels read (pack_ratings): the lever and blend scalars, where each
# schedule starts (from the array's start), then the schedules; a schedule is [number of
# altitudes, the altitudes, then per altitude: row length, T2 (degR) ..., N1c (%) ...]
R_FULL_ALT, R_MCT_ALT, R_LEVER_CLIMB, R_LEVER_CONT, R_LEVER_TO = range(5)
R_SCHEDULES = 5
R_HEAD = 9


@kernel
def _row(r, o, t2_degR):
    """A schedule row at r[o] (its length, T2s, N1cs) at T2, held at its ends."""
    n = int(r[o])
    xs, ys = o + 1, o + 1 + n
    if t2_degR <= r[xs]:
        return r[ys]
    if t2_degR >= r[xs + n - 1]:
        return r[ys + n - 1]
    i = 0
    while r[xs + i + 1] <= t2_degR:
        i += 1
    return r[ys + i] + (t2_degR - r[xs + i]) / (r[xs + i + 1] - r[xs + i]) \
        * (r[ys + i + 1] - r[ys + i])


@kernel
def schedule_at(r, k, t2_degR, alt_ft):
    """Schedule k of the packed ratings r at T2 and pressure altitude: rows linear in TAT, held
    at their ends, linear in altitude between them, held at the first and last."""
    o = int(r[R_SCHEDULES + k])
    na = int(r[o])
    a = o + 1
    row = a + na
    if alt_ft <= r[a] or na == 1:
        return _row(r, row, t2_degR)
    j = na - 1
    if alt_ft < r[a + na - 1]:
        j = 0
        while r[a + j + 1] <= alt_ft:
            j += 1
    for _ in range(j):
        row += 1 + 2 * int(r[row])
    if j == na - 1:
        return _row(r, row, t2_degR)
    f = (alt_ft - r[a + j]) / (r[a + j + 1] - r[a + j])
    lo = _row(r, row, t2_degR)
    return lo + f * (_row(r, row + 1 + 2 * int(r[row]), t2_degR) - lo)


@kernel
def rating_n1c_pct(r, k, t2_degR, alt_ft):
    """Rating k's corrected N1 (% of design) at this TAT and pressure altitude; take-off is
    blended into maximum continuous between full_alt_ft and mct_alt_ft."""
    if k != TAKEOFF:
        return schedule_at(r, k, t2_degR, alt_ft)
    to = schedule_at(r, TAKEOFF, t2_degR, alt_ft)
    if alt_ft <= r[R_FULL_ALT]:
        return to
    mct = schedule_at(r, CONTINUOUS, t2_degR, alt_ft)
    if alt_ft >= r[R_MCT_ALT]:
        return mct
    f = (alt_ft - r[R_FULL_ALT]) / (r[R_MCT_ALT] - r[R_FULL_ALT])
    return to + f * (mct - to)


@kernel
def lever_points(r, idle_n1c_pct, t2_degR, alt_ft):
    """The lever's schedule here: levers and corrected N1 (%) of its five points, never
    falling."""
    to = rating_n1c_pct(r, TAKEOFF, t2_degR, alt_ft)
    mct = min(rating_n1c_pct(r, CONTINUOUS, t2_degR, alt_ft), to)
    clb = min(rating_n1c_pct(r, CLIMB, t2_degR, alt_ft), mct)
    clb = max(clb, idle_n1c_pct)
    return ((0.0, r[R_LEVER_CLIMB], r[R_LEVER_CONT], r[R_LEVER_TO], 1.0),
            (idle_n1c_pct, clb, max(mct, clb), max(to, clb), max(to, clb)))


@kernel
def demand_n1c_pct(r, lever, idle_n1c_pct, t2_degR, alt_ft):
    xs, ys = lever_points(r, idle_n1c_pct, t2_degR, alt_ft)
    if lever <= 0.0:
        return ys[0]
    for i in range(4):
        if lever <= xs[i + 1]:
            return ys[i] + (lever - xs[i]) / (xs[i + 1] - xs[i]) * (ys[i + 1] - ys[i])
    return ys[4]


def _pack_schedule(sc: "Schedule") -> list[float]:
    out = [float(len(sc.alt_ft))] + list(sc.alt_ft)
    for xs, ys in zip(sc.t2_degR, sc.n1c_pct):
        out += [float(len(xs))] + list(xs) + list(ys)
    return out


def pack_ratings(r: "Ratings") -> np.ndarray:
    head = [r.full_alt_ft, r.mct_alt_ft, r.lever_climb, r.lever_continuous, r.lever_takeoff]
    body: list[float] = []
    starts = []
    for name in RATINGS:
        starts.append(float(R_HEAD + len(body)))
        body += _pack_schedule(getattr(r, name))
    return np.array(head + starts + body, dtype=np.float64)


def _degC_to_degR(t_c: float) -> float:
    return (t_c + 273.15) * 1.8


@dataclass(frozen=True, slots=True)
class Schedule:
    """One rating: rows of corrected N1 (% of design) against T2 (degR), one per altitude."""
    alt_ft: tuple[float, ...]
    t2_degR: tuple[tuple[float, ...], ...]
    n1c_pct: tuple[tuple[float, ...], ...]

    def shifted(self, d_n1_pct: float, n1_scale: float) -> "Schedule":
        """The schedule d_n1_pct (the manufacturer's %N1) lower at every point."""
        rows = tuple(tuple(v - d_n1_pct * n1_scale / math.sqrt(t / T_SL_DEGR)
                           for v, t in zip(ys, xs)) for xs, ys in zip(self.t2_degR, self.n1c_pct))
        return Schedule(self.alt_ft, self.t2_degR, rows)


def _schedule(s: Section, n1_scale: float) -> Schedule:
    alt = s.take_floats("alt_ft", increasing=True, lo=-2000.0, hi=60000.0)
    lens = s.take_floats("row_len", n=len(alt), lo=1, hi=100)
    if any(v != int(v) for v in lens):
        raise s.fail("row_len", "expected whole numbers")
    total = int(sum(lens))
    tat = s.take_floats("tat_degC", n=total, lo=-80.0, hi=80.0)
    n1 = s.take_floats("n1_pct", n=total, lo=1.0, hi=150.0)
    rows_t, rows_n = [], []
    k = 0
    for a, n in zip(alt, lens):
        xs = tuple(_degC_to_degR(t) for t in tat[k:k + int(n)])
        if any(b <= c for c, b in zip(xs, xs[1:])):
            raise s.fail("tat_degC", f"the row at {a:g} ft must increase")
        rows_t.append(xs)
        rows_n.append(tuple(v * n1_scale / math.sqrt(t / T_SL_DEGR)
                            for v, t in zip(n1[k:k + int(n)], xs)))
        k += int(n)
    return Schedule(alt, tuple(rows_t), tuple(rows_n))


@dataclass(frozen=True, slots=True)
class Ratings:
    n1_scale: float                    # model %N1 per manufacturer %N1
    takeoff: Schedule
    continuous: Schedule
    climb: Schedule
    cruise: Schedule
    full_alt_ft: float                 # full forward: take-off up to here ...
    mct_alt_ft: float                  # ... maximum continuous from here
    lever_climb: float                 # throttle_norm of each rating point
    lever_continuous: float
    lever_takeoff: float
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived: the kernels'

    def __post_init__(self) -> None:
        object.__setattr__(self, "packed", pack_ratings(self))

    def n1c_pct(self, rating: str, t2_degR: float, alt_ft: float) -> float:
        """A rating's corrected N1 (% of design) at this TAT and pressure altitude."""
        return rating_n1c_pct(self.packed, RATINGS.index(rating), float(t2_degR), float(alt_ft))

    def lever_points(self, idle_n1c_pct: float, t2_degR: float, alt_ft: float):
        """(lever, corrected N1 %) pairs of the lever's schedule here, never falling."""
        xs, ys = lever_points(self.packed, float(idle_n1c_pct), float(t2_degR), float(alt_ft))
        return tuple(zip(xs, ys))

    def demand_n1c_pct(self, lever: float, idle_n1c_pct: float, t2_degR: float,
                       alt_ft: float) -> float:
        return demand_n1c_pct(self.packed, float(lever), float(idle_n1c_pct), float(t2_degR),
                              float(alt_ft))


def load_ratings(s: Section) -> Ratings:
    """The ratings of a ratings.toml, opened as a Section."""
    scale = 100.0 / s.take_float("n1_pct_at_design", 50.0, 150.0)
    lev = s.section("lever")
    climb = lev.take_float("climb", 0.05, 0.99)
    cont = lev.take_float("continuous", 0.05, 0.99)
    to = lev.take_float("takeoff", 0.05, 1.0)
    lev.finish()
    if not climb < cont < to:
        raise lev.fail("climb", "climb < continuous < takeoff is required")
    t = s.section("takeoff")
    takeoff = _schedule(t, scale)
    full_alt = t.take_float("full_alt_ft", 0.0, 60000.0)
    mct_alt = t.take_float("mct_alt_ft", 0.0, 60000.0)
    t.finish()
    if mct_alt <= full_alt:
        raise t.fail("mct_alt_ft", "must lie above full_alt_ft")
    sc = s.section("continuous")
    continuous = _schedule(sc, scale)
    sc.finish()
    sb = s.section("climb")
    clb = _schedule(sb, scale)
    sb.finish()
    cr = s.section("cruise")
    below = cr.take_float("below_climb_n1_pct", 0.0, 30.0)
    cr.finish()
    s.finish()
    return Ratings(scale, takeoff, continuous, clb, clb.shifted(below, scale), full_alt, mct_alt,
                   climb, cont, to)
