"""Station-7 volume dynamics (GEXX VD7 / VDPHXX; AIR4548B Eq. 4).

A lumped volume between turbine exit (station 5) and nozzle (station 7): its pressure P7 and
enthalpy H7 follow the energy and mass balance of inflow W5 (set by the turbine) and outflow W7 (set
by the nozzle), and the inlet pressure P5 is recomputed so that the flow path is consistent. One call
is one substep of ``dt_sub_s``; the caller runs several per engine step.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..config import Section


@dataclass(frozen=True, slots=True)
class Volume:
    substep_max_s: float
    momentum_const: float
    continuity_const: float
    area_over_length_in: float
    volume_in3: float

    @staticmethod
    def from_section(s: Section) -> "Volume":
        v = Volume(
            substep_max_s=s.take_float("substep_max_s", 1e-5, 1.0),
            momentum_const=s.take_float("momentum_const", 0, 1e6),
            continuity_const=s.take_float("continuity_const", 0, 1e6),
            area_over_length_in=s.take_float("area_over_length_in", 1e-6, 1e6),
            volume_in3=s.take_float("volume_in3", 1e-3, 1e9),
        )
        s.finish()
        return v

    def gains(self, dt_sub_s: float, size_scale: float) -> tuple[float, float]:
        """CM (momentum) and CCE (continuity) gains for a substep; size_scale multiplies A/L and V."""
        cm = 0.5 * self.momentum_const * dt_sub_s * self.area_over_length_in * size_scale
        cce = dt_sub_s * self.continuity_const / (self.volume_in3 * size_scale)
        return cm, cce


def volume_substep(gamma: float, cm: float, cce: float, h5: float, p5: float, dp57: float,
                   w5: float, w7: float, h7: float, p7: float):
    """One VD7 substep. Returns (P5, W5, H7, P7) with P5 and W5 as VD7 leaves them."""
    p1 = p5 + dp57
    qgm = 1.0 / gamma
    ce = (gamma - 1.0) * cce
    dcm = cm * ce
    whn3 = w7 * h7
    dp_act = ce * (w5 * h5 - whn3)
    p5 = p5 + dp_act - (p1 - p7)
    # VDPHXX (errata #10)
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
    p7n = p7 + ce * (whn - whn3)
    return p5, wn + wn - w5, h7n, p7n
