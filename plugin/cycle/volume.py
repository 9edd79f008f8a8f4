"""Station-7 volume dynamics (GEXX VD7 / VDPHXX; AIR4548B Eq. 4).

A lumped volume between turbine exit (station 5) and nozzle (station 7): its pressure P7 and
enthalpy H7 follow the energy and mass balance of inflow W5 (set by the turbine) and outflow W7 (set
by the nozzle), and the inlet pressure P5 is recomputed so that the flow path is consistent. One call
is one substep of ``dt_sub_s``; the caller runs several per engine step.
"""

from __future__ import annotations

from dataclasses import dataclass

import math

from ..config import Section, load, num
from ..jit import kernel


@dataclass(frozen=True, slots=True)
class Volume:
    substep_max_s: float = num(1e-5, 1.0)
    momentum_const: float = num(0, 1e6)
    continuity_const: float = num(0, 1e6)
    area_over_length_in: float = num(1e-6, 1e6)
    volume_in3: float = num(1e-3, 1e9)

    @staticmethod
    def from_section(s: Section) -> "Volume":
        return load(Volume, s)


@kernel
def gains(momentum_const, continuity_const, area_over_length_in, volume_in3, dt_sub_s,
          size_scale):
    """CM (momentum) and CCE (continuity) gains for a substep; size_scale multiplies A/L and V."""
    cm = 0.5 * momentum_const * dt_sub_s * area_over_length_in * size_scale
    cce = dt_sub_s * continuity_const / (volume_in3 * size_scale)
    return cm, cce


@kernel
def substeps(vol_cm, vol_cce, n_sub, gamma, h5, p5, w5, t5, duct_coeff, wfc, w7, h7, p7, a8_in2,
             pamb, c0, c1, c2, c3, sg, so, cd_s, cd_i, cd_max, fa, fb, ha, hb, s1, s2, relax):
    """n_sub substeps of the station-7 volume (VD7/VDPHXX, errata #10) discharging through the
    nozzle, whose flow W7 is relaxed each substep toward the nozzle's own flow balance (lines
    1571-1593, errata #9), with the nozzle's data (Nozzle's fields) and the products' nozzle
    temperature fit (c0..c3, strip gain and offset) as scalars. Returns (P5, W5, H7, P7, W7) as
    the listing leaves them."""
    qgm = 1.0 / gamma
    ce = (gamma - 1.0) * vol_cce
    dcm = vol_cm * ce
    cm = vol_cm
    duct_t5 = -duct_coeff * t5
    for _ in range(n_sub):
        dp57 = duct_t5 * w5 * w5 / p5
        # VD7: volume pressure change from the energy balance, inlet pressure made consistent
        whn3 = w7 * h7
        dp_act = ce * (w5 * h5 - whn3)
        p5 = p5 + dp_act - (p5 + dp57 - p7)
        # VDPHXX: inlet flow from the momentum balance, then enthalpy and pressure
        wn = w5 + dcm * whn3 + cm * dp_act
        if wn < 0.0:
            wn = wn / (1.0 + dcm * h7)
            whn = wn * h7
        elif wn == 0.0:
            whn = 0.0
        else:
            wn = wn / (1.0 + dcm * h5)
            whn = wn * h5
        h7n = h7 + ce * h7 * (whn - whn3 - qgm * h7 * (wn - w7)) / p7
        p7 = p7 + ce * (whn - whn3)
        h7 = h7n
        w5 = wn + wn - w5
        # nozzle temperature and flow balance (YP8)
        far7 = wfc / (w7 - wfc)
        hj = (1.0 - sg * (h7 + so) * far7) * h7
        t7 = ((c3 * hj + c2) * hj + c1) * hj + c0
        pr = p7 / pamb
        cd = cd_s * (pr - 1.0) + cd_i
        if cd > cd_max:
            cd = cd_max
        fps = pr * (w7 * math.sqrt(t7) / (cd * a8_in2) / p7 / (fa - fb * t7))
        req = fps
        if fps <= ha - hb * t7:
            req = 1.0 - s1 * fps + s2 * fps * fps
        w7 = w7 * (1.0 + relax * ((pr - req) / req))
    return p5, w5, h7, p7, w7
