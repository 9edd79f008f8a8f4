"""Main burner with heat soak (AIR4548B Eq. 3; GEXX lines 1499-1525)."""

from __future__ import annotations

from dataclasses import dataclass

from ..config import Section, load, num
from ..jit import kernel


@kernel
def burner_k(dt_per_far, dt_far_curvature, pressure_loss_coeff, soak_h_gain, soak_gas_drop,
             w36_lbm_s, wf_lbm_s, t3_degR, p3_psia, tm_metal_degR, loss_scale, eff):
    """Burner.evaluate with its data as scalars: (T4, P4, W4, FAR4, QPC)."""
    far = wf_lbm_s / w36_lbm_s
    t4a = t3_degR + dt_per_far * far * (1.0 - dt_far_curvature * far) * eff
    p4 = p3_psia - pressure_loss_coeff * loss_scale * w36_lbm_s * w36_lbm_s * t3_degR / p3_psia
    # heat soak: metal at TMPC exchanges with the mean gas temperature (Eq. 3)
    dm = 0.5 * (t3_degR + t4a) - tm_metal_degR
    qpc = w36_lbm_s * dm * soak_h_gain
    t4 = t4a - dm * soak_gas_drop
    return t4, p4, w36_lbm_s + wf_lbm_s, far, qpc


@dataclass(frozen=True, slots=True)
class Burner:
    dt_per_far_degR: float = num(0, 1e6)
    dt_far_curvature: float = num(0, 100)
    pressure_loss_coeff: float = num(0, 1)
    soak_h_gain: float = num(0, 10)
    soak_gas_drop: float = num(0, 1)
    soak_metal_gain: float = num(0, 100)

    @staticmethod
    def from_section(s: Section) -> "Burner":
        return load(Burner, s)

    def evaluate(self, w36_lbm_s: float, wf_lbm_s: float, t3_degR: float, p3_psia: float,
                 tm_metal_degR: float, loss_scale: float, eff: float = 1.0):
        """Returns (T4, P4, W4, FAR4, heat to metal QPC in Btu/s).

        loss_scale divides the W^2 loss coefficient (1/k^2 for an engine scaled by flow k); eff
        scales the combustion temperature rise (the burner's health, 1 when new).
        """
        return burner_k(self.dt_per_far_degR, self.dt_far_curvature, self.pressure_loss_coeff,
                        self.soak_h_gain, self.soak_gas_drop, w36_lbm_s, wf_lbm_s, t3_degR,
                        p3_psia, tm_metal_degR, loss_scale, eff)
