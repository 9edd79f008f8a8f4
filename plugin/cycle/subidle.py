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

from ..interfaces import NO_FAULTS
from ..units import (G_LBM_FT_PER_LBF_S2, J_FT_LBF_PER_BTU, P_SL_PSIA, R_AIR_FT_LBF_PER_LBM_DEGR,
                     RPM_DOT_PER_BTU_S, T_SL_DEGR)
from .nozzle import convergent_gross_thrust

R_BTU = R_AIR_FT_LBF_PER_LBM_DEGR / J_FT_LBF_PER_BTU
RAD_S_PER_RPM = 2.0 * math.pi / 60.0
CHOKE_RATIO = 1.0 / 1.85          # Pamb/P at which the nozzle ellipse is taken as choked
FAR_STOICH = 0.0676               # kerosene: fuel beyond this finds no oxygen and does not burn
LAMINAR = 1e-3                    # laminar term of the ellipse laws: at the smallest flows the
                                  # pressure drop turns linear in flow (as a viscous flow's does),
                                  # which keeps the balance regular down to zero flow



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

    def evaluate(self, w, n, p_in, t_in, flow=1.0, eff=1.0):
        """(P out, T out, power absorbed Btu/s); flow, eff: the component's health."""
        th = t_in / T_SL_DEGR
        om = w * math.sqrt(th) / (p_in / P_SL_PSIA) / (self.wc_ref * flow)
        nu = n / math.sqrt(th) / self.nc_ref
        b = self.euler_slope
        lam = (1.0 + b) * nu * nu - b * om * nu
        d = om - nu
        loss = (1.0 - self.eta_ref) * (nu * nu + self.loss_curvature * d * d)
        dtau = self.dtau_ref * lam
        if dtau < -0.5:
            dtau = -0.5          # far off the characteristics (a trial point): temperatures stay
        ideal = lam - loss                              # positive, the balance rejects the point
        if eff != 1.0:
            ideal = ideal * eff if ideal > 0.0 else ideal / eff
        tau_i = 1.0 + self.dtau_ref * ideal
        if tau_i < 0.2:
            tau_i = 0.2
        return p_in * tau_i ** (1.0 / _gr(self.cp)), t_in * (1.0 + dtau), w * self.cp * t_in * dtau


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

    def flow_residual(self, w, t_in, p_in, p_out, p_ref, flow=1.0):
        q = w * math.sqrt(t_in) / (self.k_flow * flow)
        return (q * abs(q) + LAMINAR * p_ref * q - (p_in * p_in - p_out * p_out)) / (p_ref * p_ref)

    def work(self, w, n, t_in, p_in, p_out, eff=1.0):
        """(T out, power delivered Btu/s); eff: the turbine's health."""
        pr = p_out / p_in
        s = 1.0 - pr ** _gr(self.cp) if pr < 1.0 else 0.0
        u = n / math.sqrt(t_in) / self.nc_ref
        frac = self.eta_ref * (2.0 * u * math.sqrt(s * self.s_ref) - u * u * self.s_ref)
        if eff != 1.0:
            frac = frac * eff if frac > 0.0 else frac / eff
        return t_in * (1.0 - frac), w * self.cp * t_in * frac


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

    def flow_residual(self, w, t, p, pamb, area=1.0):
        q = w * math.sqrt(t) / (self.k_flow * area)
        p_unch = math.sqrt(pamb * pamb + q * abs(q) + LAMINAR * pamb * q) \
            if pamb * pamb + q * abs(q) + LAMINAR * pamb * q > 0.0 else 0.0
        p_need = max(p_unch, q / math.sqrt(1.0 - CHOKE_RATIO ** 2))
        return (p - p_need) / pamb

    def gross_thrust(self, w, t, p, pamb):
        return convergent_gross_thrust(w, t, p, self.gamma, pamb, self.thrust_coeff)


def _duct_k(w, t, p_in, p_out):
    return (1.0 - p_out / p_in) / (w * math.sqrt(t) / p_in) ** 2 if w > 0 else 0.0


def _duct(k, w, t, p_in):
    q = w * math.sqrt(t) / p_in
    f = k * q * abs(q)
    return p_in * (1.0 - (f if f < 0.5 else 0.5))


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
        return p3 ** 1.75 * math.exp(t3 / 300.0) / max(w36, 1e-6)

    def efficiency(self, p3, t3, w36):
        return 1.0 - (1.0 - self.eta_ref) ** (self.theta(p3, t3, w36) / self.theta_ref)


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

    @staticmethod
    def x_start():
        """No fixed starting point: the wrapper's similarity guess (fullrange)."""
        return None

    def gas_path(self, x, n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s, starter_btu_s,
                 eta_fixed=None):
        """Residuals and results at unknowns x (flows relative to the anchor, pressures over
        ambient) for speeds n1, n2 (rpm), fuel lbm/s, flame on or off, metal temperature tm.
        With tm None there is no heat soak; eta_fixed, when given, replaces the burner's
        loading-dependent combustion efficiency (the TF generator's similarity tables)."""
        p = self.p
        fl = inp.flight
        p2, t2, pamb = fl.p2_psia, fl.t2_degR, fl.pamb_psia
        hl = inp.health
        if p.inlet_recovery < 1.0:
            # the input P2 carries the running engine's inlet loss; below idle flow the loss
            # falls with the flow squared and vanishes at rest (P2 is then the free-stream total)
            w_rel = x[0] if 0.0 < x[0] < 1.0 else 0.0 if x[0] <= 0.0 else 1.0
            p2 = p2 / p.inlet_recovery * (1.0 - (1.0 - p.inlet_recovery) * w_rel * w_rel)
        if p.turbofan:
            w2 = x[0] * p.w2_ref
            w21 = x[1] * p.w21_ref
            w13 = w2 - w21
            p13, t13, pw_b = p.fan_bypass.evaluate(w2, n1, p2, t2, hl.fan_flow, hl.fan_eff)
            p21, t21, pw_h = p.fan_hub.evaluate(w2, n1, p2, t2, hl.fan_flow, hl.fan_eff)
            pw_fan = pw_b * w13 / w2 + pw_h * w21 / w2 if w2 != 0.0 else 0.0
            p24 = _duct(p.k_hub_duct, w21, t21, p21)
            p25, t25, pw_boost = p.booster.evaluate(w21, n1, p24, t21, hl.booster_flow,
                                                    hl.booster_eff)
            p26 = _duct(p.k_booster_duct, w21, t25, p25)
            p3, t3, pw_hpc = p.hpc.evaluate(w21, n2, p26, t25, hl.hpc_flow, hl.hpc_eff)
        else:
            w2 = w21 = x[0] * p.w2_ref
            w13 = p13 = t13 = pw_fan = pw_boost = 0.0
            p3, t3, pw_hpc = p.hpc.evaluate(w21, n2, p2, t2, hl.hpc_flow, hl.hpc_eff)
        w3 = w21
        bleed = inp.loads.bleed_frac * w3
        wc1 = p.cool1_frac * w3
        wc2 = p.cool2_frac * w3
        w36 = w3 - bleed - wc1 - wc2
        b = p.burner
        w4 = w36 + wf_lbm_s
        far = wf_lbm_s / w36 if w36 > 1e-9 else 0.0
        p3s = p3 if p3 > 1e-3 else 1e-3
        theta_rel = b.theta(p3s, t3, w36) / b.theta_ref
        eta_b = (b.efficiency(p3s, t3, w36) if eta_fixed is None else eta_fixed) \
            * hl.burner_eff if lit else 0.0
        burnt = wf_lbm_s if wf_lbm_s < FAR_STOICH * w36 else max(FAR_STOICH * w36, 0.0)
        t4a = t3 + (burnt * eta_b * b.heat_btu_lbm / (w4 * b.cp) if w4 > 1e-9 else 0.0)
        t_mean = 0.5 * (t3 + t4a)
        qpc = 0.0 if tm is None else b.soak_h_gain * w36 * (t_mean - tm)
        t4 = t4a - (qpc / (w4 * b.cp) if w4 > 1e-9 else 0.0)
        q3 = w36 * math.sqrt(t3) / p3s
        p4 = p3 * (1.0 - min(b.dp_k * q3 * abs(q3), 0.5))
        w41 = w4 + wc1
        cp_c = p.hpc.cp
        t41 = (w4 * b.cp * t4 + wc1 * cp_c * t3) / (w4 * b.cp + wc1 * cp_c) if w41 > 1e-9 else t3
        pref = pamb
        if p.turbofan:
            p45 = x[2] * pamb
            p5 = x[3] * pamb
        else:
            p45 = p5 = x[1] * pamb
        r_hpt = p.hpt.flow_residual(w41, t41, p4, p45, pref, hl.hpt_flow)
        t45p, pw_hpt = p.hpt.work(w41, n2, t41, p4, p45, hl.hpt_eff)
        w45 = w41 + wc2
        t45 = (w41 * p.hpt.cp * t45p + wc2 * cp_c * t3) / (w41 * p.hpt.cp + wc2 * cp_c) \
            if w45 > 1e-9 else t3
        if p.turbofan:
            p48 = _duct(p.k_interturbine_duct, w45, t45, p45)
            r_lpt = p.lpt.flow_residual(w45, t45, p48, p5, pref, hl.lpt_flow)
            t5, pw_lpt = p.lpt.work(w45, n1, t45, p48, p5, hl.lpt_eff)
        else:
            t5, pw_lpt = t45, 0.0
        p7 = _duct(p.k_exhaust_duct, w45, t5, p5)
        r_core = p.core_nozzle.flow_residual(w45, t5, p7, pamb, hl.core_nozzle_area)
        if p.turbofan:
            p17 = _duct(p.k_bypass_duct, w13, t13, p13)
            r_byp = p.bypass_nozzle.flow_residual(w13, t13, p17, pamb, hl.bypass_nozzle_area)
            res = (r_hpt, r_lpt, r_core, r_byp)
            fg_b = p.bypass_nozzle.gross_thrust(w13, t13, p17, pamb)
        else:
            res = (r_hpt, r_core)
            fg_b = 0.0
        fg_c = p.core_nozzle.gross_thrust(w45, t5, p7, pamb)
        ram = w2 * fl.v0_ft_s / G_LBM_FT_PER_LBF_S2
        a2, a3 = p.lp_load
        c2, c3 = p.hp_load
        q_lp, q_hp = p.lp_friction_lbf_ft, p.hp_friction_lbf_ft
        fa = inp.faults
        if fa is not NO_FAULTS:           # a seizing or distressed bearing's drag
            if p.turbofan:
                q_lp, q_hp = q_lp + fa.lp_drag_lbf_ft, q_hp + fa.hp_drag_lbf_ft
            else:
                q_hp = q_hp + fa.lp_drag_lbf_ft + fa.hp_drag_lbf_ft
        if p.turbofan:
            pw_lp = pw_lpt - pw_fan - pw_boost - n1 * n1 * (a2 + a3 * n1) \
                - self._friction(q_lp, n1)
        else:
            pw_lp = 0.0
        pw_hp = pw_hpt - pw_hpc - n2 * n2 * (c2 + c3 * n2) \
            - self._friction(q_hp, n2) - offtake_btu_s + starter_btu_s
        r = SubIdleResult(w2, w13, w21, p13, t13, p3, t3, w36, t4, p4, t41, p45, t45, p5, t5, p7,
                          w45, fg_c, fg_b, ram, pw_lp, pw_hp, pw_hpt, pw_lpt, pw_fan, pw_boost,
                          pw_hpc, qpc, far, theta_rel, eta_b)
        return res, r

    def _friction(self, q_lbf_ft: float, n_rpm: float) -> float:
        return q_lbf_ft * math.tanh(n_rpm / self.p.friction_speed_rpm) * n_rpm * RAD_S_PER_RPM \
            / J_FT_LBF_PER_BTU

    def solve(self, x0, n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s, starter_btu_s,
              iterations: int = 8, tol: float = 1e-9, eta_fixed=None):
        """Newton on the continuity residuals from x0. Returns (x, result, converged)."""
        x = list(x0)
        nx = self.n_x
        try:
            res, r = self.gas_path(x, n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s,
                                   starter_btu_s, eta_fixed)
        except (ValueError, ZeroDivisionError, OverflowError):
            return x, None, False
        err = max(abs(v) for v in res)
        for _ in range(iterations):
            if err < tol:
                return x, r, True
            jac = [[0.0] * nx for _ in range(nx)]
            for j in range(nx):
                xp = list(x)
                h = 1e-6 * max(abs(xp[j]), 0.05)
                xp[j] += h
                rp, _ = self.gas_path(xp, n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s,
                                      starter_btu_s, eta_fixed)
                for i in range(nx):
                    jac[i][j] = (rp[i] - res[i]) / h
            dx = _solve_linear(jac, [-v for v in res])
            if dx is None:
                break
            lam = 1.0
            for _ in range(12):                          # backtracking: never accept a worse point
                xt = [xi + lam * di for xi, di in zip(x, dx)]
                if self._admissible(xt):
                    try:
                        rt, r_t = self.gas_path(xt, n1, n2, wf_lbm_s, lit, tm, inp, offtake_btu_s,
                                                starter_btu_s, eta_fixed)
                        et = max(abs(v) for v in rt)
                        if et < err or et < tol:
                            x, res, r, err = xt, rt, r_t, et
                            break
                    except (ValueError, ZeroDivisionError, OverflowError):
                        pass
                lam *= 0.5
            else:
                break
        return x, r, err < 1e-6

    def _admissible(self, x) -> bool:
        """Pressures positive. (Flows may reverse a little at near-zero speed.)"""
        if self.p.turbofan:
            return x[2] > 0.0 and x[3] > 0.0
        return x[1] > 0.0

    def derivatives(self, r: SubIdleResult, n1, n2):
        """Spool accelerations (rpm/s): torque over inertia, the torque taken at no less than the
        floor speed so that it stays finite at rest."""
        p = self.p
        f = p.speed_floor_rpm
        n2dot = RPM_DOT_PER_BTU_S * r.pw_hp_net / (p.hp_inertia_slug_ft2 * max(n2, f))
        n1dot = RPM_DOT_PER_BTU_S * r.pw_lp_net / (p.lp_inertia_slug_ft2 * max(n1, f)) \
            if p.turbofan else n2dot
        return n1dot, n2dot


def _solve_linear(a, b):
    """Gaussian elimination with partial pivoting for the small balance systems."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        piv = max(range(c, n), key=lambda r: abs(m[r][c]))
        if abs(m[piv][c]) < 1e-300:
            return None
        m[c], m[piv] = m[piv], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            if f:
                for k in range(c, n + 1):
                    m[r][k] -= f * m[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (m[r][n] - sum(m[r][k] * x[k] for k in range(r + 1, n))) / m[r][r]
    return x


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

