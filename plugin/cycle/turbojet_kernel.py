"""The GEXX turbojet's step as kernels (plugin/jit.py): the cycle (CLM) with the station-7
volume, and the control (CNTRL) on its own frame, over one packed parameter array per engine.

`pack_gexx` lays out the engine's parameters once at load: the scalars below, then the packed
gas model, compressor map, turbine map and control (gas.pack_gas, compressor.pack_compressor,
turbine.pack_turbine, control.gexx), each found by its offset. GexxEngine (turbojet.py) is the
only caller. A point where the arithmetic breaks down (off every map) is flagged by the status,
never raised.
"""

from __future__ import annotations

import math

import numpy as np

from ..control.gexx import K_SAMPLE, measured_k, step_k
from ..jit import kernel
from ..units import G_LBM_FT_PER_LBF_S2, J_FT_LBF_PER_BTU, S_PER_H
from . import compressor as cm
from . import gas as gs
from . import turbine as tb
from .burner import burner_k
from .nozzle import convergent_gross_thrust
from .volume import gains, substeps

BTU_S_PER_LBF_FT_RPM = 2.0 * math.pi / 60.0 / J_FT_LBF_PER_BTU
MIN_SPEED_RPM = 1.0

SCALARS = ("design_speed_rpm", "corrected_speed_gain", "map_flow_factor", "corrected_flow_gain",
           "reynolds_p_gain", "reynolds_t2_gain", "cool_chargeable_frac",
           "cool_nonchargeable_frac", "turbine_gh_relax", "turbine_loss_relax",
           "exhaust_loss_coeff", "inertia_slug_ft2", "accel_const", "accessory_c2",
           "accessory_c3", "accessory_scale")
(G_DESIGN_RPM, G_SPEED_GAIN, G_MAP_FLOW, G_FLOW_GAIN, G_RE_P, G_RE_T2, G_COOL_CH, G_COOL_NCH,
 G_GH_RELAX, G_LOSS_RELAX, G_DUCT, G_INERTIA, G_ACCEL, G_ACC_C2, G_ACC_C3, G_ACC_SCALE) = \
    range(16)
G_FLOW_FACTOR, G_MASS_FACTOR = 16, 17
G_BURNER = 18        # dt_per_far, dt_far_curvature, pressure_loss_coeff, soak_h_gain,
                     # soak_gas_drop, soak_metal_gain
G_VOLUME = 24        # substep_max_s, momentum_const, continuity_const, area_over_length_in,
                     # volume_in3
G_NOZZLE = 29        # cd_slope, cd_intercept, crit_flow_a, crit_flow_b, choke_fps_a,
                     # choke_fps_b, subcrit_c1, subcrit_c2, flow_relax, cd_max, thrust_coeff
G_GH_MIN, G_GH_MAX, G_PNRM_MAX = 40, 41, 42
G_OFFSETS = 43       # gas, compressor, turbine, control, end
G_HEAD = G_OFFSETS + 5
BURNER = ("dt_per_far_degR", "dt_far_curvature", "pressure_loss_coeff", "soak_h_gain",
          "soak_gas_drop", "soak_metal_gain")
VOLUME = ("substep_max_s", "momentum_const", "continuity_const", "area_over_length_in",
          "volume_in3")
NOZZLE = ("cd_slope", "cd_intercept", "crit_flow_a", "crit_flow_b", "choke_fps_a",
          "choke_fps_b", "subcrit_c1", "subcrit_c2", "flow_relax", "cd_max", "thrust_coeff")

# the outputs vector: GexxOutputs' numeric fields in its order (n_rpm .. thrust_lbf), off_map
OUTPUTS = ("n_rpm", "n_pct", "ndot_rpm_s", "pnrm_pct", "p3q2", "wf_pph", "a8_in2", "vsv_deg",
           "w2_lbm_s", "p3_psia", "t3_degR", "t4_degR", "t41_degR", "p5_psia", "t5_degR",
           "w5_lbm_s", "p7_psia", "t7_degR", "w7_lbm_s", "bleed_lbm_s", "pw_turbine_btu_s",
           "pw_compressor_btu_s", "pw_accessory_btu_s", "thrust_gross_lbf", "ram_drag_lbf",
           "thrust_lbf", "off_map")
N_OUT = len(OUTPUTS)
# the health the turbojet reads (interfaces.Health's order: hpc_eff 4, hpc_flow 5, hpt_eff 6,
# hpt_flow 7, burner_eff 10, core_nozzle_area 11)
HL_HPC_E, HL_HPC_W, HL_HPT_E, HL_HPT_W, HL_BURN_E, HL_NOZ_A = 4, 5, 6, 7, 10, 11


def pack_gexx(p) -> np.ndarray:
    """One engine's parameters (turbojet.GexxParams) as the kernels read them."""
    head = [float(getattr(p, k)) for k in SCALARS]
    head += [p.scaling.flow_factor, p.scaling.mass_factor]
    head += [float(getattr(p.burner, k)) for k in BURNER]
    head += [float(getattr(p.volume, k)) for k in VOLUME]
    head += [float(getattr(p.nozzle, k)) for k in NOZZLE]
    c = p.compressor
    head += [c.gh_min, c.gh_max, c.pnrm_max_pct]
    parts = [p.gas.packed, c.packed, p.turbine.packed, p.control.packed]
    at = G_HEAD
    for a in parts:
        head.append(float(at))
        at += len(a)
    head.append(float(at))
    assert len(head) == G_HEAD
    return np.concatenate([np.array(head)] + parts)


@kernel
def part(G, k):
    """The k-th packed part of G (0 gas, 1 compressor, 2 turbine, 3 control)."""
    return G[int(G[G_OFFSETS + k]):int(G[G_OFFSETS + k + 1])]


@kernel
def evaluate(G, xnh, tm, gh_guess, hl41r_guess, p5q_guess, w7, h7, p7, idx, wf_pph, a8_in2,
             vsv_deg, p2, t2, pamb, v0, bleed_frac, hl, faulted, fuel_scale, fuel_max_pph,
             drag_lbf_ft, dt_s, init_volume, bisect, o):
    """The cycle (GexxEngine._evaluate) at speed xnh and metal temperature tm with the guesses
    and volume given and the commands (fuel pph, A8, VSV): the outputs into o (OUTPUTS), and the
    next state's derivatives, guesses, volume and turbine indices, with a status (0 good, 1
    off every map: a non-finite value)."""
    gas = part(G, 0)
    cmp_ = part(G, 1)
    k = G[G_FLOW_FACTOR]
    loss_scale = 1.0 / (k * k)
    c_flow, c_eff, b_eff = hl[HL_HPC_W], hl[HL_HPC_E], hl[HL_BURN_E]
    t_flow, t_eff, n_area = hl[HL_HPT_W], hl[HL_HPT_E], hl[HL_NOZ_A]
    rt2 = math.sqrt(t2)
    pnrm = xnh * G[G_SPEED_GAIN] / rt2
    h2 = gs.h_air(gas, t2)
    rni = p2 * (t2 + G[G_RE_P]) / (G[G_RE_T2] * t2 * t2)
    # compressor
    p3q2, w2rm, hrm2, _, _ = cm.map_evaluate(cmp_, gh_guess, pnrm, vsv_deg, rni, c_flow, c_eff)
    w2r = G[G_MAP_FLOW] * w2rm
    dh3 = hrm2 * t2
    h3 = h2 + dh3
    w2 = k * w2r * p2 / rt2 * G[G_FLOW_GAIN]
    t3 = gs.t_air(gas, h3)
    w3 = w2
    pw_c = w3 * dh3
    p3 = p3q2 * p2
    # compressor-discharge bleeds: cooling (fractions of W2) and customer bleed (of W3)
    wc_nch = G[G_COOL_NCH] * w2
    wc_ch = G[G_COOL_CH] * w2
    bleed = bleed_frac * w3
    w36 = w3 - (wc_nch + wc_ch) - bleed
    # burner with heat soak
    wf_burnt = wf_pph
    if faulted:
        # metered: the command times the valve's error, capped at what the pump gives
        wf_burnt = wf_pph * fuel_scale
        if wf_burnt > fuel_max_pph:
            wf_burnt = fuel_max_pph
    wfc = wf_burnt / S_PER_H
    b = G_BURNER
    t4, p4, w4, far4, qpc = burner_k(G[b], G[b + 1], G[b + 2], G[b + 3], G[b + 4], w36, wfc, t3,
                                     p3, tm, loss_scale, b_eff)
    h4 = gs.h_products(gas, t4, far4)
    p5 = p5q_guess * p2 * w2rm
    p5_turb = p5
    # turbine
    w41 = w4 + wc_ch
    h41 = (w4 * h4 + wc_ch * h3) / w41
    far41 = wfc / (w41 - wfc)
    t41 = gs.t_products(gas, h41, far41, gs.STATION_INLET)
    tff41 = w41 * math.sqrt(t41) / p4 / k
    p4q5 = p4 / p5
    trb = part(G, 2)
    if bisect or init_volume:
        idx = tb.map_initial_indices(trb, p4q5, xnh, t41, hl41r_guess)
    wrb41, hrm41, hl41rp, _, idx, off_map, _ = tb.map_evaluate(trb, p4q5, xnh, t41, hl41r_guess,
                                                               idx)
    wrb41 = wrb41 * t_flow
    ytff = (wrb41 - tff41) / wrb41
    yl41r = hl41rp - hl41r_guess
    dh41 = hrm41 * t41 * t_eff
    h5p = h41 - dh41
    w5 = w41 + wc_nch
    h5 = (w41 * h5p + wc_nch * h3) / w5
    far5 = wfc / (w5 - wfc)
    t5 = gs.t_products(gas, h5, far5, gs.STATION_EXIT)
    # shaft power balance (Eq. 2), with a malfunction's drag torque
    pw_t = w41 * dh41
    pw_acc = k * G[G_ACC_SCALE] * xnh * xnh * (G[G_ACC_C2] + xnh * G[G_ACC_C3])
    j = G[G_INERTIA] * G[G_MASS_FACTOR]
    if not faulted:
        xnhdot = G[G_ACCEL] * (pw_t - pw_c - pw_acc) / (j * xnh)
    else:
        pw_drag = drag_lbf_ft * xnh * BTU_S_PER_LBF_FT_RPM
        xnhdot = G[G_ACCEL] * (pw_t - pw_c - pw_acc - pw_drag) / (j * xnh)
    # station-7 volume and nozzle, substepped over the coming step
    duct = G[G_DUCT] * loss_scale
    if init_volume:      # the listing's first VD7 call: volume at the turbine-exit state
        p7, h7, w7 = p5 - duct * w5 * w5 * t5 / p5, h5, w5
    t7 = gs.t_products(gas, h7, wfc / (w7 - wfc), gs.STATION_NOZZLE)
    nz = G_NOZZLE
    fg = convergent_gross_thrust(w7, t7, p7, gs.gamma_of_h(gas, h7), pamb, G[nz + 10])
    w7_now, p7_now, t7_now = w7, p7, t7
    n_sub = int(math.ceil(dt_s / G[G_VOLUME] - 1e-9))   # 0 for dt_s = 0: no volume step
    vcm, vcce = gains(G[G_VOLUME + 1], G[G_VOLUME + 2], G[G_VOLUME + 3], G[G_VOLUME + 4],
                      dt_s / max(n_sub, 1), k)
    tc = gs.G_T_NOZZLE
    p5, w5, h7, p7, w7 = substeps(vcm, vcce, n_sub, gs.gamma_of_h(gas, h5), h5, p5, w5, t5, duct,
                                  wfc, w7, h7, p7, a8_in2 * n_area, pamb, gas[tc], gas[tc + 1],
                                  gas[tc + 2], gas[tc + 3], gas[gs.G_STRIP_GAIN],
                                  gas[gs.G_STRIP_OFF], G[nz], G[nz + 1], G[nz + 9], G[nz + 2],
                                  G[nz + 3], G[nz + 4], G[nz + 5], G[nz + 6], G[nz + 7],
                                  G[nz + 8])
    gh_next = gh_guess - G[G_GH_RELAX] * ytff
    if not G[G_GH_MIN] <= gh_next <= G[G_GH_MAX]:        # outside the map's use: hold it
        gh_next = G[G_GH_MIN] if gh_next < G[G_GH_MIN] else G[G_GH_MAX]
        off_map = True
    ram = w2 * v0 / G_LBM_FT_PER_LBF_S2
    off = off_map or pnrm > G[G_PNRM_MAX] \
        or p7_now / pamb > (G[nz + 9] - G[nz + 1]) / G[nz] + 1.0
    vals = (xnh, 100.0 * xnh / G[G_DESIGN_RPM], xnhdot, pnrm, p3q2, wf_burnt, a8_in2, vsv_deg, w2,
            p3, t3, t4, t41, p5_turb, t5, w41 + wc_nch, p7_now, t7_now, w7_now, bleed, pw_t,
            pw_c, pw_acc, fg, ram, fg - ram, 1.0 if off else 0.0)
    status = 0
    for q in range(N_OUT):
        o[q] = vals[q]
        if not math.isfinite(vals[q]):
            status = 1
    nxt = (xnhdot, qpc, gh_next, hl41r_guess + G[G_LOSS_RELAX] * yl41r, p5 / (p2 * w2rm), w7, h7,
           p7, p3 / p2)
    for q in range(9):
        if not math.isfinite(nxt[q]):
            status = 1
    return nxt, idx, status


@kernel
def control(G, lever, ctrl_dt_s, n_rpm, ndot_rpm_s, t2, p2, p3q2, wf_pph, a8_in2, sensed,
            true_sensors):
    """CNTRL over its sample period ctrl_dt_s at speed n_rpm; it measures P3/P2 and the speed
    derivative of the last evaluation, as in the listing, through its sensors (sensed).
    Returns (fuel pph, A8, VSV)."""
    if not true_sensors:
        n_rpm, t2, p3q2 = measured_k(sensed, n_rpm, t2, p3q2, p2, G[G_DESIGN_RPM])
    pnrm = n_rpm * G[G_SPEED_GAIN] / math.sqrt(t2)
    wf, a8 = step_k(part(G, 3), lever, ctrl_dt_s, pnrm, n_rpm, ndot_rpm_s, p3q2, wf_pph, a8_in2)
    return wf, a8, cm.vsv_nominal_deg(part(G, 1), pnrm)


@kernel
def step(G, n_rpm, ndot, qpc, gh_guess, hl41r_guess, p5q_guess, tm, w7, h7, p7, wf_pph, a8_in2,
         vsv_deg, idx, p3q2, elapsed, hold_speed, lever, p2, t2, pamb, v0, bleed_frac, hl,
         sensed, true_sensors, faulted, fuel_scale, fuel_max_pph, drag_lbf_ft, dt_s, o):
    """One engine step (GexxEngine._step): speed and metal temperature integrated with the
    derivatives at t, the control (CNTRL) at t + dt when its sample period is due, then the cycle
    there. Returns the new state's (speed, metal temperature, fuel, A8, VSV, control elapsed),
    evaluate's next-state tuple, turbine indices and status."""
    n = n_rpm if hold_speed else n_rpm + ndot * dt_s
    if faulted and n < MIN_SPEED_RPM:
        n = MIN_SPEED_RPM              # a dragged spool stops, never turns backwards
    tm = tm + qpc * dt_s * G[G_BURNER + 5] / G[G_MASS_FACTOR]
    elapsed = elapsed + dt_s
    if elapsed >= part(G, 3)[K_SAMPLE] - 1e-9:
        wf_pph, a8_in2, vsv_deg = control(G, lever, elapsed, n, ndot, t2, p2, p3q2, wf_pph,
                                          a8_in2, sensed, true_sensors)
        elapsed = 0.0
    nxt, idx, status = evaluate(G, n, tm, gh_guess, hl41r_guess, p5q_guess, w7, h7, p7, idx,
                                wf_pph, a8_in2, vsv_deg, p2, t2, pamb, v0, bleed_frac, hl, faulted,
                                fuel_scale, fuel_max_pph, drag_lbf_ft, dt_s, False, False, o)
    return n, tm, wf_pph, a8_in2, vsv_deg, elapsed, nxt, idx, status
