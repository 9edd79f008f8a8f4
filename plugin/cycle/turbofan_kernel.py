"""The turbofan's hot path as kernels (plugin/jit.py): the cycle evaluation and the fixed balance
passes with their Broyden updates, over one packed parameter array per engine.

`pack_turbofan` lays out the engine's parameters once at load: the scalars below, then the
packed gas model, the five component maps (compressor.pack_compressor, turbine.pack_turbine,
scaled by maps.ScaledCompressor/ScaledTurbine) and the low-speed map corrections, each found by
its offset. `cycle` writes every station value into a flat vector (the V_* positions) and
returns the carried quantities; the off-map condition is a flag, a trial point where the
arithmetic breaks down (a negative pressure ratio, an empty stream) leaves non-finite errors,
which the callers test. TurbofanEngine (turbofan.py) is the only caller of these kernels.
"""

from __future__ import annotations

import math

import numpy as np

from ..control.fadec import C_SAMPLE, control_step
from ..jit import kernel
from ..units import (BTU_S_PER_HP, G_LBM_FT_PER_LBF_S2, J_FT_LBF_PER_BTU, P_SL_PSIA,
                     RPM_DOT_PER_BTU_S, S_PER_H, T_SL_DEGR)
from .maps import compressor_evaluate, turbine_evaluate
from .nozzle import convergent_flow, convergent_gross_thrust
from .thermo import compress_k, expand_ideal_k
from .gas import STATION_EXIT, STATION_INLET, gamma_of_h, h_air, t_products

N_BAL = 6
MIN_SPEED_RPM = 1.0         # a spool dragged to a stop is held here (the wrapper hands it down)
BTU_S_PER_LBF_FT_RPM = 2.0 * math.pi / 60.0 / J_FT_LBF_PER_BTU   # torque x speed -> power
MAX_DUCT_LOSS = 0.3

# Powers with the exponents 0.5 and 2 are written as math.sqrt and a product: the compiler
# turns them into those, the interpreter's libm pow can differ by an ulp, and compiled and
# interpreted runs are to be identical (tests/test_kernels.py).

# ------------------------------------------------------------------ the packed parameters
SCALARS = ("fan_core_pr_ratio", "reynolds_p_gain", "reynolds_t2_gain", "n1_design_rpm",
           "n2_design_rpm", "t21_design_degR", "t25_design_degR", "w21_design", "w13_design",
           "ff_hpt_design", "ff_lpt_design", "w45_design", "hpt_cooling_frac",
           "lpt_cooling_frac", "fuel_lhv_btu_lbm", "combustion_eff", "soak_h_gain",
           "core_area_in2", "bypass_area_in2", "core_thrust_coeff", "bypass_thrust_coeff",
           "lp_inertia_slug_ft2", "hp_inertia_slug_ft2", "lp_parasitic_btu_s",
           "hp_parasitic_btu_s", "fan_hub_duct_dp", "booster_duct_dp", "burner_dp",
           "hpt_lpt_duct_dp", "core_exhaust_dp", "bypass_duct_dp", "broyden_damping",
           "soak_metal_capacity_btu_degR", "refresh_residual")
(P_FAN_CORE_PR, P_RE_P_GAIN, P_RE_T2_GAIN, P_N1D, P_N2D, P_T21D, P_T25D, P_W21D, P_W13D,
 P_FF_HPTD, P_FF_LPTD, P_W45D, P_COOL1, P_COOL2, P_LHV, P_ETA_B, P_SOAK_H, P_CORE_AREA,
 P_BYP_AREA, P_CORE_CF, P_BYP_CF, P_LP_INERTIA, P_HP_INERTIA, P_LP_PARASITIC, P_HP_PARASITIC,
 P_DP_HUB, P_DP_BOOSTER, P_DP_BURNER, P_DP_HPT_LPT, P_DP_EXHAUST, P_DP_BYPASS,
 P_DAMPING, P_METAL_CAPACITY, P_REFRESH) = range(34)
P_HAS_Q = 34                 # 1: duct losses scale with corrected flow squared (duct_q_design)
P_Q = 35                     # the six design corrected flows
P_STEP_LIMITS = 41           # six
P_FLOORS = 47                # bypass ratio, turbine pressure ratio
P_PASSES = 49                # balance passes per step
P_OFFSETS = 50               # where each packed part starts: gas, fan, booster, hpc, hpt, lpt,
N_PARTS = 7                  # low-speed corrections, and the end
P_HEAD = P_OFFSETS + N_PARTS + 1
LSM_ORDER = ("fan", "booster", "hpc", "hpt", "lpt")

# ------------------------------------------------------------------ the station vector
STATIONS = ("e_boost", "e_hpc", "e_hpt", "e_lpt", "e_core", "e_byp",
            "n1dot", "n2dot", "qpc", "t_mean", "off_map", "residual_max", "n1_rel", "n2_rel",
            "w2", "w13", "w21", "bpr", "pr_f", "eff_f", "h2", "t13", "h13", "dh_fan", "pr_21",
            "t21", "h21", "dh_hub", "p13", "p21", "p24", "pw_fan", "pr_b", "t25", "h25", "dh_b",
            "pw_boost", "p25", "p26", "pr_c", "t3", "h3", "dh_c", "p3", "pw_hpc", "bleed", "wc1",
            "wc2", "w31", "wf", "w4", "far4", "h4", "t4", "p4", "w41", "h41", "far41", "t41",
            "eff_h", "dh_h", "pw_hpt", "w45", "h45", "far45", "t45", "p45", "p48", "eff_l",
            "dh_l", "pw_lpt", "h5", "t5", "p5", "p7", "g7", "w7", "p17", "g17", "w17", "f_core",
            "f_byp", "ram_drag", "par_lp", "par_hp", "offtake", "energy_error", "pr_h", "pr_l",
            "n1", "n2", "wf_pph", "opr", "thrust")
(V_E_BOOST, V_E_HPC, V_E_HPT, V_E_LPT, V_E_CORE, V_E_BYP, V_N1DOT, V_N2DOT, V_QPC, V_T_MEAN,
 V_OFF_MAP, V_RESIDUAL, V_N1_REL, V_N2_REL, V_W2, V_W13, V_W21, V_BPR, V_PR_F, V_EFF_F, V_H2,
 V_T13, V_H13, V_DH_FAN, V_PR_21, V_T21, V_H21, V_DH_HUB, V_P13, V_P21, V_P24, V_PW_FAN, V_PR_B,
 V_T25, V_H25, V_DH_B, V_PW_BOOST, V_P25, V_P26, V_PR_C, V_T3, V_H3, V_DH_C, V_P3, V_PW_HPC,
 V_BLEED, V_WC1, V_WC2, V_W31, V_WF, V_W4, V_FAR4, V_H4, V_T4, V_P4, V_W41, V_H41, V_FAR41,
 V_T41, V_EFF_H, V_DH_H, V_PW_HPT, V_W45, V_H45, V_FAR45, V_T45, V_P45, V_P48, V_EFF_L, V_DH_L,
 V_PW_LPT, V_H5, V_T5, V_P5, V_P7, V_G7, V_W7, V_P17, V_G17, V_W17, V_F_CORE, V_F_BYP,
 V_RAM_DRAG, V_PAR_LP, V_PAR_HP, V_OFFTAKE, V_ENERGY, V_PR_H, V_PR_L, V_N1, V_N2, V_WF_PPH,
 V_OPR, V_THRUST) = range(94)
N_STATIONS = len(STATIONS)
assert N_STATIONS == 94

# the health vector (interfaces.Health's order) and the inputs vector
(H_FAN_E, H_FAN_W, H_BST_E, H_BST_W, H_HPC_E, H_HPC_W, H_HPT_E, H_HPT_W, H_LPT_E, H_LPT_W,
 H_BURN_E, H_CORE_A, H_BYP_A) = range(13)
(I_P2, I_T2, I_PAMB, I_V0, I_BLEED, I_OFFTAKE, I_LP_DRAG, I_HP_DRAG) = range(8)
N_INPUTS = 8


def pack_turbofan(p) -> np.ndarray:
    """One engine's parameters (turbofan.TurbofanParams) as the kernels read them."""
    head = [float(getattr(p, k)) for k in SCALARS]
    qd = p.duct_q_design
    head += [1.0 if qd else 0.0] + (list(qd) if qd else [1.0] * 6)
    head += list(p.step_limits) + list(p.independent_floors) + [float(p.balance_passes)]
    parts = [p.gas.packed, p.fan.packed, p.booster.packed, p.hpc.packed, p.hpt.packed,
             p.lpt.packed, _pack_low_speed_maps(p.low_speed_maps)]
    offsets, at = [], P_HEAD
    for a in parts:
        offsets.append(float(at))
        at += len(a)
    head += offsets + [float(at)]
    assert len(head) == P_HEAD
    return np.concatenate([np.array(head)] + parts)


def _pack_low_speed_maps(lsm) -> np.ndarray:
    """Per component: the number of knots (0: no correction), then speeds, flows, efficiencies."""
    out = []
    for name in LSM_ORDER:
        c = getattr(lsm, name) if lsm is not None else None
        if c is None or (len(c.speed_pct) == 1 and c.flow == (1.0,) and c.eff == (1.0,)):
            out.append(0.0)
            continue
        out += [float(len(c.speed_pct))] + list(c.speed_pct) + list(c.flow) + list(c.eff)
    return np.array(out, dtype=np.float64)


@kernel
def part(P, k):
    """The k-th packed part of P (0 gas, 1 fan, 2 booster, 3 hpc, 4 hpt, 5 lpt, 6 low-speed)."""
    return P[int(P[P_OFFSETS + k]):int(P[P_OFFSETS + k + 1])]


@kernel
def speed_correction(c, k, n_pct):
    """turbofan.SpeedCorrection.at for the k-th component of the packed low-speed corrections c:
    (flow, efficiency) multipliers, a smooth step between the knots."""
    o = 0
    for _ in range(k):
        o += 1 + 3 * int(c[o])
    n = int(c[o])
    if n == 0:
        return 1.0, 1.0
    xs = o + 1
    fl = xs + n
    ef = fl + n
    if n_pct >= c[xs + n - 1]:
        return 1.0, 1.0
    if n_pct <= c[xs]:
        return c[fl], c[ef]
    i = 0
    while c[xs + i + 1] < n_pct:
        i += 1
    f = (n_pct - c[xs + i]) / (c[xs + i + 1] - c[xs + i])
    f = f * f * (3.0 - 2.0 * f)
    return (c[fl + i] + f * (c[fl + i + 1] - c[fl + i]),
            c[ef + i] + f * (c[ef + i + 1] - c[ef + i]))


@kernel
def duct_loss(P, k, dp_design, w, t, p_in):
    """A duct's pressure loss dP/P: its design value, or, with corrected-flow scaling, the design
    value times the corrected flow ratio squared, at most MAX_DUCT_LOSS."""
    if P[P_HAS_Q] == 0.0:
        return dp_design
    r = w * math.sqrt(t) / (p_in * P[P_Q + k])
    f = dp_design * r * r
    return f if f < MAX_DUCT_LOSS else MAX_DUCT_LOSS


@kernel
def cycle(P, x, n1, n2, wf_pph, tm, hl_h, hl_l, idx_h, idx_l, inp, hl, steady, v):
    """The cycle at balance independents x (fan, booster and HPC operating-line parameters,
    bypass ratio, HPT and LPT pressure ratios), speeds, fuel flow and the lagged quantities, at
    the inputs inp (I_*) with the component health hl (H_*): writes every station into v (V_*)
    and returns (hl_hpt, hl_lpt, idx_hpt, idx_lpt) for the next pass. steady: heat soak off
    (metal at the mean gas temperature), turbine curves bisected, not stepped."""
    gas = part(P, 0)
    gh_f, bpr, gh_b, gh_c, pr_h, pr_l = x[0], x[1], x[2], x[3], x[4], x[5]
    p2, t2, pamb = inp[I_P2], inp[I_T2], inp[I_PAMB]
    fan_e, fan_w, bst_e, bst_w = hl[H_FAN_E], hl[H_FAN_W], hl[H_BST_E], hl[H_BST_W]
    hpc_e, hpc_w, hpt_e, hpt_w = hl[H_HPC_E], hl[H_HPC_W], hl[H_HPT_E], hl[H_HPT_W]
    lpt_e, lpt_w = hl[H_LPT_E], hl[H_LPT_W]
    burn_e, core_a, byp_a = hl[H_BURN_E], hl[H_CORE_A], hl[H_BYP_A]
    # fan
    th2 = t2 / T_SL_DEGR
    rni = p2 * (t2 + P[P_RE_P_GAIN]) / (P[P_RE_T2_GAIN] * t2 * t2)
    n1_rel = 100.0 * n1 / P[P_N1D]
    lsm = part(P, 6)
    sq = math.sqrt(th2)
    n1c, n2c = n1_rel / sq, 100.0 * n2 / P[P_N2D] / sq
    w, e = speed_correction(lsm, 0, n1c)
    fan_w, fan_e = fan_w * w, fan_e * e
    w, e = speed_correction(lsm, 1, n1c)
    bst_w, bst_e = bst_w * w, bst_e * e
    w, e = speed_correction(lsm, 2, n2c)
    hpc_w, hpc_e = hpc_w * w, hpc_e * e
    w, e = speed_correction(lsm, 3, n2c)
    hpt_w, hpt_e = hpt_w * w, hpt_e * e
    w, e = speed_correction(lsm, 4, n1c)
    lpt_w, lpt_e = lpt_w * w, lpt_e * e
    pr_f, wc_f, eff_f = compressor_evaluate(part(P, 1), gh_f, n1_rel / math.sqrt(th2), 0.0, rni)
    wc_f *= fan_w
    eff_f *= fan_e
    w2 = wc_f * (p2 / P_SL_PSIA) / math.sqrt(th2)
    w13 = w2 * bpr / (1.0 + bpr)
    w21 = w2 - w13
    h2 = h_air(gas, t2)
    t13, h13, dh_fan = compress_k(gas, t2, h2, pr_f, eff_f)
    pr_21 = 1.0 + (pr_f - 1.0) * P[P_FAN_CORE_PR]
    t21, h21, dh_hub = compress_k(gas, t2, h2, pr_21, eff_f)
    p13 = p2 * pr_f
    p21 = p2 * pr_21
    p24 = p21 * (1.0 - duct_loss(P, 0, P[P_DP_HUB], w21, t21, p21))
    pw_fan = w13 * dh_fan + w21 * dh_hub
    # booster
    nb = n1_rel * math.sqrt(P[P_T21D] / t21)
    rni = p24 * (t21 + P[P_RE_P_GAIN]) / (P[P_RE_T2_GAIN] * t21 * t21)
    pr_b, wc_b, eff_b = compressor_evaluate(part(P, 2), gh_b, nb, 0.0, rni)
    wc_b *= bst_w
    eff_b *= bst_e
    e_boost = (wc_b * (p24 / P_SL_PSIA) / math.sqrt(t21 / T_SL_DEGR) - w21) / P[P_W21D]
    t25, h25, dh_b = compress_k(gas, t21, h21, pr_b, eff_b)
    pw_boost = w21 * dh_b
    p25 = p24 * pr_b
    p26 = p25 * (1.0 - duct_loss(P, 1, P[P_DP_BOOSTER], w21, t25, p25))
    # HPC (stators on their nominal schedule)
    n2_rel = 100.0 * n2 / P[P_N2D]
    nc = n2_rel * math.sqrt(P[P_T25D] / t25)
    rni = p26 * (t25 + P[P_RE_P_GAIN]) / (P[P_RE_T2_GAIN] * t25 * t25)
    pr_c, wc_c, eff_c = compressor_evaluate(part(P, 3), gh_c, nc, 0.0, rni)
    wc_c *= hpc_w
    eff_c *= hpc_e
    e_hpc = (wc_c * (p26 / P_SL_PSIA) / math.sqrt(t25 / T_SL_DEGR) - w21) / P[P_W21D]
    t3, h3, dh_c = compress_k(gas, t25, h25, pr_c, eff_c)
    p3 = p26 * pr_c
    pw_hpc = w21 * dh_c
    # air system and burner with heat soak (Eq. 3)
    w3 = w21
    bleed = inp[I_BLEED] * w3
    wc1 = P[P_COOL1] * w3
    wc2 = P[P_COOL2] * w3
    w31 = w3 - bleed - wc1 - wc2
    wf = wf_pph / S_PER_H
    w4 = w31 + wf
    far4 = wf / w31
    eta_b = P[P_ETA_B] * burn_e
    h4a = (w31 * h3 + wf * eta_b * P[P_LHV]) / w4
    t4a = t_products(gas, h4a, far4, STATION_INLET)
    t_mean = 0.5 * (t3 + t4a)
    qpc = 0.0 if steady else P[P_SOAK_H] * w31 * (t_mean - tm)
    h4 = h4a - qpc / w4
    t4 = t4a if steady else t_products(gas, h4, far4, STATION_INLET)
    p4 = p3 * (1.0 - duct_loss(P, 2, P[P_DP_BURNER], w31, t3, p3))
    # HPT
    w41 = w4 + wc1
    h41 = (w4 * h4 + wc1 * h3) / w41
    far41 = wf / (w41 - wf)
    t41 = t_products(gas, h41, far41, STATION_INLET)
    ff_h, eff_h, hl_h_new, idx_h, om_h = turbine_evaluate(part(P, 4), pr_h, n2, t41, hl_h, idx_h,
                                                          steady)
    ff_h *= hpt_w
    eff_h *= hpt_e
    e_hpt = (ff_h - w41 * math.sqrt(t41) / p4) / P[P_FF_HPTD]
    dh_h = eff_h * expand_ideal_k(gas, h41, t41, far41, pr_h)
    pw_hpt = w41 * dh_h
    # LPT cooling mixes at LPT inlet: EGT station
    w45 = w41 + wc2
    h45 = (w41 * (h41 - dh_h) + wc2 * h3) / w45
    far45 = wf / (w45 - wf)
    t45 = t_products(gas, h45, far45, STATION_EXIT)
    p45 = p4 / pr_h
    p48 = p45 * (1.0 - duct_loss(P, 3, P[P_DP_HPT_LPT], w45, t45, p45))
    ff_l, eff_l, hl_l_new, idx_l, om_l = turbine_evaluate(part(P, 5), pr_l, n1, t45, hl_l, idx_l,
                                                          steady)
    ff_l *= lpt_w
    eff_l *= lpt_e
    e_lpt = (ff_l - w45 * math.sqrt(t45) / p48) / P[P_FF_LPTD]
    dh_l = eff_l * expand_ideal_k(gas, h45, t45, far45, pr_l)
    pw_lpt = w45 * dh_l
    h5 = h45 - dh_l
    t5 = t_products(gas, h5, far45, STATION_EXIT)
    p5 = p48 / pr_l
    # nozzles
    p7 = p5 * (1.0 - duct_loss(P, 4, P[P_DP_EXHAUST], w45, t5, p5))
    g7 = gamma_of_h(gas, h5)
    w7 = P[P_CORE_AREA] * core_a * convergent_flow(p7, t5, 1.0, pamb, g7)
    e_core = (w7 - w45) / P[P_W45D]
    p17 = p13 * (1.0 - duct_loss(P, 5, P[P_DP_BYPASS], w13, t13, p13))
    g17 = gamma_of_h(gas, h13)
    w17 = P[P_BYP_AREA] * byp_a * convergent_flow(p17, t13, 1.0, pamb, g17)
    e_byp = (w17 - w13) / P[P_W13D]
    # thrust: gross of each stream less its own ram drag
    v0 = inp[I_V0]
    fg_core = convergent_gross_thrust(w45, t5, p7, g7, pamb, P[P_CORE_CF])
    fg_byp = convergent_gross_thrust(w13, t13, p17, g17, pamb, P[P_BYP_CF])
    f_core = fg_core - w21 * v0 / G_LBM_FT_PER_LBF_S2
    f_byp = fg_byp - w13 * v0 / G_LBM_FT_PER_LBF_S2
    # shafts (Eq. 2), with a malfunction's drag torque on either
    r1, r2 = n1 / P[P_N1D], n2 / P[P_N2D]
    par_lp = P[P_LP_PARASITIC] * (r1 * r1)
    par_hp = P[P_HP_PARASITIC] * (r2 * r2)
    par_lp += inp[I_LP_DRAG] * n1 * BTU_S_PER_LBF_FT_RPM
    par_hp += inp[I_HP_DRAG] * n2 * BTU_S_PER_LBF_FT_RPM
    offtake = inp[I_OFFTAKE] * BTU_S_PER_HP
    n1dot = RPM_DOT_PER_BTU_S * (pw_lpt - pw_fan - pw_boost - par_lp) / (P[P_LP_INERTIA] * n1)
    n2dot = RPM_DOT_PER_BTU_S * (pw_hpt - pw_hpc - offtake - par_hp) / (P[P_HP_INERTIA] * n2)
    # energy audit of the whole evaluation: what enters (air enthalpy, fuel heat released)
    # against what leaves (exhaust and bleed enthalpy, heat to metal, shaft losses and
    # offtake) and what the spools store (their power imbalance)
    e_in = w2 * h2 + wf * eta_b * P[P_LHV]
    e_out = (w45 * h5 + w13 * h13 + bleed * h3 + qpc + par_lp + par_hp + offtake
             + (pw_lpt - pw_fan - pw_boost - par_lp) + (pw_hpt - pw_hpc - offtake - par_hp))
    energy_error = (e_in - e_out) / (wf * eta_b * P[P_LHV])
    v[V_E_BOOST], v[V_E_HPC], v[V_E_HPT] = e_boost, e_hpc, e_hpt
    v[V_E_LPT], v[V_E_CORE], v[V_E_BYP] = e_lpt, e_core, e_byp
    r = 0.0
    for k in range(N_BAL):
        a = abs(v[k])
        if a > r or a != a:
            r = a
    v[V_N1DOT], v[V_N2DOT], v[V_QPC], v[V_T_MEAN] = n1dot, n2dot, qpc, t_mean
    v[V_OFF_MAP] = 1.0 if (om_h or om_l) else 0.0
    v[V_RESIDUAL], v[V_N1_REL], v[V_N2_REL] = r, n1_rel, n2_rel
    v[V_W2], v[V_W13], v[V_W21], v[V_BPR], v[V_PR_F], v[V_EFF_F] = w2, w13, w21, bpr, pr_f, eff_f
    v[V_H2], v[V_T13], v[V_H13], v[V_DH_FAN], v[V_PR_21] = h2, t13, h13, dh_fan, pr_21
    v[V_T21], v[V_H21], v[V_DH_HUB], v[V_P13], v[V_P21], v[V_P24] = t21, h21, dh_hub, p13, p21, p24
    v[V_PW_FAN], v[V_PR_B], v[V_T25], v[V_H25], v[V_DH_B] = pw_fan, pr_b, t25, h25, dh_b
    v[V_PW_BOOST], v[V_P25], v[V_P26], v[V_PR_C], v[V_T3] = pw_boost, p25, p26, pr_c, t3
    v[V_H3], v[V_DH_C], v[V_P3], v[V_PW_HPC], v[V_BLEED] = h3, dh_c, p3, pw_hpc, bleed
    v[V_WC1], v[V_WC2], v[V_W31], v[V_WF], v[V_W4], v[V_FAR4] = wc1, wc2, w31, wf, w4, far4
    v[V_H4], v[V_T4], v[V_P4], v[V_W41], v[V_H41], v[V_FAR41] = h4, t4, p4, w41, h41, far41
    v[V_T41], v[V_EFF_H], v[V_DH_H], v[V_PW_HPT], v[V_W45] = t41, eff_h, dh_h, pw_hpt, w45
    v[V_H45], v[V_FAR45], v[V_T45], v[V_P45], v[V_P48] = h45, far45, t45, p45, p48
    v[V_EFF_L], v[V_DH_L], v[V_PW_LPT], v[V_H5], v[V_T5], v[V_P5] = eff_l, dh_l, pw_lpt, h5, t5, p5
    v[V_P7], v[V_G7], v[V_W7], v[V_P17], v[V_G17], v[V_W17] = p7, g7, w7, p17, g17, w17
    v[V_F_CORE], v[V_F_BYP], v[V_RAM_DRAG] = f_core, f_byp, w2 * v0 / G_LBM_FT_PER_LBF_S2
    v[V_PAR_LP], v[V_PAR_HP], v[V_OFFTAKE], v[V_ENERGY] = par_lp, par_hp, offtake, energy_error
    v[V_PR_H], v[V_PR_L] = pr_h, pr_l
    v[V_N1], v[V_N2], v[V_WF_PPH], v[V_OPR], v[V_THRUST] = n1, n2, wf_pph, p3 / p2, f_core + f_byp
    return hl_h_new, hl_l_new, idx_h, idx_l


@kernel
def limited(P, x, dx, out):
    """out = x - dx with the step scaled so that no independent moves more than its limit, the
    bypass ratio and the turbine pressure ratios kept above their floors."""
    scale = 1.0
    for k in range(N_BAL):
        lim = P[P_STEP_LIMITS + k]
        if abs(dx[k]) * scale > lim:
            scale = lim / abs(dx[k])
    for k in range(N_BAL):
        out[k] = x[k] - scale * dx[k]
    out[1] = max(out[1], P[P_FLOORS])
    out[4] = max(out[4], P[P_FLOORS + 1])
    out[5] = max(out[5], P[P_FLOORS + 1])


@kernel
def finite_errors(v):
    for k in range(N_BAL):
        if not math.isfinite(v[k]):
            return False
    return True


@kernel
def jacobian(P, x, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, hl, steady, jac, v):
    """Forward differences of the six errors at x into jac; the base point's stations in v.
    Returns the base point's carried quantities and whether every error was finite."""
    r = cycle(P, x, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, hl, steady, v)
    ok = finite_errors(v)
    vp = np.empty(N_STATIONS)
    xp = np.empty(N_BAL)
    for j in range(N_BAL):
        for k in range(N_BAL):
            xp[k] = x[k]
        h = 1e-6 * max(abs(xp[j]), 0.01)
        xp[j] += h
        cycle(P, xp, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, hl, steady, vp)
        ok = ok and finite_errors(vp)
        for k in range(N_BAL):
            jac[k, j] = (vp[k] - v[k]) / h
    return r[0], r[1], r[2], r[3], ok


@kernel
def balance_passes(P, n_passes, refresh_residual, x, jac, jinv, n1, n2, wf, tm, hl_h, hl_l,
                   idx_h, idx_l, inp, hl, v):
    """The running step's balance (turbofan.TurbofanEngine._step): n_passes evaluations at the
    step's speeds, fuel and metal temperature, each followed by the damped Broyden update of the
    carried Jacobian and its inverse (AIR4548B Eq. 14, Sherman-Morrison) and the next Newton
    step; a Jacobian recomputed where the last pass's residual exceeds refresh_residual. x,
    jac and jinv are updated in place; v holds the last pass's stations. Returns (hl_hpt,
    hl_lpt, idx_hpt, idx_lpt, status): status 0 balanced, 1 refreshed, 2 off the maps even at
    the last good point (non-finite errors: the caller recovers), 3 a singular Jacobian (the
    caller recovers with a pseudo-inverse)."""
    b = P[P_DAMPING]
    x_prev = np.empty(N_BAL)
    e_prev = np.empty(N_BAL)
    e = np.empty(N_BAL)
    dx = np.empty(N_BAL)
    xn = np.empty(N_BAL)
    sx = np.empty(N_BAL)
    u = np.empty(N_BAL)
    hu = np.empty(N_BAL)
    sj = np.empty(N_BAL)
    x0 = x.copy()
    have_prev = False
    r = (hl_h, hl_l, idx_h, idx_l)
    for _ in range(n_passes):
        r = cycle(P, x, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, hl, False, v)
        if not finite_errors(v):
            # off every map: back to the last good point, with a fresh Jacobian there
            for k in range(N_BAL):
                x[k] = x_prev[k] if have_prev else x0[k]
            q = jacobian(P, x, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, hl, False, jac, v)
            if not q[4]:
                return r[0], r[1], r[2], r[3], 2
            if not invert(jac, jinv):
                return r[0], r[1], r[2], r[3], 3
            r = (q[0], q[1], q[2], q[3])
            have_prev = False
        for k in range(N_BAL):
            e[k] = v[k]
        if have_prev:                                  # damped Broyden update
            ss = 0.0
            for k in range(N_BAL):
                sx[k] = x[k] - x_prev[k]
                ss += sx[k] * sx[k]
            if ss > 0.0:
                matvec(jac, sx, u)
                for k in range(N_BAL):
                    u[k] = b * ((e[k] - e_prev[k]) - u[k])
                for i in range(N_BAL):
                    for j in range(N_BAL):
                        jac[i, j] = jac[i, j] + u[i] * sx[j] / ss
                # the same rank-one change applied to the inverse (Sherman-Morrison)
                matvec(jinv, u, hu)
                denom = ss + dot(sx, hu)
                if abs(denom) > 1e-12 * ss:
                    vecmat(sx, jinv, sj)
                    for i in range(N_BAL):
                        for j in range(N_BAL):
                            jinv[i, j] = jinv[i, j] - hu[i] * sj[j] / denom
                elif not invert(jac, jinv):
                    return r[0], r[1], r[2], r[3], 3
        for k in range(N_BAL):
            x_prev[k] = x[k]
            e_prev[k] = e[k]
        have_prev = True
        matvec(jinv, e, dx)
        limited(P, x, dx, xn)
        for k in range(N_BAL):
            x[k] = xn[k]
    status = 0
    if v[V_RESIDUAL] > refresh_residual:
        # the carried Jacobian no longer describes the engine: recompute it at the last pass's
        # point and take its Newton step for the next frame
        v2 = np.empty(N_STATIONS)
        q = jacobian(P, x_prev, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, hl, False, jac, v2)
        if not q[4]:
            return r[0], r[1], r[2], r[3], 2
        if not invert(jac, jinv):
            return r[0], r[1], r[2], r[3], 3
        for k in range(N_BAL):
            e[k] = v2[k]
        matvec(jinv, e, dx)
        limited(P, x_prev, dx, xn)
        for k in range(N_BAL):
            x[k] = xn[k]
        status = 1
    return r[0], r[1], r[2], r[3], status


@kernel
def matvec(a, x, out):
    """out = a @ x, summed in order (no BLAS in the kernels)."""
    n = a.shape[0]
    for i in range(n):
        t = 0.0
        for j in range(n):
            t += a[i, j] * x[j]
        out[i] = t


@kernel
def vecmat(x, a, out):
    """out = x @ a."""
    n = a.shape[0]
    for j in range(n):
        t = 0.0
        for i in range(n):
            t += x[i] * a[i, j]
        out[j] = t


@kernel
def dot(a, b):
    t = 0.0
    for k in range(a.shape[0]):
        t += a[k] * b[k]
    return t


@kernel
def invert(jac, jinv):
    """jinv = the inverse of jac by Gauss-Jordan with partial pivoting; False where it is
    singular (the caller takes the pseudo-inverse outside the kernel)."""
    n = jac.shape[0]
    a = np.empty((n, 2 * n))
    for i in range(n):
        for j in range(n):
            a[i, j] = jac[i, j]
            a[i, n + j] = 1.0 if i == j else 0.0
    for c in range(n):
        p = c
        for i in range(c + 1, n):
            if abs(a[i, c]) > abs(a[p, c]):
                p = i
        if not abs(a[p, c]) > 0.0:
            return False
        if p != c:
            for j in range(2 * n):
                a[c, j], a[p, j] = a[p, j], a[c, j]
        d = a[c, c]
        for j in range(2 * n):
            a[c, j] /= d
        for i in range(n):
            if i != c:
                f = a[i, c]
                if f != 0.0:
                    for j in range(2 * n):
                        a[i, j] -= f * a[c, j]
    for i in range(n):
        for j in range(n):
            jinv[i, j] = a[i, n + j]
    return True


# the outputs vector run_step fills: turbofan.TurbofanOutputs' numeric fields in its order (n1
# .. residual_max), then off_map (1.0 or 0.0) and the energy error
OUTPUTS = (V_N1, V_N2, V_N1_REL, V_N2_REL, V_N1DOT, V_N2DOT, V_WF_PPH, V_W2, V_BPR, V_OPR, V_P3,
           V_T3, V_T4, V_T41, V_T45, V_T5, V_P5, V_F_CORE, V_F_BYP, V_THRUST, V_RAM_DRAG, V_BLEED,
           V_W7, V_W17, V_PW_FAN, V_PW_BOOST, V_PW_HPC, V_PW_HPT, V_PW_LPT, V_OFFTAKE, V_PAR_LP,
           V_PAR_HP, V_PR_F, V_PR_C, V_PR_H, V_PR_L, V_RESIDUAL, V_OFF_MAP, V_ENERGY)
N_OUTPUTS = len(OUTPUTS)


# a running state's buffer (turbofan.TurbofanState.w): the independents, the Jacobian and its
# inverse (row-major), then the outputs of the step that made it
W_X, W_JAC, W_JINV = 0, N_BAL, N_BAL + N_BAL * N_BAL
W_OUT = N_BAL + 2 * N_BAL * N_BAL
N_W = W_OUT + N_OUTPUTS


@kernel
def run_step(P, C, n1, n2, n1dot, n2dot, tm, qpc, hl_h, hl_l, idx_h, idx_l, w0, wf, ru, p3, egt,
             elapsed, trim, p2, t2, pamb, v0, bleed_frac, offtake_hp, lp_drag, hp_drag, hl,
             sensed, lever, on_ground, approach, mach, alternate, faulted, fuel_scale,
             fuel_max_pph, dt_s, w):
    """One step of the running engine (turbofan.TurbofanEngine._step): speeds and metal
    temperature integrated over the step (derivatives at its start), the EEC at the new time on
    its own frame (control.fadec.control_step), then the balance passes there, from the state
    buffer w0 into the new one w (W_*; the old state is never changed), the step's outputs
    (OUTPUTS) at its end. Returns the new state's scalars and the balance's status
    (balance_passes)."""
    inp = np.empty(N_INPUTS)
    inp[I_P2], inp[I_T2], inp[I_PAMB], inp[I_V0] = p2, t2, pamb, v0
    inp[I_BLEED], inp[I_OFFTAKE], inp[I_LP_DRAG], inp[I_HP_DRAG] = (bleed_frac, offtake_hp,
                                                                    lp_drag, hp_drag)
    n1 = n1 + n1dot * dt_s
    n2 = n2 + n2dot * dt_s
    tm = tm + qpc * dt_s / P[P_METAL_CAPACITY]
    elapsed = elapsed + dt_s
    if faulted:
        # a dragged spool stops, never turns backwards
        n1 = n1 if n1 > MIN_SPEED_RPM else MIN_SPEED_RPM
        n2 = n2 if n2 > MIN_SPEED_RPM else MIN_SPEED_RPM
    if elapsed >= C[C_SAMPLE] - 1e-9:                  # the EEC runs on its own frame
        wf, ru, trim = control_step(C, lever, on_ground, approach, mach, pamb, t2, sensed,
                                    alternate, elapsed, n1, n2, n1dot, n2dot, p3, egt, ru, trim,
                                    P[P_N1D], P[P_N2D])
        elapsed = 0.0
        if faulted:
            # metered: the EEC's command times the valve's error, capped at what the pump
            # gives (the EEC keeps its command, ru: it cannot see the error)
            wf *= fuel_scale
            if wf > fuel_max_pph:
                wf = fuel_max_pph
    for k in range(W_OUT):
        w[k] = w0[k]
    x = w[W_X:W_X + N_BAL]
    jac = w[W_JAC:W_JAC + N_BAL * N_BAL].reshape((N_BAL, N_BAL))
    jinv = w[W_JINV:W_JINV + N_BAL * N_BAL].reshape((N_BAL, N_BAL))
    v = np.empty(N_STATIONS)
    h1, h2, i1, i2, status = balance_passes(P, int(P[P_PASSES]), P[P_REFRESH], x, jac, jinv, n1,
                                            n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, hl, v)
    for k in range(N_OUTPUTS):
        w[W_OUT + k] = v[OUTPUTS[k]]
    return n1, n2, tm, wf, ru, trim, elapsed, v[V_QPC], h1, h2, i1, i2, status
