"""The low-speed gas path (cycle/subidle.py) as kernels (plugin/jit.py): the characteristics, the
continuity residuals of one gas path evaluation and their Newton solution, over the parameters
packed once at load (pack_subidle).

A trial point where the arithmetic breaks down (a negative pressure under a root) gives
non-finite residuals, which the solution rejects as the interpreter's exceptions were rejected.
SubIdleModel (subidle.py) is the only caller.
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import kernel
from ..units import (G_LBM_FT_PER_LBF_S2, J_FT_LBF_PER_BTU, P_SL_PSIA, R_AIR_FT_LBF_PER_LBM_DEGR,
                     T_SL_DEGR)
from .nozzle import convergent_gross_thrust

R_BTU = R_AIR_FT_LBF_PER_LBM_DEGR / J_FT_LBF_PER_BTU
RAD_S_PER_RPM = 2.0 * math.pi / 60.0
CHOKE_RATIO = 1.0 / 1.85
FAR_STOICH = 0.0676
LAMINAR = 1e-3

# the packed parameters (pack_subidle)
S_TURBOFAN, S_INLET_RECOVERY, S_W2_REF, S_W21_REF = range(4)
S_FAN_BYPASS, S_FAN_HUB, S_BOOSTER, S_HPC = 4, 11, 18, 25    # compressors: 7 values each
S_HPT, S_LPT = 32, 37                                        # turbines: 5 each
S_CORE_NOZZLE, S_BYPASS_NOZZLE = 42, 45                      # nozzles: 3 each
(S_K_HUB, S_K_BOOSTER, S_K_INTERTURBINE, S_K_EXHAUST, S_K_BYPASS) = range(48, 53)
S_BURNER = 53                                                # 7 values
(S_COOL1, S_COOL2, S_LP_INERTIA, S_HP_INERTIA) = range(60, 64)
S_LP_LOAD, S_HP_LOAD = 64, 66                                # a2, a3 each
S_LP_FRICTION, S_HP_FRICTION, S_FRICTION_SPEED, S_SPEED_FLOOR = range(68, 72)
N_S = 72
COMPRESSOR = ("wc_ref", "nc_ref", "dtau_ref", "eta_ref", "euler_slope", "loss_curvature", "cp")
TURBINE = ("k_flow", "nc_ref", "s_ref", "eta_ref", "cp")
NOZZLE = ("k_flow", "thrust_coeff", "gamma")
BURNER = ("heat_btu_lbm", "eta_ref", "theta_ref", "dp_k", "cp", "soak_h_gain",
          "metal_capacity_btu_degR")

# the result vector (subidle.SubIdleResult's order)
N_R = 31
# the health vector (interfaces.Health's order)
(H_FAN_E, H_FAN_W, H_BST_E, H_BST_W, H_HPC_E, H_HPC_W, H_HPT_E, H_HPT_W, H_LPT_E, H_LPT_W,
 H_BURN_E, H_CORE_A, H_BYP_A) = range(13)


def pack_subidle(p) -> np.ndarray:
    """A SubIdleParams as the kernels read it (absent components: zeros)."""
    def of(obj, names):
        return [0.0] * len(names) if obj is None else [float(getattr(obj, k)) for k in names]
    a = [1.0 if p.turbofan else 0.0, p.inlet_recovery, p.w2_ref, p.w21_ref]
    for c in (p.fan_bypass, p.fan_hub, p.booster, p.hpc):
        a += of(c, COMPRESSOR)
    for t in (p.hpt, p.lpt):
        a += of(t, TURBINE)
    for z in (p.core_nozzle, p.bypass_nozzle):
        a += of(z, NOZZLE)
    a += [p.k_hub_duct, p.k_booster_duct, p.k_interturbine_duct, p.k_exhaust_duct,
          p.k_bypass_duct]
    a += of(p.burner, BURNER)
    a += [p.cool1_frac, p.cool2_frac, p.lp_inertia_slug_ft2, p.hp_inertia_slug_ft2]
    a += list(p.lp_load) + list(p.hp_load)
    a += [p.lp_friction_lbf_ft, p.hp_friction_lbf_ft, p.friction_speed_rpm, p.speed_floor_rpm]
    assert len(a) == N_S
    return np.array(a, dtype=np.float64)


@kernel
def compressor(S, o, w, n, p_in, t_in, flow, eff):
    """CompressorChar.evaluate of the compressor packed at S[o]: (P out, T out, power)."""
    wc_ref, nc_ref, dtau_ref, eta_ref = S[o], S[o + 1], S[o + 2], S[o + 3]
    b, kc, cp = S[o + 4], S[o + 5], S[o + 6]
    th = t_in / T_SL_DEGR
    om = w * math.sqrt(th) / (p_in / P_SL_PSIA) / (wc_ref * flow)
    nu = n / math.sqrt(th) / nc_ref
    lam = (1.0 + b) * nu * nu - b * om * nu
    d = om - nu
    loss = (1.0 - eta_ref) * (nu * nu + kc * d * d)
    dtau = dtau_ref * lam
    if dtau < -0.5:
        dtau = -0.5          # far off the characteristics (a trial point): temperatures stay
    ideal = lam - loss                              # positive, the balance rejects the point
    if eff != 1.0:
        ideal = ideal * eff if ideal > 0.0 else ideal / eff
    tau_i = 1.0 + dtau_ref * ideal
    if tau_i < 0.2:
        tau_i = 0.2
    return p_in * tau_i ** (1.0 / (R_BTU / cp)), t_in * (1.0 + dtau), w * cp * t_in * dtau


@kernel
def turbine_flow_residual(S, o, w, t_in, p_in, p_out, p_ref, flow):
    q = w * math.sqrt(t_in) / (S[o] * flow)
    return (q * abs(q) + LAMINAR * p_ref * q - (p_in * p_in - p_out * p_out)) / (p_ref * p_ref)


@kernel
def turbine_work(S, o, w, n, t_in, p_in, p_out, eff):
    """TurbineChar.work: (T out, power delivered Btu/s)."""
    nc_ref, s_ref, eta_ref, cp = S[o + 1], S[o + 2], S[o + 3], S[o + 4]
    pr = p_out / p_in
    s = 1.0 - pr ** (R_BTU / cp) if pr < 1.0 else 0.0
    u = n / math.sqrt(t_in) / nc_ref
    frac = eta_ref * (2.0 * u * math.sqrt(s * s_ref) - u * u * s_ref)
    if eff != 1.0:
        frac = frac * eff if frac > 0.0 else frac / eff
    return t_in * (1.0 - frac), w * cp * t_in * frac


@kernel
def nozzle_flow_residual(S, o, w, t, p, pamb, area):
    q = w * math.sqrt(t) / (S[o] * area)
    a = pamb * pamb + q * abs(q) + LAMINAR * pamb * q
    p_unch = math.sqrt(a) if a > 0.0 else 0.0
    p_need = max(p_unch, q / math.sqrt(1.0 - CHOKE_RATIO * CHOKE_RATIO))
    return (p - p_need) / pamb


@kernel
def duct(k, w, t, p_in):
    q = w * math.sqrt(t) / p_in
    f = k * q * abs(q)
    return p_in * (1.0 - (f if f < 0.5 else 0.5))


@kernel
def burner_theta(p3, t3, w36):
    return p3 ** 1.75 * math.exp(t3 / 300.0) / max(w36, 1e-6)


@kernel
def burner_efficiency(eta_ref, theta_ref, theta):
    """Combustion efficiency on the loading: 1 - (1 - eta_ref)^(theta / theta_ref)."""
    return 1.0 - (1.0 - eta_ref) ** (theta / theta_ref)


@kernel
def friction(S, q_lbf_ft, n_rpm):
    return q_lbf_ft * math.tanh(n_rpm / S[S_FRICTION_SPEED]) * n_rpm * RAD_S_PER_RPM \
        / J_FT_LBF_PER_BTU


@kernel
def gas_path(S, x, n1, n2, wf_lbm_s, lit, has_tm, tm, p2, t2, pamb, v0, bleed_frac, hl,
             lp_drag, hp_drag, offtake_btu_s, starter_btu_s, eta_fixed, res, r):
    """SubIdleModel.gas_path: the continuity residuals into res (2 for a turbojet, 4 for a
    turbofan) and the results into r (SubIdleResult's order). has_tm False: no heat soak;
    eta_fixed NaN: the burner's loading-dependent efficiency."""
    fan = S[S_TURBOFAN] != 0.0
    ir = S[S_INLET_RECOVERY]
    if ir < 1.0:
        # the input P2 carries the running engine's inlet loss; below idle flow the loss
        # falls with the flow squared and vanishes at rest (P2 is then the free-stream total)
        w_rel = x[0] if 0.0 < x[0] < 1.0 else 0.0 if x[0] <= 0.0 else 1.0
        p2 = p2 / ir * (1.0 - (1.0 - ir) * w_rel * w_rel)
    if fan:
        w2 = x[0] * S[S_W2_REF]
        w21 = x[1] * S[S_W21_REF]
        w13 = w2 - w21
        p13, t13, pw_b = compressor(S, S_FAN_BYPASS, w2, n1, p2, t2, hl[H_FAN_W], hl[H_FAN_E])
        p21, t21, pw_h = compressor(S, S_FAN_HUB, w2, n1, p2, t2, hl[H_FAN_W], hl[H_FAN_E])
        pw_fan = pw_b * w13 / w2 + pw_h * w21 / w2 if w2 != 0.0 else 0.0
        p24 = duct(S[S_K_HUB], w21, t21, p21)
        p25, t25, pw_boost = compressor(S, S_BOOSTER, w21, n1, p24, t21, hl[H_BST_W],
                                        hl[H_BST_E])
        p26 = duct(S[S_K_BOOSTER], w21, t25, p25)
        p3, t3, pw_hpc = compressor(S, S_HPC, w21, n2, p26, t25, hl[H_HPC_W], hl[H_HPC_E])
    else:
        w2 = w21 = x[0] * S[S_W2_REF]
        w13 = p13 = t13 = pw_fan = pw_boost = 0.0
        p3, t3, pw_hpc = compressor(S, S_HPC, w21, n2, p2, t2, hl[H_HPC_W], hl[H_HPC_E])
    w3 = w21
    wc1 = S[S_COOL1] * w3
    wc2 = S[S_COOL2] * w3
    w36 = w3 - bleed_frac * w3 - wc1 - wc2
    b = S_BURNER
    heat, eta_ref, theta_ref, dp_k, cp_b, soak = S[b], S[b + 1], S[b + 2], S[b + 3], S[b + 4], \
        S[b + 5]
    w4 = w36 + wf_lbm_s
    far = wf_lbm_s / w36 if w36 > 1e-9 else 0.0
    p3s = p3 if p3 > 1e-3 else 1e-3
    theta = burner_theta(p3s, t3, w36)
    theta_rel = theta / theta_ref
    if lit:
        eta = burner_efficiency(eta_ref, theta_ref, theta) if eta_fixed != eta_fixed \
            else eta_fixed
        eta_b = eta * hl[H_BURN_E]
    else:
        eta_b = 0.0
    burnt = wf_lbm_s if wf_lbm_s < FAR_STOICH * w36 else max(FAR_STOICH * w36, 0.0)
    t4a = t3 + (burnt * eta_b * heat / (w4 * cp_b) if w4 > 1e-9 else 0.0)
    t_mean = 0.5 * (t3 + t4a)
    qpc = soak * w36 * (t_mean - tm) if has_tm else 0.0
    t4 = t4a - (qpc / (w4 * cp_b) if w4 > 1e-9 else 0.0)
    q3 = w36 * math.sqrt(t3) / p3s
    p4 = p3 * (1.0 - min(dp_k * q3 * abs(q3), 0.5))
    w41 = w4 + wc1
    cp_c = S[S_HPC + 6]
    t41 = (w4 * cp_b * t4 + wc1 * cp_c * t3) / (w4 * cp_b + wc1 * cp_c) if w41 > 1e-9 else t3
    if fan:
        p45 = x[2] * pamb
        p5 = x[3] * pamb
    else:
        p45 = p5 = x[1] * pamb
    r_hpt = turbine_flow_residual(S, S_HPT, w41, t41, p4, p45, pamb, hl[H_HPT_W])
    t45p, pw_hpt = turbine_work(S, S_HPT, w41, n2, t41, p4, p45, hl[H_HPT_E])
    w45 = w41 + wc2
    cp_h = S[S_HPT + 4]
    t45 = (w41 * cp_h * t45p + wc2 * cp_c * t3) / (w41 * cp_h + wc2 * cp_c) if w45 > 1e-9 else t3
    if fan:
        p48 = duct(S[S_K_INTERTURBINE], w45, t45, p45)
        r_lpt = turbine_flow_residual(S, S_LPT, w45, t45, p48, p5, pamb, hl[H_LPT_W])
        t5, pw_lpt = turbine_work(S, S_LPT, w45, n1, t45, p48, p5, hl[H_LPT_E])
    else:
        r_lpt = 0.0
        t5, pw_lpt = t45, 0.0
    p7 = duct(S[S_K_EXHAUST], w45, t5, p5)
    r_core = nozzle_flow_residual(S, S_CORE_NOZZLE, w45, t5, p7, pamb, hl[H_CORE_A])
    if fan:
        p17 = duct(S[S_K_BYPASS], w13, t13, p13)
        res[0], res[1] = r_hpt, r_lpt
        res[2] = r_core
        res[3] = nozzle_flow_residual(S, S_BYPASS_NOZZLE, w13, t13, p17, pamb, hl[H_BYP_A])
        z = S_BYPASS_NOZZLE
        fg_b = convergent_gross_thrust(w13, t13, p17, S[z + 2], pamb, S[z + 1])
    else:
        res[0], res[1] = r_hpt, r_core
        fg_b = 0.0
    z = S_CORE_NOZZLE
    fg_c = convergent_gross_thrust(w45, t5, p7, S[z + 2], pamb, S[z + 1])
    ram = w2 * v0 / G_LBM_FT_PER_LBF_S2
    a2, a3 = S[S_LP_LOAD], S[S_LP_LOAD + 1]
    c2, c3 = S[S_HP_LOAD], S[S_HP_LOAD + 1]
    # a seizing or distressed bearing's drag (a single spool takes both)
    if fan:
        q_lp, q_hp = S[S_LP_FRICTION] + lp_drag, S[S_HP_FRICTION] + hp_drag
        pw_lp = pw_lpt - pw_fan - pw_boost - n1 * n1 * (a2 + a3 * n1) - friction(S, q_lp, n1)
    else:
        q_hp = S[S_HP_FRICTION] + lp_drag + hp_drag
        pw_lp = 0.0
    pw_hp = pw_hpt - pw_hpc - n2 * n2 * (c2 + c3 * n2) - friction(S, q_hp, n2) \
        - offtake_btu_s + starter_btu_s
    vals = (w2, w13, w21, p13, t13, p3, t3, w36, t4, p4, t41, p45, t45, p5, t5, p7, w45, fg_c,
            fg_b, ram, pw_lp, pw_hp, pw_hpt, pw_lpt, pw_fan, pw_boost, pw_hpc, qpc, far,
            theta_rel, eta_b)
    for k in range(N_R):
        r[k] = vals[k]


@kernel
def worst(res, n):
    """The largest residual's magnitude; inf where one is not finite (a rejected point)."""
    e = 0.0
    for i in range(n):
        if not math.isfinite(res[i]):
            return math.inf
        a = abs(res[i])
        if a > e:
            e = a
    return e


@kernel
def solve_linear(a, b, x):
    """x with a x = b by Gaussian elimination with partial pivoting (a and b are changed);
    False where a is singular."""
    n = b.shape[0]
    for c in range(n):
        piv = c
        for q in range(c + 1, n):
            if abs(a[q, c]) > abs(a[piv, c]):
                piv = q
        if abs(a[piv, c]) < 1e-300:
            return False
        if piv != c:
            for k in range(n):
                a[c, k], a[piv, k] = a[piv, k], a[c, k]
            b[c], b[piv] = b[piv], b[c]
        for q in range(c + 1, n):
            f = a[q, c] / a[c, c]
            if f != 0.0:
                for k in range(c, n):
                    a[q, k] -= f * a[c, k]
                b[q] -= f * b[c]
    for q in range(n - 1, -1, -1):
        t = 0.0
        for k in range(q + 1, n):
            t += a[q, k] * x[k]
        x[q] = (b[q] - t) / a[q, q]
    return True


@kernel
def admissible(S, x):
    """Pressures positive. (Flows may reverse a little at near-zero speed.)"""
    if S[S_TURBOFAN] != 0.0:
        return x[2] > 0.0 and x[3] > 0.0
    return x[1] > 0.0


@kernel
def solve(S, x, n1, n2, wf_lbm_s, lit, has_tm, tm, p2, t2, pamb, v0, bleed_frac, hl, lp_drag,
          hp_drag, offtake_btu_s, starter_btu_s, eta_fixed, iterations, tol, r):
    """SubIdleModel.solve: Newton on the continuity residuals from x (changed in place), each
    step backtracked so that no worse point is accepted. The results of the last accepted point
    in r. Returns (converged, evaluated): evaluated False where even the first point was off
    every map (r then holds nothing)."""
    nx = 4 if S[S_TURBOFAN] != 0.0 else 2
    res = np.empty(4)
    rp = np.empty(4)
    rt = np.empty(4)
    r_t = np.empty(N_R)
    r_p = np.empty(N_R)
    xp = np.empty(nx)
    xt = np.empty(nx)
    jac = np.empty((nx, nx))
    rhs = np.empty(nx)
    dx = np.empty(nx)
    gas_path(S, x, n1, n2, wf_lbm_s, lit, has_tm, tm, p2, t2, pamb, v0, bleed_frac, hl,
             lp_drag, hp_drag, offtake_btu_s, starter_btu_s, eta_fixed, res, r)
    err = worst(res, nx)
    if not err < math.inf:
        return False, False
    for _ in range(iterations):
        if err < tol:
            return True, True
        for j in range(nx):
            for i in range(nx):
                xp[i] = x[i]
            h = 1e-6 * max(abs(xp[j]), 0.05)
            xp[j] += h
            gas_path(S, xp, n1, n2, wf_lbm_s, lit, has_tm, tm, p2, t2, pamb, v0, bleed_frac, hl,
                     lp_drag, hp_drag, offtake_btu_s, starter_btu_s, eta_fixed, rp, r_p)
            for i in range(nx):
                jac[i, j] = (rp[i] - res[i]) / h
        for i in range(nx):
            rhs[i] = -res[i]
        if not solve_linear(jac, rhs, dx):
            break
        lam = 1.0
        accepted = False
        for _ in range(12):                          # backtracking: never accept a worse point
            for i in range(nx):
                xt[i] = x[i] + lam * dx[i]
            if admissible(S, xt):
                gas_path(S, xt, n1, n2, wf_lbm_s, lit, has_tm, tm, p2, t2, pamb, v0, bleed_frac,
                         hl, lp_drag, hp_drag, offtake_btu_s, starter_btu_s, eta_fixed, rt, r_t)
                et = worst(rt, nx)
                if et < err or et < tol:
                    for i in range(nx):
                        x[i] = xt[i]
                        res[i] = rt[i]
                    for i in range(N_R):
                        r[i] = r_t[i]
                    err = et
                    accepted = True
                    break
            lam *= 0.5
        if not accepted:
            break
    return err < 1e-6, True
