"""Turbofan engine control (EEC): throttle to a corrected fan-speed demand, fuel-flow ratio-unit
integrator with min/max selection of governors and limiters, acceleration and deceleration
schedules on Wf/P3 against corrected core speed, and fuel-flow limits.

Each loop requests a rate of change of the ratio units RU = Wf/P3 (fraction per second) from a
proportional error with rate damping; the request is max(min(N1 demand, N1 max, N2 max, EGT max),
N2 minimum), so the loop that asks least fuel among the demand and the upper limiters governs unless
the idle (N2 minimum) governor asks more. RU is then held inside the acceleration and deceleration
schedules, and the fuel flow inside its limits.

The EEC reads N1, N2, P3, T2 and EGT through the inputs' Sensed record (a number there replaces
the true value: a failed or biased sensor). Steady states are solved with true sensors.

Alternate mode (the inputs' Faults.n1_control_lost: the N1 signal or governor lost): the N1
demand loop is replaced by an N2 governor on the corrected N2 that goes with the lever's corrected
N1 demand on the engine's steady operating line at the flight Mach number (control.toml alt_mach,
alt_n1c_pct, alt_n2c_pct: the line moves with the fan's working line, about 3 % of corrected N2
between sea-level static and M0.8, worth some 30 % of cruise thrust); the limiters (N1 max, N2 max,
EGT), the idle governor and the schedules stay.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass

from ..config import Section, load, num, nums
from ..interfaces import NO_FAULTS, TRUE_SENSORS
from ..tables import fct
from ..units import T_SL_DEGR

LOOPS = ("n1", "n2min", "n1max", "n2max", "egt", "decel", "wfmin", "accel", "wfmax")


def _where(xs: tuple[float, ...], x: float) -> tuple[int, float]:
    """Interval index and fraction of x on the increasing axis xs, clamped to its ends (a
    one-point axis: 0, 0)."""
    if x <= xs[0] or len(xs) == 1:
        return 0, 0.0
    if x >= xs[-1]:
        return len(xs) - 2, 1.0
    i = bisect_right(xs, x) - 1
    return i, (x - xs[i]) / (xs[i + 1] - xs[i])


@dataclass(frozen=True, slots=True)
class TurbofanControl:
    sample_period_s: float = num(1e-4, 0.1)
    n1c_idle_pct: float = num(0, 100)
    n1c_max_pct: float = num(50, 130)
    n2_min_pct: float = num(0, 100)
    k_n1_per_s: float = num(0, 1000)
    tau_n1_s: float = num(0, 10)
    k_n2_per_s: float = num(0, 1000)
    tau_n2_s: float = num(0, 10)
    k_egt_per_s: float = num(0, 1000)
    ru_n2c0_pct: float = num(0, 150)
    ru_dn2c_pct: float = num(0.1, 50)
    ru_accel: tuple[float, ...] = nums(min_len=2, lo=0, hi=1000)
    ru_decel: tuple[float, ...] = nums("ru_accel", lo=0, hi=1000)
    wf_min_pph: float = num(0, 1e6)
    wf_max_pph: float = num(0, 1e6)
    # alternate mode: corrected N2 (%) against corrected N1 (%) on the steady operating line,
    # one line per Mach number (alt_n2c_pct flattened Mach-major)
    alt_mach: tuple[float, ...] = nums(min_len=1, increasing=True, lo=0, hi=2)
    alt_n1c_pct: tuple[float, ...] = nums(min_len=2, increasing=True, lo=0, hi=150)
    alt_n2c_pct: tuple[float, ...] = nums(min_len=2, lo=0, hi=150)
    # limiter set points: the red lines of engine.toml [limits], filled in by the engine loader
    n1_max_pct: float = 0.0
    n2_max_pct: float = 0.0
    egt_max_degR: float = 0.0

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
            if any(b < a for a, b in zip(line, line[1:])) or line[-1] <= line[0]:
                raise s.fail("alt_n2c_pct", f"the line at Mach {m:g} must rise with N1 (never "
                             "fall)")
        return c

    def n1_demand_rpm(self, lever: float, t2_degR: float, n1_design_rpm: float) -> float:
        n1c = self.n1c_idle_pct + lever * (self.n1c_max_pct - self.n1c_idle_pct)
        return n1c / 100.0 * n1_design_rpm * math.sqrt(t2_degR / T_SL_DEGR)

    def n2_alt_demand_rpm(self, lever: float, t2_degR: float, mach: float,
                          n2_design_rpm: float) -> float:
        """Alternate mode's N2 demand: the corrected N2 of the operating line at the lever's
        corrected N1 demand and the flight Mach number (bilinear, clamped to the table)."""
        n1c = self.n1c_idle_pct + lever * (self.n1c_max_pct - self.n1c_idle_pct)
        i, f = _where(self.alt_n1c_pct, n1c)
        j, g = _where(self.alt_mach, mach)
        n, ys = len(self.alt_n1c_pct), self.alt_n2c_pct

        def on_line(k: int) -> float:
            a = ys[k * n + i]
            return a + f * (ys[k * n + i + 1] - a) if f else a
        n2c = on_line(j)
        if g:
            n2c += g * (on_line(j + 1) - n2c)
        return n2c / 100.0 * n2_design_rpm * math.sqrt(t2_degR / T_SL_DEGR)

    def _errors(self, lever, t2_degR, n1, n2, egt_degR, n1d, n2d):
        """Proportional errors of every loop (positive: the loop wants more fuel)."""
        e_n1 = (self.n1_demand_rpm(lever, t2_degR, n1d) - n1) / n1d
        e_n1max = self.n1_max_pct / 100.0 - n1 / n1d
        e_n2max = self.n2_max_pct / 100.0 - n2 / n2d
        e_egt = (self.egt_max_degR - egt_degR) / 1000.0
        e_n2min = self.n2_min_pct / 100.0 - n2 / n2d
        return e_n1, e_n2min, e_n1max, e_n2max, e_egt

    def step(self, inp, dt_s, n1, n2, n1dot, n2dot, p3_psia, egt_degR, ru, n1d, n2d):
        """Fuel flow (pph) and ratio units after one control step, from the true speeds, P3 and
        EGT or, where inp.sensed has a reading, from that; in alternate mode (inp.faults'
        n1_control_lost) governing N2 on the lever's operating-line N2 instead of N1."""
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
        e_n1, e_n2min, e_n1max, e_n2max, e_egt = self._errors(inp.command.lever, t2, n1, n2,
                                                              egt_degR, n1d, n2d)
        d1 = self.tau_n1_s * n1dot / n1d
        d2 = self.tau_n2_s * n2dot / n2d
        fa = inp.faults
        if fa is not NO_FAULTS and fa.n1_control_lost:       # alternate mode: N2 governs
            gov = self.k_n2_per_s * ((self.n2_alt_demand_rpm(
                inp.command.lever, t2, inp.flight.mach, n2d) - n2) / n2d - d2)
        else:
            gov = self.k_n1_per_s * (e_n1 - d1)
        r = min(gov, self.k_n1_per_s * (e_n1max - d1),
                self.k_n2_per_s * (e_n2max - d2), self.k_egt_per_s * e_egt)
        r = max(r, self.k_n2_per_s * (e_n2min - d2))
        ru = ru * math.exp(r * dt_s)          # exact for a constant request: rate-independent
        n2c = 100.0 * n2 / n2d / math.sqrt(t2 / T_SL_DEGR)
        lo = fct(n2c, self.ru_n2c0_pct, self.ru_dn2c_pct, self.ru_decel)
        hi = fct(n2c, self.ru_n2c0_pct, self.ru_dn2c_pct, self.ru_accel)
        ru = lo if ru < lo else hi if ru > hi else ru
        wf = ru * p3_psia
        wf = self.wf_min_pph if wf < self.wf_min_pph else self.wf_max_pph if wf > self.wf_max_pph \
            else wf
        return wf, wf / p3_psia

    # ------------------------------------------------------------- steady state
    def steady_loops(self):
        return LOOPS

    def _selected(self, inp, out, n1d, n2d) -> float:
        """The governors' selected request at a steady point (rate terms are zero there)."""
        e_n1, e_n2min, e_n1max, e_n2max, e_egt = self._errors(
            inp.command.lever, inp.flight.t2_degR, out.n1_rpm, out.n2_rpm, out.t45_degR, n1d, n2d)
        k1, k2, k3 = self.k_n1_per_s, self.k_n2_per_s, self.k_egt_per_s
        return max(min(k1 * e_n1, k1 * e_n1max, k2 * e_n2max, k3 * e_egt), k2 * e_n2min)

    def ru_limits(self, inp, n2_rpm: float, n2d: float) -> tuple[float, float]:
        """Deceleration and acceleration schedule values (Wf/P3) at this core speed."""
        n2c = 100.0 * n2_rpm / n2d / math.sqrt(inp.flight.t2_degR / T_SL_DEGR)
        return (fct(n2c, self.ru_n2c0_pct, self.ru_dn2c_pct, self.ru_decel),
                fct(n2c, self.ru_n2c0_pct, self.ru_dn2c_pct, self.ru_accel))

    def steady_error(self, loop, inp, out, n1d, n2d) -> float:
        if loop in ("decel", "accel"):
            lo, hi = self.ru_limits(inp, out.n2_rpm, n2d)
            ref = lo if loop == "decel" else hi
            return (out.wf_pph / out.p3_psia - ref) / ref
        if loop == "wfmin":
            return (out.wf_pph - self.wf_min_pph) / self.wf_min_pph
        if loop == "wfmax":
            return (out.wf_pph - self.wf_max_pph) / self.wf_max_pph
        errs = dict(zip(LOOPS, self._errors(inp.command.lever, inp.flight.t2_degR, out.n1_rpm,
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
