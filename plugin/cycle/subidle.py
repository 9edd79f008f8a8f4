"""Low-speed gas path: the engine from rest to idle (start, windmill, rundown, relight).

Below idle the running engine's maps and balance leave their range (CMP2X's flow is tied to speed
and its work to GH; TRB41X has no work below a pressure ratio). Here every component has a
characteristic that stays defined down to zero speed and zero flow, and each one passes exactly
through the full model's own steady state at ground idle (the anchor), so that the two models agree
where they hand over.

Extension method (engines/README.md, "Low-speed characteristics"):

- Compressor and fan, in corrected flow and speed ratios to the anchor, w = Wc/Wc_ref and
  n = Nc/Nc_ref. Work follows Euler's equation with a fixed exit flow angle, linear in the flow
  coefficient phi = w/n: dtau = dtau_ref * n^2 * (1 + b - b*phi) = dtau_ref * ((1+b) n^2 - b w n).
  The loss adds a quadratic in the incidence, L = (1 - eta_ref) * (n^2 + k (w - n)^2), and the
  ideal temperature rise is dtau_ref * (n^2 lambda - L). At n = 0 the work vanishes, the torque
  does not (the flow drives the rotor: the windmill), and the pressure change is -k w^2: the
  locked-rotor loss. Actual work is never below ideal: the second law holds everywhere.
- Turbine: flow by Stodola's ellipse law, W sqrt(T) = K sqrt(Pin^2 - Pout^2), with a small laminar
  term so the law stays invertible at zero flow; work per unit flow
  eta_ref * (2 u sqrt(s s_ref) - u^2 s_ref) * cp T_in, s = 1 - PR^-(g-1)/g the ideal drop and
  u the corrected speed ratio: the parabolic efficiency against blade-speed ratio written so that
  it stays finite at zero speed (stall torque) and turns into windage (negative work) when the
  rotor spins faster than its flow drives it.
- Nozzles: the same ellipse to ambient below the critical pressure ratio, choked above.
- Ducts and burner: pressure loss proportional to the corrected flow squared.
- Burner: heat release times a combustion efficiency on the burner loading (Lefebvre's theta,
  P3^1.75 exp(T3/300) / W), eta = 1 - (1 - eta_ref)^(theta/theta_ref); heat soak of Eq. 3.
- Shafts: torque balance (speed never below zero), friction torque, accessory and pump loads,
  starter torque on the HP spool. A malfunction's drag (the inputs' Faults: lp_drag_lbf_ft,
  hp_drag_lbf_ft; a single spool takes both) adds to the friction torque, with its shape
  Q tanh(N / friction speed): Coulomb-like, it holds a spool at rest and never drives it
  backwards.
- Health (the inputs' Health record): flow scalars divide the characteristics' reference flows
  (compressors, turbines, nozzle areas); efficiency scalars multiply the ideal rise of a compressor
  and the work of a turbine where they do work, and divide them where the blade row is a loss
  (locked rotor, windage); the burner's multiplies the combustion efficiency.

The gas path is quasi-steady: the flows and pressures of each step are solved by Newton on the
flow-continuity residuals (two for a turbojet, four for a turbofan), from the last step's solution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..interfaces import health_vector
from ..units import J_FT_LBF_PER_BTU, P_SL_PSIA, RPM_DOT_PER_BTU_S, T_SL_DEGR
from . import subidle_kernel as SK


# the characteristics themselves are the kernels of subidle_kernel.py, with its constants:
# CHOKE_RATIO, the Pamb/P at which the nozzle ellipse is taken as choked; FAR_STOICH, beyond
# which kerosene finds no oxygen and does not burn; LAMINAR, the ellipse laws' laminar term
R_BTU, RAD_S_PER_RPM, CHOKE_RATIO = SK.R_BTU, SK.RAD_S_PER_RPM, SK.CHOKE_RATIO



def _gr(cp: float) -> float:
    """(gamma - 1) / gamma = R / cp."""
    return R_BTU / cp


@dataclass(frozen=True, slots=True)
class CompressorChar:
    wc_ref: float
    nc_ref: float
    dtau_ref: float
    eta_ref: float
    euler_slope: float
    loss_curvature: float
    cp: float

    @staticmethod
    def anchored(w, n, p_in, t_in, p_out, t_out, pw, euler_slope, loss_curvature):
        th, de = t_in / T_SL_DEGR, p_in / P_SL_PSIA
        cp = pw / (w * (t_out - t_in))
        dtau = t_out / t_in - 1.0
        dtau_i = (p_out / p_in) ** _gr(cp) - 1.0
        return CompressorChar(w * math.sqrt(th) / de, n / math.sqrt(th), dtau, dtau_i / dtau,
                              euler_slope, loss_curvature, cp)

@dataclass(frozen=True, slots=True)
class TurbineChar:
    k_flow: float          # W sqrt(T) / sqrt(Pin^2 - Pout^2) at the anchor
    nc_ref: float          # N / sqrt(T_in) at the anchor
    s_ref: float           # ideal drop 1 - PR^-gr at the anchor
    eta_ref: float
    cp: float

    @staticmethod
    def anchored(w, n, p_in, t_in, p_out, t_out, pw):
        cp = pw / (w * (t_in - t_out))
        s = 1.0 - (p_out / p_in) ** _gr(cp)
        q = math.sqrt(p_in * p_in - p_out * p_out)
        return TurbineChar(w * math.sqrt(t_in) / q, n / math.sqrt(t_in), s,
                           (1.0 - t_out / t_in) / s, cp)

@dataclass(frozen=True, slots=True)
class NozzleChar:
    k_flow: float
    thrust_coeff: float
    gamma: float

    @staticmethod
    def anchored(w, t, p, pamb, thrust_coeff, gamma):
        q = w * math.sqrt(t)
        if pamb / p > CHOKE_RATIO:
            return NozzleChar(q / math.sqrt(p * p - pamb * pamb), thrust_coeff, gamma)
        return NozzleChar(q / (p * math.sqrt(1.0 - CHOKE_RATIO ** 2)), thrust_coeff, gamma)

@dataclass(frozen=True, slots=True)
class BurnerChar:
    heat_btu_lbm: float        # effective heating value (reproduces the anchor's T4)
    eta_ref: float             # combustion efficiency at the anchor's loading
    theta_ref: float           # loading parameter at the anchor
    dp_k: float
    cp: float
    soak_h_gain: float         # Btu/s per (lbm/s) per degR (Eq. 3)
    metal_capacity_btu_degR: float

    def theta(self, p3, t3, w36):
        """Lefebvre's loading parameter P3^1.75 exp(T3 / 300) / W (the kernel's)."""
        return SK.burner_theta(float(p3), float(t3), float(w36))

    def efficiency(self, p3, t3, w36):
        return SK.burner_efficiency(self.eta_ref, self.theta_ref, self.theta(p3, t3, w36))

@dataclass(frozen=True, slots=True)
class SubIdleParams:
    turbofan: bool
    inlet_recovery: float      # of the running engine's input P2, at its idle flow
    w2_ref: float
    w21_ref: float
    fan_bypass: CompressorChar | None
    fan_hub: CompressorChar | None
    booster: CompressorChar | None
    hpc: CompressorChar
    hpt: TurbineChar
    lpt: TurbineChar | None
    core_nozzle: NozzleChar
    bypass_nozzle: NozzleChar | None
    k_hub_duct: float
    k_booster_duct: float
    k_interturbine_duct: float
    k_exhaust_duct: float
    k_bypass_duct: float
    burner: BurnerChar
    cool1_frac: float          # joins ahead of the HP rotor
    cool2_frac: float          # joins after the HP turbine (jet: turbine exit; fan: LPT inlet)
    lp_inertia_slug_ft2: float
    hp_inertia_slug_ft2: float
    lp_load: tuple[float, float]   # parasitic/accessory power a2 N^2 + a3 N^3 (Btu/s)
    hp_load: tuple[float, float]
    lp_friction_lbf_ft: float
    hp_friction_lbf_ft: float
    friction_speed_rpm: float      # friction torque = Q tanh(N / this)
    speed_floor_rpm: float         # torques are evaluated at no less than this speed


class SubIdleResult(NamedTuple):
    w2: float
    w13: float
    w21: float
    p13: float
    t13: float
    p3: float
    t3: float
    w36: float
    t4: float
    p4: float
    t41: float
    p45: float
    t45: float
    p5: float
    t5: float
    p7: float
    w_core: float
    fg_core: float
    fg_bypass: float
    ram_drag: float
    pw_lp_net: float
    pw_hp_net: float
    pw_hpt: float
    pw_lpt: float
    pw_fan: float
    pw_booster: float
    pw_hpc: float
    qpc: float
    far: float
    theta_rel: float
    eta_b: float


class SubIdleModel:
    """The low-speed gas path and shafts of one engine (no control: fuel, starter power and the
    lit flag come from outside)."""

    def __init__(self, p: SubIdleParams) -> None:
        self.p = p
        self.n_x = 4 if p.turbofan else 2
        self.packed = SK.pack_subidle(p)

    @staticmethod
    def x_start():
        """No fixed starting point: the wrapper's similarity guess (fullrange)."""
        return None

    def gas_path(self, x, n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s, starter_btu_s,
                 eta_fixed=None):
        """Residuals and results at unknowns x (flows relative to the anchor, pressures over
        ambient) for speeds n1, n2 (rpm), fuel lbm/s, flame on or off, metal temperature tm.
        With tm None there is no heat soak; eta_fixed, when given, replaces the burner's
        loading-dependent combustion efficiency (the TF generator's similarity tables). The
        kernel subidle_kernel.gas_path; a point off every map gives non-finite residuals."""
        res, r = np.empty(4), np.empty(SK.N_R)
        SK.gas_path(self.packed, np.array(x, dtype=np.float64), *self._args(
            n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s, starter_btu_s, eta_fixed), res, r)
        return tuple(res[:self.n_x].tolist()), tuple.__new__(SubIdleResult, r.tolist())

    def _args(self, n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s, starter_btu_s, eta_fixed):
        fl, fa, hl = inp.flight, inp.faults, inp.health
        return (float(n1), float(n2), float(wf_lbm_s), bool(lit), tm is not None,
                0.0 if tm is None else float(tm), fl.p2_psia, fl.t2_degR, fl.pamb_psia,
                fl.v0_ft_s, inp.loads.bleed_frac,
                health_vector(hl),
                fa.lp_drag_lbf_ft, fa.hp_drag_lbf_ft, float(offtake_btu_s),
                float(starter_btu_s), math.nan if eta_fixed is None else float(eta_fixed))

    def solve(self, x0, n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s, starter_btu_s,
              iterations: int = 8, tol: float = 1e-9, eta_fixed=None):
        """Newton on the continuity residuals from x0 (the kernel subidle_kernel.solve).
        Returns (x, result, converged); result None where even x0 is off every map."""
        x = np.array(x0, dtype=np.float64)
        r = np.empty(SK.N_R)
        ok, evaluated = SK.solve(self.packed, x, *self._args(
            n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s, starter_btu_s, eta_fixed),
            int(iterations), float(tol), r)
        if not evaluated:
            return list(x0), None, False
        return x.tolist(), tuple.__new__(SubIdleResult, r.tolist()), bool(ok)

    def derivatives(self, r: SubIdleResult, n1, n2):
        """Spool accelerations (rpm/s): torque over inertia, the torque taken at no less than the
        floor speed so that it stays finite at rest."""
        p = self.p
        f = p.speed_floor_rpm
        n2dot = RPM_DOT_PER_BTU_S * r.pw_hp_net / (p.hp_inertia_slug_ft2 * max(n2, f))
        n1dot = RPM_DOT_PER_BTU_S * r.pw_lp_net / (p.lp_inertia_slug_ft2 * max(n1, f)) \
            if p.turbofan else n2dot
        return n1dot, n2dot


def starter_power_btu_s(torque_stall_lbf_ft: float, free_speed_rpm: float, supply_psia: float,
                        ref_psia: float, pamb_psia: float, n_rpm: float, floor_rpm: float) -> float:
    """Air-turbine starter at the HP shaft: torque falls linearly from stall to zero at its
    free-running speed; both scale with the supply pressure above ambient (torque with the
    pressure ratio, free speed with its square root, as for a choked-inlet impulse turbine)."""
    pi = (supply_psia - pamb_psia) / (ref_psia - pamb_psia) if ref_psia > pamb_psia else 0.0
    if pi <= 0.0:
        return 0.0
    n_free = free_speed_rpm * math.sqrt(pi)
    q = torque_stall_lbf_ft * pi * (1.0 - n_rpm / n_free)
    if q < 0.0:
        q = 0.0          # an overrunning clutch: the starter never brakes the engine
    return q * max(n_rpm, floor_rpm) * RAD_S_PER_RPM / J_FT_LBF_PER_BTU

