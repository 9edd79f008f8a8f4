"""Turbofan engine control (EEC): the thrust lever to a corrected fan-speed demand through the
thrust ratings (plugin/control/ratings.py), a core-speed governor that follows that demand, the
idles, the limiters, acceleration and deceleration schedules on Wf/P3 against corrected core speed,
and fuel-flow limits.

The fan is governed through the core, as the CF6-80C2's EEC does (N1 and N2 rate schedules,
ratings.md section 4): the N1 demand gives an N2 demand on the engine's steady operating line at the
flight Mach number (alt_mach, alt_n1c_pct, alt_n2c_pct: corrected N2 against corrected N1), plus
a trim that integrates the fan-speed error (with a lead on N1's rate, so that it does not wind up
while the fan follows the core). The trim learns the line's error for this engine and condition
(deterioration, bleed, altitude) and is frozen while a limiter, an idle or a schedule governs, so a
steady state holds N1 exactly on its demand while a lever step is a core-speed step: no overshoot
from the fan's lag behind the core.

Each loop requests a rate of change of the ratio units RU = Wf/P3 (fraction per second) from a
proportional error with rate damping; the request is max(min(N2 demand, N1 max, N2 max, EGT max),
idle), so the loop that asks least fuel among the demand and the upper limiters governs unless the
idle governor asks more. RU is then held inside the acceleration and deceleration schedules (in
corrected ratio units, Wf / (P3 sqrt(theta2)), against corrected N2), and the fuel flow inside
its limits.

Idles (physical N2): ground idle on the ground; in the air a flight idle scheduled on Mach and
pressure altitude (never below ground idle); approach idle, higher, when the airplane selects it
(flaps in a landing position or gear down: EngineCommand.approach), for a prompt go-around.

The EEC reads N1, N2, P3, T2 and EGT through the inputs' Sensed record (a number there replaces
the true value: a failed or biased sensor). Steady states are solved with true sensors.

Alternate mode (the inputs' Faults.n1_control_lost: the N1 signal or governor lost): the trim is
lost (held at zero), so the EEC governs N2 on the operating line's N2 for the lever's N1 demand
alone; the limiters (N1 max, N2 max, EGT), the idles and the schedules stay.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..atmosphere import pressure_altitude_ft
from ..config import Section, load, num, nums
from ..interfaces import NO_FAULTS, TRUE_SENSORS
from ..jit import kernel
from ..tables import fct_k
from ..units import T_SL_DEGR
from . import ratings as rt
from .ratings import Ratings

LOOPS = ("n1", "n2min", "n1max", "n2max", "egt", "decel", "wfmin", "accel", "wfmax")
TRIM_LOOPS = ("n1", "n1max", "n2max", "egt")     # steady loops at which the trim has learned


# the packed form the kernels read (pack_control): the scalars, then where each table starts and
# how long it is (a pair per table), then the tables; the ratings (ratings.pack_ratings) last
SCALARS = ("sample_period_s", "n1c_idle_pct", "n1c_max_pct", "n2_min_pct", "k_n1_per_s",
           "tau_n1_s", "k_n2_per_s", "tau_n2_s", "tau_idle_s", "k_egt_per_s", "k_trim_per_s",
           "tau_trim_s", "trim_max_pct", "trim_band_pct", "boost_per_n1", "boost_max_pct",
           "ru_n2c0_pct", "ru_dn2c_pct", "wf_min_pph", "wf_max_pph", "n1_max_pct", "n2_max_pct",
           "egt_max_degR")
(C_SAMPLE, C_N1C_IDLE, C_N1C_MAX, C_N2_MIN, C_K_N1, C_TAU_N1, C_K_N2, C_TAU_N2, C_TAU_IDLE,
 C_K_EGT, C_K_TRIM, C_TAU_TRIM, C_TRIM_MAX, C_TRIM_BAND, C_BOOST_GAIN, C_BOOST_MAX, C_RU_N2C0,
 C_RU_DN2C, C_WF_MIN, C_WF_MAX, C_N1_MAX, C_N2_MAX, C_EGT_MAX) = range(23)
C_HAS_RATINGS = 23
TABLES = ("idle_mach", "idle_alt_ft", "flight_idle_n2_pct", "approach_idle_n2_pct", "ru_accel",
          "ru_decel", "alt_mach", "alt_n1c_pct", "alt_n2c_pct")
(T_IDLE_MACH, T_IDLE_ALT, T_FLIGHT_IDLE, T_APPROACH_IDLE, T_RU_ACCEL, T_RU_DECEL, T_ALT_MACH,
 T_ALT_N1C, T_ALT_N2C, T_RATINGS) = range(10)
C_TABLES = 24
C_HEAD = C_TABLES + 2 * 10
# the sensed vector (interfaces.Sensed's order; NaN: the true value)
S_N1, S_N2, S_P3, S_T2, S_EGT = range(5)


@kernel
def table(c, k):
    o = int(c[C_TABLES + 2 * k])
    return c[o:o + int(c[C_TABLES + 2 * k + 1])]


@kernel
def where(xs, x):
    """Interval index and fraction of x on the increasing axis xs, clamped to its ends (a
    one-point axis: 0, 0)."""
    n = xs.shape[0]
    if x <= xs[0] or n == 1:
        return 0, 0.0
    if x >= xs[n - 1]:
        return n - 2, 1.0
    i = 0
    while xs[i + 1] <= x:
        i += 1
    return i, (x - xs[i]) / (xs[i + 1] - xs[i])


@kernel
def bilinear(xs, ys, tab, x, y):
    """tab (len(xs) rows of len(ys), row-major) at (x, y), clamped to the axes."""
    i, f = where(xs, x)
    j, g = where(ys, y)
    n = ys.shape[0]
    v = tab[i * n + j]
    if g != 0.0:
        v = v + g * (tab[i * n + j + 1] - v)
    if f != 0.0:
        a = tab[(i + 1) * n + j]
        if g != 0.0:
            a = a + g * (tab[(i + 1) * n + j + 1] - a)
        v += f * (a - v)
    return v


@kernel
def n1c_demand_pct(c, lever, t2_degR, alt_ft):
    """The lever's corrected N1 demand (% of design) at this TAT and pressure altitude."""
    if c[C_HAS_RATINGS] == 0.0:
        return c[C_N1C_IDLE] + lever * (c[C_N1C_MAX] - c[C_N1C_IDLE])
    return rt.demand_n1c_pct(table(c, T_RATINGS), lever, c[C_N1C_IDLE], t2_degR, alt_ft)


@kernel
def line_n2c_pct(c, n1c_pct, mach):
    """Corrected N2 (%) of the steady operating line at this corrected N1 and Mach number
    (bilinear; continued linearly past the ends of the N1 axis)."""
    xs = table(c, T_ALT_N1C)
    n = xs.shape[0]
    j, g = where(table(c, T_ALT_MACH), mach)
    if n1c_pct < xs[0]:
        i, f = 0, (n1c_pct - xs[0]) / (xs[1] - xs[0])
    elif n1c_pct > xs[n - 1]:
        i, f = n - 2, 1.0 + (n1c_pct - xs[n - 1]) / (xs[n - 1] - xs[n - 2])
    else:
        i, f = where(xs, n1c_pct)
    ys = table(c, T_ALT_N2C)
    a = ys[j * n + i]
    v = a + f * (ys[j * n + i + 1] - a)
    if g != 0.0:
        a = ys[(j + 1) * n + i]
        v += g * (a + f * (ys[(j + 1) * n + i + 1] - a) - v)
    return v


@kernel
def idle_n2_pct(c, on_ground, approach, mach, alt_ft):
    """The idle in force (physical N2, %): ground idle on the ground; in the air the flight
    idle of this Mach and altitude; approach idle where the airplane selects it."""
    if on_ground and not approach:
        return c[C_N2_MIN]
    tab = table(c, T_APPROACH_IDLE) if approach else table(c, T_FLIGHT_IDLE)
    v = bilinear(table(c, T_IDLE_MACH), table(c, T_IDLE_ALT), tab, mach, alt_ft)
    return v if v > c[C_N2_MIN] else c[C_N2_MIN]


@kernel
def loop_errors(c, n1c_dem, t2_degR, n1, n2, egt_degR, idle_pct, n1d, n2d):
    """Proportional errors of the N1 demand, idle, N1 max, N2 max and EGT loops (positive: the
    loop wants more fuel)."""
    e_n1 = n1c_dem / 100.0 * math.sqrt(t2_degR / T_SL_DEGR) - n1 / n1d
    e_n1max = c[C_N1_MAX] / 100.0 - n1 / n1d
    e_n2max = c[C_N2_MAX] / 100.0 - n2 / n2d
    e_egt = (c[C_EGT_MAX] - egt_degR) / 1000.0
    e_n2min = idle_pct / 100.0 - n2 / n2d
    return e_n1, e_n2min, e_n1max, e_n2max, e_egt


@kernel
def control_step(c, lever, on_ground, approach, mach, pamb_psia, t2_degR, sensed, alternate,
                 dt_s, n1, n2, n1dot, n2dot, p3_psia, egt_degR, ru, trim, n1d, n2d):
    """TurbofanControl.step: fuel flow (pph), ratio units and trim after one control step."""
    t2 = t2_degR
    if sensed[S_N1] == sensed[S_N1]:
        n1 = sensed[S_N1] / 100.0 * n1d
    if sensed[S_N2] == sensed[S_N2]:
        n2 = sensed[S_N2] / 100.0 * n2d
    if sensed[S_P3] == sensed[S_P3]:
        p3_psia = sensed[S_P3]
    if sensed[S_T2] == sensed[S_T2]:
        t2 = sensed[S_T2]
    if sensed[S_EGT] == sensed[S_EGT]:
        egt_degR = sensed[S_EGT]
    alt_ft = pressure_altitude_ft(pamb_psia)                 # once per step
    n1c_dem = n1c_demand_pct(c, lever, t2, alt_ft)
    e_n1, e_n2min, e_n1max, e_n2max, e_egt = loop_errors(
        c, n1c_dem, t2, n1, n2, egt_degR, idle_n2_pct(c, on_ground, approach, mach, alt_ft),
        n1d, n2d)
    d1 = c[C_TAU_N1] * n1dot / n1d
    d2 = c[C_TAU_N2] * n2dot / n2d
    rth = math.sqrt(t2 / T_SL_DEGR)
    if alternate:                          # no N1 feedback: neither trim nor boost
        trim = 0.0
        boost = 0.0
    else:
        # while the fan lags its demand the core is asked a little more (at most
        # boost_max_pct): the fan's acceleration comes from the core's gas; none once N1 is
        # there
        boost = c[C_BOOST_GAIN] * e_n1
        bm = c[C_BOOST_MAX] / 100.0
        boost = bm if boost > bm else -bm if boost < -bm else boost
    n2c_dem = line_n2c_pct(c, n1c_dem, mach)
    e_gov = n2c_dem / 100.0 * rth - n2 / n2d + trim + boost
    gov = c[C_K_N2] * (e_gov - d2)
    lim = min(c[C_K_N1] * (e_n1max - d1), c[C_K_N2] * (e_n2max - d2), c[C_K_EGT] * e_egt)
    # the idle governor has its own lead: a deceleration's N2 rate arrives at idle with a
    # weak core whose EGT follows its fuel steeply, and it must take the fuel up before N2
    # crosses idle, not after (the chop's undershoot and EGT rebound)
    idle = c[C_K_N2] * (e_n2min - c[C_TAU_IDLE] * n2dot / n2d)
    r = gov if gov < lim else lim
    governing = gov <= lim and gov >= idle
    if idle > r:
        r = idle
    ru_new = ru * math.exp(r * dt_s)       # exact for a constant request: rate-independent
    n2c = 100.0 * n2 / n2d / rth
    lo = rth * fct_k(n2c, c[C_RU_N2C0], c[C_RU_DN2C], table(c, T_RU_DECEL))
    hi = rth * fct_k(n2c, c[C_RU_N2C0], c[C_RU_DN2C], table(c, T_RU_ACCEL))
    if ru_new < lo:
        ru_new, governing = lo, False
    elif ru_new > hi:
        ru_new, governing = hi, False
    wf = ru_new * p3_psia
    if wf < c[C_WF_MIN]:
        wf, governing = c[C_WF_MIN], False
    elif wf > c[C_WF_MAX]:
        wf, governing = c[C_WF_MAX], False
    band = c[C_TRIM_BAND] / 100.0
    lead = c[C_TAU_TRIM] * n1dot / n1d
    if governing and not alternate and -band < e_gov < band and -band < lead < band:
        # once the core is near its demand and the fan nearly steady, the fan's error, led
        # by its rate (where it is heading), trims the N2 demand (a large one, a biased N1
        # sensor or a dragging fan, in steps: the core follows, the fan follows the core);
        # the fan's lag behind the core in a transient is not learned
        trim += c[C_K_TRIM] * (e_n1 - lead) * dt_s
        m = c[C_TRIM_MAX] / 100.0
        trim = m if trim > m else -m if trim < -m else trim
    return wf, wf / p3_psia, trim


@kernel
def ru_limits(c, t2_degR, n2_rpm, n2d):
    """Deceleration and acceleration schedule values (Wf/P3) at this core speed."""
    rth = math.sqrt(t2_degR / T_SL_DEGR)
    n2c = 100.0 * n2_rpm / n2d / rth
    return (rth * fct_k(n2c, c[C_RU_N2C0], c[C_RU_DN2C], table(c, T_RU_DECEL)),
            rth * fct_k(n2c, c[C_RU_N2C0], c[C_RU_DN2C], table(c, T_RU_ACCEL)))


def pack_control(ctl: "TurbofanControl") -> np.ndarray:
    head = [float(getattr(ctl, k)) for k in SCALARS] + [0.0 if ctl.ratings is None else 1.0]
    tabs = [np.array(getattr(ctl, k), dtype=np.float64) for k in TABLES]
    tabs.append(ctl.ratings.packed if ctl.ratings is not None else np.zeros(0))
    at = C_HEAD
    for t in tabs:
        head += [float(at), float(len(t))]
        at += len(t)
    assert len(head) == C_HEAD
    return np.concatenate([np.array(head)] + tabs)


def sensed_vector(sn) -> np.ndarray:
    """The kernels' form of a Sensed record: NaN where the control reads the true value."""
    return np.array([math.nan if v is None else float(v) for v in sn], dtype=np.float64)


TRUE_SENSED = sensed_vector(TRUE_SENSORS)


@dataclass(frozen=True, slots=True)
class TurbofanControl:
    sample_period_s: float = num(1e-4, 0.1)
    n1c_idle_pct: float = num(0, 100)
    n1c_max_pct: float = num(50, 130)
    n2_min_pct: float = num(0, 100)
    # flight and approach idles: minimum physical N2 (%) on Mach (rows) and pressure altitude
    idle_mach: tuple[float, ...] = nums(min_len=1, increasing=True, lo=0, hi=2)
    idle_alt_ft: tuple[float, ...] = nums(min_len=1, increasing=True, lo=-2000, hi=60000)
    flight_idle_n2_pct: tuple[float, ...] = nums(min_len=1, lo=0, hi=100)
    approach_idle_n2_pct: tuple[float, ...] = nums(min_len=1, lo=0, hi=100)
    k_n1_per_s: float = num(0, 1000)
    tau_n1_s: float = num(0, 10)
    k_n2_per_s: float = num(0, 1000)
    tau_n2_s: float = num(0, 10)
    tau_idle_s: float = num(0, 10)
    k_egt_per_s: float = num(0, 1000)
    k_trim_per_s: float = num(0, 100)
    tau_trim_s: float = num(0, 10)
    trim_max_pct: float = num(0, 30)
    trim_band_pct: float = num(0, 30)
    boost_per_n1: float = num(0, 100)
    boost_max_pct: float = num(0, 10)
    ru_n2c0_pct: float = num(0, 150)
    ru_dn2c_pct: float = num(0.1, 50)
    ru_accel: tuple[float, ...] = nums(min_len=2, lo=0, hi=1000)
    ru_decel: tuple[float, ...] = nums("ru_accel", lo=0, hi=1000)
    wf_min_pph: float = num(0, 1e6)
    wf_max_pph: float = num(0, 1e6)
    # the steady operating line: corrected N2 (%) against corrected N1 (%), one line per Mach
    # number (alt_n2c_pct flattened Mach-major)
    alt_mach: tuple[float, ...] = nums(min_len=1, increasing=True, lo=0, hi=2)
    alt_n1c_pct: tuple[float, ...] = nums(min_len=2, increasing=True, lo=0, hi=150)
    alt_n2c_pct: tuple[float, ...] = nums(min_len=2, lo=0, hi=150)
    # the thrust ratings (ratings.toml; filled in by the engine loader). None: the lever asks a
    # corrected N1 linear from n1c_idle_pct to n1c_max_pct (the operating line's generator)
    ratings: Ratings | None = None
    # limiter set points: the red lines of engine.toml [limits], filled in by the engine loader
    n1_max_pct: float = 0.0
    n2_max_pct: float = 0.0
    egt_max_degR: float = 0.0
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived: the kernels'

    def __post_init__(self) -> None:
        object.__setattr__(self, "packed", pack_control(self))

    @property
    def trim_band(self) -> float:
        return self.trim_band_pct / 100.0

    @staticmethod
    def from_section(s: Section) -> "TurbofanControl":
        c = load(TurbofanControl, s)
        if any(d >= a for d, a in zip(c.ru_decel, c.ru_accel)):
            raise s.fail("ru_decel", "must lie below ru_accel at every point")
        if c.wf_min_pph >= c.wf_max_pph:
            raise s.fail("wf_min_pph", "must be below wf_max_pph")
        n = len(c.alt_n1c_pct)
        if len(c.alt_n2c_pct) != len(c.alt_mach) * n:
            raise s.fail("alt_n2c_pct", f"expected {len(c.alt_mach) * n} values (one line of "
                         f"{n} per alt_mach), got {len(c.alt_n2c_pct)}")
        for i, m in enumerate(c.alt_mach):
            line = c.alt_n2c_pct[i * n:(i + 1) * n]
            if any(b <= a for a, b in zip(line, line[1:])):
                raise s.fail("alt_n2c_pct", f"the line at Mach {m:g} must rise with N1")
        k = len(c.idle_mach) * len(c.idle_alt_ft)
        for key in ("flight_idle_n2_pct", "approach_idle_n2_pct"):
            if len(getattr(c, key)) != k:
                raise s.fail(key, f"expected {k} values (one row of {len(c.idle_alt_ft)} per "
                             f"idle_mach), got {len(getattr(c, key))}")
        return c

    # ------------------------------------------------------------- schedules
    def n1c_demand_pct(self, lever: float, t2_degR: float, pamb_psia: float,
                       alt_ft: float | None = None) -> float:
        """The lever's corrected N1 demand (% of design) at this TAT and static pressure
        (alt_ft: its pressure altitude, when already known)."""
        if alt_ft is None:
            alt_ft = pressure_altitude_ft(pamb_psia)
        return n1c_demand_pct(self.packed, float(lever), float(t2_degR), float(alt_ft))

    def n1_demand_rpm(self, inp, t2_degR: float, n1_design_rpm: float) -> float:
        n1c = self.n1c_demand_pct(inp.command.lever, t2_degR, inp.flight.pamb_psia)
        return n1c / 100.0 * n1_design_rpm * math.sqrt(t2_degR / T_SL_DEGR)

    def line_n2c_pct(self, n1c_pct: float, mach: float) -> float:
        """Corrected N2 (%) of the steady operating line at this corrected N1 and Mach number
        (bilinear; continued linearly past the ends of the N1 axis)."""
        return line_n2c_pct(self.packed, float(n1c_pct), float(mach))

    def n2_line_demand_rpm(self, inp, t2_degR: float, n1_design_rpm: float,
                           n2_design_rpm: float) -> float:
        """The operating line's N2 for the lever's N1 demand at the flight Mach number."""
        n1c = self.n1c_demand_pct(inp.command.lever, t2_degR, inp.flight.pamb_psia)
        return self.line_n2c_pct(n1c, inp.flight.mach) / 100.0 * n2_design_rpm \
            * math.sqrt(t2_degR / T_SL_DEGR)

    def idle_n2_pct(self, inp, alt_ft: float | None = None) -> float:
        """The idle in force (physical N2, %): ground idle on the ground; in the air the flight
        idle of this Mach and altitude; approach idle where the airplane selects it (in the air,
        and for a few seconds after touchdown)."""
        c, fl = inp.command, inp.flight
        if alt_ft is None:
            alt_ft = pressure_altitude_ft(fl.pamb_psia)
        return idle_n2_pct(self.packed, bool(c.on_ground), bool(c.approach), float(fl.mach),
                           float(alt_ft))

    def _errors(self, inp, t2_degR, n1, n2, egt_degR, n1d, n2d, n1c_dem=None, alt_ft=None):
        """Proportional errors of every loop (positive: the loop wants more fuel); n1c_dem: the
        lever's corrected N1 demand (%), alt_ft: the pressure altitude, when already known."""
        if alt_ft is None:
            alt_ft = pressure_altitude_ft(inp.flight.pamb_psia)
        if n1c_dem is None:
            n1c_dem = self.n1c_demand_pct(inp.command.lever, t2_degR, inp.flight.pamb_psia,
                                          alt_ft)
        return loop_errors(self.packed, float(n1c_dem), float(t2_degR), float(n1), float(n2),
                           float(egt_degR), self.idle_n2_pct(inp, alt_ft), float(n1d),
                           float(n2d))

    def step(self, inp, dt_s, n1, n2, n1dot, n2dot, p3_psia, egt_degR, ru, trim, n1d, n2d):
        """Fuel flow (pph), ratio units and trim after one control step, from the true speeds,
        P3 and EGT or, where inp.sensed has a reading, from that; in alternate mode (inp.faults'
        n1_control_lost) without the trim (no N1 feedback). The kernel control_step."""
        fl, c = inp.flight, inp.command
        sn = TRUE_SENSED if inp.sensed is TRUE_SENSORS else sensed_vector(inp.sensed)
        fa = inp.faults
        return control_step(self.packed, float(c.lever), bool(c.on_ground), bool(c.approach),
                            float(fl.mach), float(fl.pamb_psia), float(fl.t2_degR), sn,
                            fa is not NO_FAULTS and fa.n1_control_lost, float(dt_s), float(n1),
                            float(n2), float(n1dot), float(n2dot), float(p3_psia),
                            float(egt_degR), float(ru), float(trim), float(n1d), float(n2d))

    # ------------------------------------------------------------- steady state
    def steady_loops(self):
        return LOOPS

    def steady_trim(self, loop, inp, out, n1d, n2d) -> float:
        """The trim a steady state with this governing loop carries: the operating line's error
        there where the demand or an upper limiter governs (the trim has followed it), else 0."""
        if loop not in TRIM_LOOPS:
            return 0.0
        t = (out.n2_rpm - self.n2_line_demand_rpm(inp, inp.flight.t2_degR, n1d, n2d)) / n2d
        m = self.trim_max_pct / 100.0
        return m if t > m else -m if t < -m else t

    def _selected(self, inp, out, n1d, n2d) -> float:
        """The governors' selected request at a steady point (rate terms are zero there)."""
        e_n1, e_n2min, e_n1max, e_n2max, e_egt = self._errors(
            inp, inp.flight.t2_degR, out.n1_rpm, out.n2_rpm, out.t45_degR, n1d, n2d)
        k1, k2, k3 = self.k_n1_per_s, self.k_n2_per_s, self.k_egt_per_s
        return max(min(k1 * e_n1, k1 * e_n1max, k2 * e_n2max, k3 * e_egt), k2 * e_n2min)
    def ru_limits(self, inp, n2_rpm: float, n2d: float) -> tuple[float, float]:
        """Deceleration and acceleration schedule values (Wf/P3) at this core speed: the
        schedules are in corrected ratio units Wf / (P3 sqrt(T2 / 518.67)), the form that keeps
        the burner's temperature rise in proportion to the inlet temperature (similarity)."""
        return ru_limits(self.packed, float(inp.flight.t2_degR), float(n2_rpm), float(n2d))

    def steady_error(self, loop, inp, out, n1d, n2d) -> float:
        if loop in ("decel", "accel"):
            lo, hi = self.ru_limits(inp, out.n2_rpm, n2d)
            ref = lo if loop == "decel" else hi
            return (out.wf_pph / out.p3_psia - ref) / ref
        if loop == "wfmin":
            return (out.wf_pph - self.wf_min_pph) / self.wf_min_pph
        if loop == "wfmax":
            return (out.wf_pph - self.wf_max_pph) / self.wf_max_pph
        errs = dict(zip(LOOPS, self._errors(inp, inp.flight.t2_degR, out.n1_rpm,
                                            out.n2_rpm, out.t45_degR, n1d, n2d)))
        return errs[loop]

    def steady_admissible(self, loop, inp, out, n1d, n2d) -> bool:
        """Whether this steady point is one the control rests at with loop governing."""
        sel = self._selected(inp, out, n1d, n2d)
        tol = 1e-7
        wf = out.wf_pph
        lo, hi = self.ru_limits(inp, out.n2_rpm, n2d)
        ru = wf / out.p3_psia
        ru_ok = lo * (1 - 1e-9) <= ru <= hi * (1 + 1e-9)
        wf_ok = self.wf_min_pph * (1 - 1e-9) <= wf <= self.wf_max_pph * (1 + 1e-9)
        if loop == "decel":          # the governors want less fuel than the schedule allows
            return sel <= tol and wf_ok
        if loop == "accel":
            return sel >= -tol and wf_ok
        if loop == "wfmin":
            return sel <= tol and wf <= self.wf_min_pph * (1 + 1e-9) and ru >= lo * (1 - 1e-9)
        if loop == "wfmax":
            return sel >= -tol and ru <= hi * (1 + 1e-9)
        return abs(sel) <= tol and ru_ok and wf_ok
