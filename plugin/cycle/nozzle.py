"""Convergent nozzle: data of the GEXX flow balance, its inverse, and gross thrust.

The flow balance itself (the pressure ratio the nozzle needs to pass W7 through its effective area
against the one it has, lines 1583-1593) runs inside the exhaust volume's substep loop
(volume.substeps). ``area_for_flow`` is its inverse. ``gross_thrust`` is not in GEXX:
momentum plus pressure thrust of a convergent nozzle, choked or not, times a thrust coefficient.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config import Section, load, num
from ..jit import kernel
from ..units import G_LBM_FT_PER_LBF_S2, IN2_PER_FT2, R_AIR_FT_LBF_PER_LBM_DEGR


@dataclass(frozen=True, slots=True)
class Nozzle:
    cd_slope: float = num(0, 1)
    cd_intercept: float = num(0.1, 1.2)
    crit_flow_a: float = num(0, 10)
    crit_flow_b: float = num(0, 1)
    choke_fps_a: float = num(0, 10)
    choke_fps_b: float = num(0, 1)
    subcrit_c1: float = num(-10, 10)
    subcrit_c2: float = num(-10, 10)
    flow_relax: float = num(0, 2)
    cd_max: float = num(0.5, 1.0)
    thrust_coeff: float = num(0.5, 1.0)

    @staticmethod
    def from_section(s: Section) -> "Nozzle":
        return load(Nozzle, s)

    def discharge_coeff(self, pr: float) -> float:
        cd = self.cd_slope * (pr - 1.0) + self.cd_intercept
        return cd if cd < self.cd_max else self.cd_max

    def area_for_flow(self, w7: float, t7: float, p7: float, pamb: float) -> float:
        """Geometric area (in2) at which flow_error is zero for this flow and pressure ratio."""
        pr = p7 / pamb
        c1, c2 = self.subcrit_c1, self.subcrit_c2
        fps = (c1 + math.sqrt(c1 * c1 - 4.0 * c2 * (1.0 - pr))) / (2.0 * c2)   # unchoked root
        if fps > self.choke_fps_a - self.choke_fps_b * t7:
            fps = pr                                                          # choked
        a8_eff = w7 * math.sqrt(t7) / p7 / (self.crit_flow_a - self.crit_flow_b * t7) * pr / fps
        return a8_eff / self.discharge_coeff(pr)

    def gross_thrust(self, w7: float, t7: float, p7: float, gamma: float, pamb: float) -> float:
        """Gross thrust (lbf) of this nozzle passing w7 (lbm/s) at total T7, P7."""
        return convergent_gross_thrust(w7, t7, p7, gamma, pamb, self.thrust_coeff)


@kernel
def convergent_gross_thrust(w: float, t: float, p: float, gamma: float, pamb: float,
                            thrust_coeff: float) -> float:
    """Gross thrust (lbf) of a convergent nozzle passing w (lbm/s) at total t (degR), p (psia):
    momentum plus pressure thrust at the throat, choked or fully expanded, times thrust_coeff."""
    if p <= pamb or w <= 0.0:
        return 0.0
    gm1 = gamma - 1.0
    exponent = gamma / gm1
    p_crit_ratio = (2.0 / (gamma + 1.0)) ** exponent          # P8/P7 when choked
    grt = G_LBM_FT_PER_LBF_S2 * R_AIR_FT_LBF_PER_LBM_DEGR       # ft^2/(s^2 degR)
    if pamb / p <= p_crit_ratio:                              # choked: sonic throat
        t8 = 2.0 * t / (gamma + 1.0)
        p8 = p * p_crit_ratio
        v8 = math.sqrt(gamma * grt * t8)
    else:                                                     # fully expanded to ambient
        p8 = pamb
        t8 = t * (pamb / p) ** (gm1 / gamma)
        v8 = math.sqrt(2.0 * exponent * grt * (t - t8))
    rho8 = p8 * IN2_PER_FT2 / (R_AIR_FT_LBF_PER_LBM_DEGR * t8)   # lbm/ft^3
    area_ft2 = w / (rho8 * v8)                                   # throat area passing w
    fg = w * v8 / G_LBM_FT_PER_LBF_S2 + (p8 - pamb) * IN2_PER_FT2 * area_ft2
    return thrust_coeff * fg


@kernel
def convergent_flow(p: float, t: float, area_in2: float, pamb: float, gamma: float) -> float:
    """Ideal mass flow (lbm/s) through a convergent throat of area_in2 from total p, t to pamb."""
    gm1 = gamma - 1.0
    pr = p / pamb
    if pr <= 1.0:
        return 0.0
    pr_crit = (0.5 * (gamma + 1.0)) ** (gamma / gm1)
    if pr >= pr_crit:
        m2 = 1.0
    else:
        m2 = 2.0 / gm1 * (pr ** (gm1 / gamma) - 1.0)
    f = 1.0 + 0.5 * gm1 * m2
    return area_in2 * p * math.sqrt(gamma * G_LBM_FT_PER_LBF_S2 / (R_AIR_FT_LBF_PER_LBM_DEGR * t)
                                    * m2) * f ** (-0.5 * (gamma + 1.0) / gm1)
