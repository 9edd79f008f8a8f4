"""GEXX fuel control CNTRL (AIR4548B Appendix A): speed demand from PLA, pressure-ratio demand,
rate-limited fuel flow and nozzle area, nominal VSV schedule (errata #11 on the A8 error sign).

The control reads the speed, T2 and P3 through the inputs' Sensed record (``measured``). It
governs the one spool's speed: a lost N1 governor (Faults.n1_control_lost, the turbofan EEC's
alternate mode) has no meaning here and is ignored."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config import Section, load, num, nums
from ..jit import kernel
from ..tables import fct_k

# the packed form the kernels read (GexxControl.packed): the scalars (SCALARS' order), then the
# pressure-ratio demand's table
SCALARS = ("sample_period_s", "speed_err_gain", "speed_err_limit", "speed_rate_gain",
           "pr_err_norm", "loop_gain_rpm", "fuel_rate_gain", "fuel_rate_limit", "fuel_min_pph",
           "fuel_max_pph", "a8_rate_gain", "a8_rate_limit", "a8_min_in2", "a8_max_in2",
           "pqd_pnrm0", "pqd_dpnrm")
(K_SAMPLE, K_SPEED_GAIN, K_SPEED_LIMIT, K_SPEED_RATE, K_PR_NORM, K_LOOP_GAIN, K_FUEL_GAIN,
 K_FUEL_LIMIT, K_FUEL_MIN, K_FUEL_MAX, K_A8_GAIN, K_A8_LIMIT, K_A8_MIN, K_A8_MAX, K_PQD0,
 K_DPQD) = range(16)
K_PQD = 16


@kernel
def errors_k(c, pla, pnrm, n_rpm, ndot_rpm_s, p3q2):
    """Speed error PNRME (with rate term) and pressure-ratio error PQE."""
    lim = c[K_SPEED_LIMIT]
    e = (pla - pnrm) * c[K_SPEED_GAIN]
    e = -lim if e < -lim else lim if e > lim else e
    e = e - c[K_SPEED_RATE] * pnrm * ndot_rpm_s / n_rpm
    e = -lim if e < -lim else lim if e > lim else e
    pqd = fct_k(pnrm, c[K_PQD0], c[K_DPQD], c[K_PQD:])
    return e, (pqd - p3q2) / c[K_PR_NORM]


@kernel
def step_k(c, pla, dt_s, pnrm, n_rpm, ndot_rpm_s, p3q2, wf_pph, a8_in2):
    """New (fuel flow pph, nozzle area in2) after one control step."""
    e_n, e_pr = errors_k(c, pla, pnrm, n_rpm, ndot_rpm_s, p3q2)
    lim = c[K_FUEL_LIMIT]
    r = c[K_FUEL_GAIN] * ((e_n + e_pr) * c[K_LOOP_GAIN])
    r = -lim if r < -lim else lim if r > lim else r
    wf = wf_pph + wf_pph * dt_s * r
    wf = c[K_FUEL_MIN] if wf < c[K_FUEL_MIN] else c[K_FUEL_MAX] if wf > c[K_FUEL_MAX] else wf
    lim = c[K_A8_LIMIT]
    r = c[K_A8_GAIN] * ((e_n - e_pr) * c[K_LOOP_GAIN])
    r = -lim if r < -lim else lim if r > lim else r
    a8 = a8_in2 + a8_in2 * dt_s * r
    a8 = c[K_A8_MIN] if a8 < c[K_A8_MIN] else c[K_A8_MAX] if a8 > c[K_A8_MAX] else a8
    return wf, a8


@kernel
def measured_k(sensed, n_rpm, t2_degR, p3q2, p2_psia, design_rpm):
    """(speed rpm, T2 degR, P3/P2) as the control reads them: the true values, or the sensors'
    readings where the sensed vector (control.fadec S_*; NaN: the true value) has one (single
    spool: n1_pct, else n2_pct; P2 is not sensed)."""
    n_pct = sensed[0] if sensed[0] == sensed[0] else sensed[1]
    if n_pct == n_pct:
        n_rpm = n_pct / 100.0 * design_rpm
    if sensed[3] == sensed[3]:
        t2_degR = sensed[3]
    if sensed[2] == sensed[2]:
        p3q2 = sensed[2] / p2_psia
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
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived: the kernels'

    def __post_init__(self) -> None:
        object.__setattr__(self, "packed", np.array(
            [float(getattr(self, k)) for k in SCALARS] + list(self.pqd), dtype=np.float64))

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
        return errors_k(self.packed, float(pla), float(pnrm), float(n_rpm), float(ndot_rpm_s),
                        float(p3q2))

    def step(self, pla: float, dt_s: float, pnrm: float, n_rpm: float, ndot_rpm_s: float,
             p3q2: float, wf_pph: float, a8_in2: float) -> tuple[float, float]:
        """New (fuel flow pph, nozzle area in2) after one control step."""
        return step_k(self.packed, float(pla), float(dt_s), float(pnrm), float(n_rpm),
                      float(ndot_rpm_s), float(p3q2), float(wf_pph), float(a8_in2))
