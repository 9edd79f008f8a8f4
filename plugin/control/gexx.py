"""GEXX fuel control CNTRL (AIR4548B Appendix A): speed demand from PLA, pressure-ratio demand,
rate-limited fuel flow and nozzle area, nominal VSV schedule (errata #11 on the A8 error sign).

The control reads the speed, T2 and P3 through the inputs' Sensed record (``measured``). It
governs the one spool's speed: a lost N1 governor (Faults.n1_control_lost, the turbofan EEC's
alternate mode) has no meaning here and is ignored."""

from __future__ import annotations

from dataclasses import dataclass

from ..config import Section, load, num, nums
from ..interfaces import Sensed
from ..tables import fct


def measured(sensed: Sensed, n_rpm: float, t2_degR: float, p3q2: float, p2_psia: float,
             design_rpm: float) -> tuple[float, float, float]:
    """(speed rpm, T2 degR, P3/P2) as the control reads them: the true values, or the sensors'
    readings where sensed has one (single spool: n1_pct, else n2_pct; P2 is not sensed)."""
    n_pct = sensed.n1_pct if sensed.n1_pct is not None else sensed.n2_pct
    if n_pct is not None:
        n_rpm = n_pct / 100.0 * design_rpm
    if sensed.t2_degR is not None:
        t2_degR = sensed.t2_degR
    if sensed.p3_psia is not None:
        p3q2 = sensed.p3_psia / p2_psia
    return n_rpm, t2_degR, p3q2


@dataclass(frozen=True, slots=True)
class GexxControl:
    sample_period_s: float = num(1e-4, 1.0)
    speed_err_gain: float = num(0, 10)
    speed_err_limit: float = num(0, 10)
    speed_rate_gain: float = num(0, 10)
    pr_err_norm: float = num(1e-3, 100)
    loop_gain_rpm: float = num(0, 1e6)
    fuel_rate_gain: float = num(0, 10)
    fuel_rate_limit: float = num(0, 10)
    fuel_min_pph: float = num(0, 1e6)
    fuel_max_pph: float = num(0, 1e6)
    a8_rate_gain: float = num(0, 10)
    a8_rate_limit: float = num(0, 10)
    a8_min_in2: float = num(0, 1e6)
    a8_max_in2: float = num(0, 1e6)
    pqd_pnrm0: float = num(-100, 200)
    pqd_dpnrm: float = num(1e-3, 100)
    pqd: tuple[float, ...] = nums(min_len=2, lo=0.5, hi=100)

    @staticmethod
    def from_section(s: Section) -> "GexxControl":
        c = load(GexxControl, s)
        if c.fuel_min_pph >= c.fuel_max_pph:
            raise s.fail("fuel_min_pph", "must be below fuel_max_pph")
        if c.a8_min_in2 >= c.a8_max_in2:
            raise s.fail("a8_min_in2", "must be below a8_max_in2")
        return c

    def scaled(self, k: float) -> "GexxControl":
        """The same control for an engine of k times the flow (fuel and area limits scale)."""
        from dataclasses import replace
        return replace(self, fuel_min_pph=self.fuel_min_pph * k, fuel_max_pph=self.fuel_max_pph * k,
                       a8_min_in2=self.a8_min_in2 * k, a8_max_in2=self.a8_max_in2 * k)

    def errors(self, pla: float, pnrm: float, n_rpm: float, ndot_rpm_s: float,
               p3q2: float) -> tuple[float, float]:
        """Speed error PNRME (with rate term) and pressure-ratio error PQE."""
        lim = self.speed_err_limit
        e = (pla - pnrm) * self.speed_err_gain
        e = -lim if e < -lim else lim if e > lim else e
        e = e - self.speed_rate_gain * pnrm * ndot_rpm_s / n_rpm
        e = -lim if e < -lim else lim if e > lim else e
        pqd = fct(pnrm, self.pqd_pnrm0, self.pqd_dpnrm, self.pqd)
        return e, (pqd - p3q2) / self.pr_err_norm

    def step(self, pla: float, dt_s: float, pnrm: float, n_rpm: float, ndot_rpm_s: float,
             p3q2: float, wf_pph: float, a8_in2: float) -> tuple[float, float]:
        """New (fuel flow pph, nozzle area in2) after one control step."""
        e_n, e_pr = self.errors(pla, pnrm, n_rpm, ndot_rpm_s, p3q2)
        lim = self.fuel_rate_limit
        r = self.fuel_rate_gain * ((e_n + e_pr) * self.loop_gain_rpm)
        r = -lim if r < -lim else lim if r > lim else r
        wf = wf_pph + wf_pph * dt_s * r
        wf = self.fuel_min_pph if wf < self.fuel_min_pph else \
            self.fuel_max_pph if wf > self.fuel_max_pph else wf
        lim = self.a8_rate_limit
        r = self.a8_rate_gain * ((e_n - e_pr) * self.loop_gain_rpm)
        r = -lim if r < -lim else lim if r > lim else r
        a8 = a8_in2 + a8_in2 * dt_s * r
        a8 = self.a8_min_in2 if a8 < self.a8_min_in2 else \
            self.a8_max_in2 if a8 > self.a8_max_in2 else a8
        return wf, a8
