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
from bisect import bisect_right
from dataclasses import dataclass

from ..atmosphere import pressure_altitude_ft
from ..config import Section, load, num, nums
from ..interfaces import NO_FAULTS, TRUE_SENSORS
from ..tables import fct
from ..units import T_SL_DEGR
from .ratings import Ratings

LOOPS = ("n1", "n2min", "n1max", "n2max", "egt", "decel", "wfmin", "accel", "wfmax")
TRIM_LOOPS = ("n1", "n1max", "n2max", "egt")     # steady loops at which the trim has learned


def _where(xs: tuple[float, ...], x: float) -> tuple[int, float]:
    """Interval index and fraction of x on the increasing axis xs, clamped to its ends (a
    one-point axis: 0, 0)."""
    if x <= xs[0] or len(xs) == 1:
        return 0, 0.0
    if x >= xs[-1]:
        return len(xs) - 2, 1.0
    i = bisect_right(xs, x) - 1
    return i, (x - xs[i]) / (xs[i + 1] - xs[i])


def _bilinear(xs, ys, table, x, y) -> float:
    """table (len(xs) rows of len(ys), row-major) at (x, y), clamped to the axes."""
    i, f = _where(xs, x)
    j, g = _where(ys, y)
    n = len(ys)

    def on_row(k: int) -> float:
        a = table[k * n + j]
        return a + g * (table[k * n + j + 1] - a) if g else a
    v = on_row(i)
    if f:
        v += f * (on_row(i + 1) - v)
    return v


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
        r = self.ratings
        if r is None:
            return self.n1c_idle_pct + lever * (self.n1c_max_pct - self.n1c_idle_pct)
        if alt_ft is None:
            alt_ft = pressure_altitude_ft(pamb_psia)
        return r.demand_n1c_pct(lever, self.n1c_idle_pct, t2_degR, alt_ft)

    def n1_demand_rpm(self, inp, t2_degR: float, n1_design_rpm: float) -> float:
        n1c = self.n1c_demand_pct(inp.command.lever, t2_degR, inp.flight.pamb_psia)
        return n1c / 100.0 * n1_design_rpm * math.sqrt(t2_degR / T_SL_DEGR)

    def line_n2c_pct(self, n1c_pct: float, mach: float) -> float:
        """Corrected N2 (%) of the steady operating line at this corrected N1 and Mach number
        (bilinear; continued linearly past the ends of the N1 axis)."""
        xs, n = self.alt_n1c_pct, len(self.alt_n1c_pct)
        j, g = _where(self.alt_mach, mach)
        if n1c_pct < xs[0]:
            i, f = 0, (n1c_pct - xs[0]) / (xs[1] - xs[0])
        elif n1c_pct > xs[-1]:
            i, f = n - 2, 1.0 + (n1c_pct - xs[-1]) / (xs[-1] - xs[-2])
        else:
            i, f = _where(xs, n1c_pct)
        ys = self.alt_n2c_pct

        def on_line(k: int) -> float:
            a = ys[k * n + i]
            return a + f * (ys[k * n + i + 1] - a)
        v = on_line(j)
        if g:
            v += g * (on_line(j + 1) - v)
        return v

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
        c = inp.command
        if c.on_ground and not c.approach:      # (approach idle is held after touchdown)
            return self.n2_min_pct
        fl = inp.flight
        table = self.approach_idle_n2_pct if c.approach else self.flight_idle_n2_pct
        v = _bilinear(self.idle_mach, self.idle_alt_ft, table, fl.mach,
                      pressure_altitude_ft(fl.pamb_psia) if alt_ft is None else alt_ft)
        return v if v > self.n2_min_pct else self.n2_min_pct

    def _errors(self, inp, t2_degR, n1, n2, egt_degR, n1d, n2d, n1c_dem=None, alt_ft=None):
        """Proportional errors of every loop (positive: the loop wants more fuel); n1c_dem: the
        lever's corrected N1 demand (%), alt_ft: the pressure altitude, when already known."""
        if n1c_dem is None:
            n1c_dem = self.n1c_demand_pct(inp.command.lever, t2_degR, inp.flight.pamb_psia,
                                          alt_ft)
        e_n1 = n1c_dem / 100.0 * math.sqrt(t2_degR / T_SL_DEGR) - n1 / n1d
        e_n1max = self.n1_max_pct / 100.0 - n1 / n1d
        e_n2max = self.n2_max_pct / 100.0 - n2 / n2d
        e_egt = (self.egt_max_degR - egt_degR) / 1000.0
        e_n2min = self.idle_n2_pct(inp, alt_ft) / 100.0 - n2 / n2d
        return e_n1, e_n2min, e_n1max, e_n2max, e_egt

    def step(self, inp, dt_s, n1, n2, n1dot, n2dot, p3_psia, egt_degR, ru, trim, n1d, n2d):
        """Fuel flow (pph), ratio units and trim after one control step, from the true speeds,
        P3 and EGT or, where inp.sensed has a reading, from that; in alternate mode (inp.faults'
        n1_control_lost) without the trim (no N1 feedback)."""
        t2 = inp.flight.t2_degR
        sn = inp.sensed
        if sn is not TRUE_SENSORS:
            if sn.n1_pct is not None:
                n1 = sn.n1_pct / 100.0 * n1d
            if sn.n2_pct is not None:
                n2 = sn.n2_pct / 100.0 * n2d
            if sn.p3_psia is not None:
                p3_psia = sn.p3_psia
            if sn.t2_degR is not None:
                t2 = sn.t2_degR
            if sn.egt_degR is not None:
                egt_degR = sn.egt_degR
        alt_ft = pressure_altitude_ft(inp.flight.pamb_psia)      # once per step
        n1c_dem = self.n1c_demand_pct(inp.command.lever, t2, inp.flight.pamb_psia, alt_ft)
        e_n1, e_n2min, e_n1max, e_n2max, e_egt = self._errors(inp, t2, n1, n2, egt_degR,
                                                              n1d, n2d, n1c_dem, alt_ft)
        d1 = self.tau_n1_s * n1dot / n1d
        d2 = self.tau_n2_s * n2dot / n2d
        rth = math.sqrt(t2 / T_SL_DEGR)
        fa = inp.faults
        alternate = fa is not NO_FAULTS and fa.n1_control_lost
        if alternate:                          # no N1 feedback: neither trim nor boost
            trim = boost = 0.0
        else:
            # while the fan lags its demand the core is asked a little more (at most
            # boost_max_pct): the fan's acceleration comes from the core's gas; none once N1 is
            # there
            boost = self.boost_per_n1 * e_n1
            bm = self.boost_max_pct / 100.0
            boost = bm if boost > bm else -bm if boost < -bm else boost
        n2c_dem = self.line_n2c_pct(n1c_dem, inp.flight.mach)
        e_gov = n2c_dem / 100.0 * rth - n2 / n2d + trim + boost
        gov = self.k_n2_per_s * (e_gov - d2)
        lim = min(self.k_n1_per_s * (e_n1max - d1), self.k_n2_per_s * (e_n2max - d2),
                  self.k_egt_per_s * e_egt)
        # the idle governor has its own lead: a deceleration's N2 rate arrives at idle with a
        # weak core whose EGT follows its fuel steeply, and it must take the fuel up before N2
        # crosses idle, not after (the chop's undershoot and EGT rebound)
        idle = self.k_n2_per_s * (e_n2min - self.tau_idle_s * n2dot / n2d)
        r = gov if gov < lim else lim
        governing = gov <= lim and gov >= idle
        if idle > r:
            r = idle
        ru_new = ru * math.exp(r * dt_s)       # exact for a constant request: rate-independent
        n2c = 100.0 * n2 / n2d / rth
        lo = rth * fct(n2c, self.ru_n2c0_pct, self.ru_dn2c_pct, self.ru_decel)
        hi = rth * fct(n2c, self.ru_n2c0_pct, self.ru_dn2c_pct, self.ru_accel)
        if ru_new < lo:
            ru_new, governing = lo, False
        elif ru_new > hi:
            ru_new, governing = hi, False
        wf = ru_new * p3_psia
        if wf < self.wf_min_pph:
            wf, governing = self.wf_min_pph, False
        elif wf > self.wf_max_pph:
            wf, governing = self.wf_max_pph, False
        band = self.trim_band
        lead = self.tau_trim_s * n1dot / n1d
        if governing and not alternate and -band < e_gov < band and -band < lead < band:
            # once the core is near its demand and the fan nearly steady, the fan's error, led
            # by its rate (where it is heading), trims the N2 demand (a large one, a biased N1
            # sensor or a dragging fan, in steps: the core follows, the fan follows the core);
            # the fan's lag behind the core in a transient is not learned
            trim += self.k_trim_per_s * (e_n1 - lead) * dt_s
            m = self.trim_max_pct / 100.0
            trim = m if trim > m else -m if trim < -m else trim
        return wf, wf / p3_psia, trim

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
        rth = math.sqrt(inp.flight.t2_degR / T_SL_DEGR)
        n2c = 100.0 * n2_rpm / n2d / rth
        return (rth * fct(n2c, self.ru_n2c0_pct, self.ru_dn2c_pct, self.ru_decel),
                rth * fct(n2c, self.ru_n2c0_pct, self.ru_dn2c_pct, self.ru_accel))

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
