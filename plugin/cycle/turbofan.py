"""Two-spool separate-flow high-bypass turbofan, real-time aerothermo model.

Stations (AS755): 2 fan face; 13 fan bypass exit, 17 bypass nozzle; 21 fan hub exit, 24 booster
inlet, 25 booster exit, 26 HPC inlet, 3 HPC exit; 4 burner exit, 41 HPT rotor inlet (after the
chargeable cooling), 45 HPT exit after the LPT cooling mixes (EGT station), 48 LPT inlet, 5 LPT
exit, 7 core nozzle.

Balance structure (AIR4548B 4.3.3.5): the use-before-calculated quantities (turbine loss guesses,
burner metal temperature) lag one step, the shaft speeds are integrated explicitly, and only six
continuity balances remain: booster and HPC flow, HPT and LPT flow function, core and bypass nozzle
flow. Their independents are the fan, booster and HPC operating-line parameters, the bypass ratio and
the two turbine pressure ratios. They are solved with a fixed number of passes per step using a
Jacobian computed at initialization and updated by the damped Broyden formula (Eq. 14).

Malfunctions (the inputs' Faults): the fuel delivered is the EEC's command times fuel_scale,
capped at fuel_max_pph (the state's wf_pph is what is delivered, its ctrl_ru the EEC's own
command); the shaft drags take their power Q omega from the spools' balances (the steady solver
ignores them). Flame and regime are the full-range wrapper's (fullrange.py, phases.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..control.fadec import TurbofanControl
from ..interfaces import (NEW, NO_FAULTS, Capabilities, EngineInputs, Health, Loads,
                          engine_inputs, limit)
from ..units import (BTU_S_PER_HP, G_LBM_FT_PER_LBF_S2, J_FT_LBF_PER_BTU, P_SL_PSIA,
                     RPM_DOT_PER_BTU_S, S_PER_H, T_SL_DEGR)
from .gas import GasModel
from .maps import ScaledCompressor, ScaledTurbine
from .nozzle import convergent_flow, convergent_gross_thrust
from .solver import OFF_MAP, newton
from .thermo import compress, expand_ideal

N_BAL = 6   # continuity balances
BTU_S_PER_LBF_FT_RPM = 2.0 * math.pi / 60.0 / J_FT_LBF_PER_BTU   # torque x speed -> power
MIN_SPEED_RPM = 1.0         # a spool dragged to a stop is held here (the wrapper hands it down)


def _loss(dp_design: float, q_design: float, w: float, t: float, p_in: float) -> float:
    """A duct's pressure loss dP/P at corrected flow W sqrt(T) / P: its design value times the
    flow ratio squared, at most MAX_DUCT_LOSS (a trial point far off design)."""
    r = w * math.sqrt(t) / (p_in * q_design)
    f = dp_design * r * r
    return f if f < MAX_DUCT_LOSS else MAX_DUCT_LOSS


MAX_DUCT_LOSS = 0.3
# a steady state of the running engine lies at or above its idle (the EEC's idle governor); below
# this fraction of the idle N2 a root of the balance is off its domain (the low-speed model's,
# which the full-range wrapper hands down to at 0.9 of idle)
STEADY_N2_MIN_FRAC_OF_IDLE = 0.8


def _inverse(jac: np.ndarray) -> np.ndarray:
    """Inverse of the balance Jacobian; its pseudo-inverse where a map is read on a clamped (flat)
    stretch and one independent has lost its influence."""
    try:
        return np.linalg.inv(jac)
    except np.linalg.LinAlgError:
        return np.linalg.pinv(jac)


@dataclass(frozen=True, slots=True)
class TurbofanParams:
    name: str
    lever_default: float
    native_dt_s: float
    max_step_s: float
    gas: GasModel
    fan: ScaledCompressor
    booster: ScaledCompressor
    hpc: ScaledCompressor
    hpt: ScaledTurbine
    lpt: ScaledTurbine
    control: TurbofanControl
    fan_core_pr_ratio: float
    reynolds_p_gain: float
    reynolds_t2_gain: float
    inlet_recovery: float
    fan_hub_duct_dp: float
    booster_duct_dp: float
    burner_dp: float
    hpt_lpt_duct_dp: float
    core_exhaust_dp: float
    bypass_duct_dp: float
    hpt_cooling_frac: float
    lpt_cooling_frac: float
    bleed_max_frac: float
    offtake_max_hp: float
    fuel_lhv_btu_lbm: float
    combustion_eff: float
    soak_h_gain: float
    soak_metal_capacity_btu_degR: float
    core_thrust_coeff: float
    bypass_thrust_coeff: float
    core_area_in2: float          # effective (cd * geometric) throat areas
    bypass_area_in2: float
    lp_inertia_slug_ft2: float
    hp_inertia_slug_ft2: float
    lp_parasitic_btu_s: float     # at design speed, varying as N^2
    hp_parasitic_btu_s: float
    n1_design_rpm: float
    n2_design_rpm: float
    t21_design_degR: float
    t25_design_degR: float
    # design-point references (balance error scales, initial guesses)
    x_design: tuple[float, ...]
    w21_design: float
    w13_design: float
    ff_hpt_design: float
    ff_lpt_design: float
    w45_design: float
    hl_hpt_design: float
    hl_lpt_design: float
    idx_hpt_design: tuple[int, int, int, int, int]
    idx_lpt_design: tuple[int, int, int, int, int]
    wf_design_pph: float
    balance_passes: int
    broyden_damping: float
    refresh_residual: float
    step_limits: tuple[float, ...]          # largest change of each independent in one step
    independent_floors: tuple[float, float]  # smallest bypass ratio, turbine pressure ratio
    input_ranges: tuple[float, float, float, float, float, float]   # P2, T2, Pamb min/max
    design_summary: tuple[tuple[str, float], ...] = ()
    low_speed_maps: LowSpeedMaps | None = None   # None: the maps as scaled at every speed
    # design corrected flows W sqrt(T) / P at the inlets of the fan hub duct, booster duct,
    # burner, HPT-LPT duct, core exhaust and bypass duct: each loss dP/P is its design value
    # times (corrected flow / design)^2 (a duct's loss goes as its dynamic head); () keeps the
    # design fractions at every flow
    duct_q_design: tuple[float, ...] = ()


class SpeedCorrection(NamedTuple):
    """Multipliers on one component's rescaled map (flow capacity, efficiency) against its
    spool's corrected speed (% of design, at the engine-face temperature): a smooth step (cubic,
    level at each knot, so the balance's Jacobian has no jump) between the knots, the first
    knot's values below it, 1 at and above the last knot (the design region, where the maps are
    as scaled)."""
    speed_pct: tuple[float, ...]
    flow: tuple[float, ...]
    eff: tuple[float, ...]

    def at(self, n_pct: float) -> tuple[float, float]:
        xs = self.speed_pct
        if n_pct >= xs[-1]:
            return 1.0, 1.0
        if n_pct <= xs[0]:
            return self.flow[0], self.eff[0]
        i = 0
        while xs[i + 1] < n_pct:
            i += 1
        f = (n_pct - xs[i]) / (xs[i + 1] - xs[i])
        f = f * f * (3.0 - 2.0 * f)
        return (self.flow[i] + f * (self.flow[i + 1] - self.flow[i]),
                self.eff[i] + f * (self.eff[i + 1] - self.eff[i]))


NO_CORRECTION = SpeedCorrection((0.0,), (1.0,), (1.0,))


class LowSpeedMaps(NamedTuple):
    """Each component's low-speed map correction (engine.toml [low_speed_maps])."""
    fan: SpeedCorrection = NO_CORRECTION
    booster: SpeedCorrection = NO_CORRECTION
    hpc: SpeedCorrection = NO_CORRECTION
    hpt: SpeedCorrection = NO_CORRECTION
    lpt: SpeedCorrection = NO_CORRECTION


class TurbofanState(NamedTuple):
    """State at the end of a step. x: balance independents carried to the next step (already
    corrected by the last pass's Newton step); jac, jinv: the carried Jacobian and its inverse."""
    n1_rpm: float
    n2_rpm: float
    n1dot_rpm_s: float
    n2dot_rpm_s: float
    tm_burner_degR: float
    qpc_btu_s: float
    hl_hpt: float
    hl_lpt: float
    idx_hpt: tuple
    idx_lpt: tuple
    x: tuple
    jac: np.ndarray
    jinv: np.ndarray
    wf_pph: float               # fuel flow command in force
    ctrl_ru: float              # control: fuel-flow ratio units Wf/P3 (pph/psia)
    p3_psia: float              # last evaluation's measurements the control reads
    egt_degR: float
    last_out: object = None     # outputs of the last evaluation: held if a step fails
    ctrl_elapsed_s: float = 0.0 # time since the EEC last ran
    ctrl_trim: float = 0.0      # control: the N2 demand's trim (fraction of design N2)


class TurbofanOutputs(NamedTuple):
    lever: float
    phase: str
    n1_rpm: float
    n2_rpm: float
    n1_pct: float
    n2_pct: float
    n1dot_rpm_s: float
    n2dot_rpm_s: float
    wf_pph: float
    w2_lbm_s: float
    bpr: float
    opr: float
    p3_psia: float
    t3_degR: float
    t4_degR: float
    t41_degR: float
    t45_degR: float
    t5_degR: float
    p5_psia: float
    thrust_core_lbf: float
    thrust_bypass_lbf: float
    thrust_lbf: float
    ram_drag_lbf: float
    bleed_lbm_s: float
    w_core_exit_lbm_s: float      # nozzle flows as the nozzles pass them
    w_bypass_exit_lbm_s: float
    pw_fan_btu_s: float
    pw_booster_btu_s: float
    pw_hpc_btu_s: float
    pw_hpt_btu_s: float
    pw_lpt_btu_s: float
    pw_offtake_btu_s: float
    pw_parasitic_lp_btu_s: float
    pw_parasitic_hp_btu_s: float
    fan_pr: float
    hpc_pr: float
    hpt_pr: float
    lpt_pr: float
    residual_max: float
    passes: int
    off_map: bool
    energy_error: float           # (energy in - out) / fuel heat released, see evaluate()
    starter_engaged: bool = False
    lit: bool = True

    @property
    def egt_degR(self) -> float:
        """EGT is measured at the LPT inlet (T49 practice of the CF6-80C2): T45 here."""
        return self.t45_degR

    @property
    def fuel_flow_pph(self) -> float:
        return self.wf_pph

    @property
    def w_bypass_lbm_s(self) -> float:
        """The fan stream's flow (what a thrust reverser turns)."""
        return self.w_bypass_exit_lbm_s

    @property
    def w_core_lbm_s(self) -> float:
        """The core's inlet flow (W21)."""
        return self.w2_lbm_s / (1.0 + self.bpr) if self.bpr == self.bpr else 0.0


class _Eval(NamedTuple):
    err: tuple
    out: TurbofanOutputs
    n1dot: float
    n2dot: float
    qpc: float
    hl_hpt: float
    hl_lpt: float
    idx_hpt: tuple
    idx_lpt: tuple
    tm_steady: float


class TurbofanEngine:
    kind = "turbofan"
    spools = 2
    capabilities = Capabilities(offtake=True, balance_stats=True)
    extra_columns = ("bpr", "opr", "thrust_core_lbf", "thrust_bypass_lbf", "n1_rpm", "n2_rpm",
                     "n1dot_rpm_s", "n2dot_rpm_s", "w2_lbm_s", "p3_psia", "t3_degR", "t4_degR",
                     "t41_degR", "t45_degR", "t5_degR", "p5_psia", "ram_drag_lbf",
                     "bleed_lbm_s", "fan_pr", "hpc_pr", "hpt_pr", "lpt_pr", "residual_max",
                     "passes", "off_map")

    def __init__(self, params: TurbofanParams) -> None:
        self.p = params

    @property
    def running_model(self) -> "TurbofanEngine":
        return self

    # ----------------------------------------------------------------- lever
    lever_range = (0.0, 1.0)                # the native lever is the throttle, 0..1

    @property
    def lever_default(self) -> float:
        return self.p.lever_default

    def lever_from_throttle(self, throttle_norm: float) -> float:
        return throttle_norm

    def throttle_from_lever(self, lever: float) -> float:
        return lever

    def clamp_inputs(self, inp: EngineInputs) -> tuple[EngineInputs, list[str]]:
        p = self.p
        p2_lo, p2_hi, t2_lo, t2_hi, pa_lo, pa_hi = p.input_ranges
        f, c, ld = inp.flight, inp.command, inp.loads
        if 0.0 <= c.lever <= 1.0 and p2_lo <= f.p2_psia <= p2_hi \
                and t2_lo <= f.t2_degR <= t2_hi and pa_lo <= f.pamb_psia <= pa_hi \
                and 0.0 <= ld.bleed_frac <= p.bleed_max_frac \
                and 0.0 <= ld.offtake_hp <= p.offtake_max_hp:
            return inp, []                 # inside every range: as given (the per-frame path)
        msgs: list[str] = []

        def lim(name, v, lo, hi, unit=""):
            return limit(msgs, name, v, lo, hi, unit)

        lever = lim("throttle", c.lever, 0.0, 1.0)
        flight = f._replace(p2_psia=lim("p2", f.p2_psia, p2_lo, p2_hi, " psia"),
                            t2_degR=lim("t2", f.t2_degR, t2_lo, t2_hi, " degR"),
                            pamb_psia=lim("pamb", f.pamb_psia, pa_lo, pa_hi, " psia"))
        loads = Loads(lim("bleed", ld.bleed_frac, 0.0, p.bleed_max_frac),
                      lim("offtake", ld.offtake_hp, 0.0, p.offtake_max_hp, " hp"))
        return inp._replace(flight=flight, command=c._replace(lever=lever), loads=loads), msgs

    # ----------------------------------------------------------------- cycle
    def evaluate(self, x, n1: float, n2: float, wf_pph: float, tm: float, hl_h: float,
                 hl_l: float, idx_h, idx_l, inp: EngineInputs, steady: bool = False,
                 stations: dict | None = None) -> _Eval:
        """The cycle at balance independents x, speeds, fuel flow and lagged quantities: the six
        continuity errors, derivatives, next lagged values and the outputs. steady: heat soak off
        (metal at the mean gas temperature), turbine curves bisected, not stepped. stations: a
        dict that receives every station value (for the low-speed model's anchor)."""
        p = self.p
        gas = p.gas
        gh_f, bpr, gh_b, gh_c, pr_h, pr_l = x
        fl = inp.flight
        p2, t2, pamb = fl.p2_psia, fl.t2_degR, fl.pamb_psia
        hl = inp.health
        if hl is NEW:
            fan_e = fan_w = bst_e = bst_w = hpc_e = hpc_w = hpt_e = hpt_w = lpt_e = lpt_w = \
                burn_e = core_a = byp_a = 1.0
        else:
            fan_e, fan_w, bst_e, bst_w, hpc_e, hpc_w = (hl.fan_eff, hl.fan_flow, hl.booster_eff,
                                                        hl.booster_flow, hl.hpc_eff, hl.hpc_flow)
            hpt_e, hpt_w, lpt_e, lpt_w = hl.hpt_eff, hl.hpt_flow, hl.lpt_eff, hl.lpt_flow
            burn_e, core_a, byp_a = hl.burner_eff, hl.core_nozzle_area, hl.bypass_nozzle_area
        off_map = False
        # fan
        th2 = t2 / T_SL_DEGR
        rni = p2 * (t2 + p.reynolds_p_gain) / (p.reynolds_t2_gain * t2 * t2)
        n1_rel = 100.0 * n1 / p.n1_design_rpm
        lsm = p.low_speed_maps
        if lsm is not None:              # the maps' low-speed corrections (engine.toml)
            sq = math.sqrt(th2)
            n1c, n2c = n1_rel / sq, 100.0 * n2 / p.n2_design_rpm / sq
            w, e = lsm.fan.at(n1c)
            fan_w, fan_e = fan_w * w, fan_e * e
            w, e = lsm.booster.at(n1c)
            bst_w, bst_e = bst_w * w, bst_e * e
            w, e = lsm.hpc.at(n2c)
            hpc_w, hpc_e = hpc_w * w, hpc_e * e
            w, e = lsm.hpt.at(n2c)
            hpt_w, hpt_e = hpt_w * w, hpt_e * e
            w, e = lsm.lpt.at(n1c)
            lpt_w, lpt_e = lpt_w * w, lpt_e * e
        pr_f, wc_f, eff_f = p.fan.evaluate(gh_f, n1_rel / math.sqrt(th2), 0.0, rni)
        wc_f *= fan_w
        eff_f *= fan_e
        w2 = wc_f * (p2 / P_SL_PSIA) / math.sqrt(th2)
        w13 = w2 * bpr / (1.0 + bpr)
        w21 = w2 - w13
        h2 = gas.h_air(t2)
        t13, h13, dh_fan = compress(gas, t2, h2, pr_f, eff_f)
        pr_21 = 1.0 + (pr_f - 1.0) * p.fan_core_pr_ratio
        t21, h21, dh_hub = compress(gas, t2, h2, pr_21, eff_f)
        p13 = p2 * pr_f
        qd = p.duct_q_design
        p21 = p2 * pr_21
        p24 = p21 * (1.0 - (p.fan_hub_duct_dp if not qd else
                            _loss(p.fan_hub_duct_dp, qd[0], w21, t21, p21)))
        pw_fan = w13 * dh_fan + w21 * dh_hub
        # booster
        nb = n1_rel * math.sqrt(p.t21_design_degR / t21)
        rni = p24 * (t21 + p.reynolds_p_gain) / (p.reynolds_t2_gain * t21 * t21)
        pr_b, wc_b, eff_b = p.booster.evaluate(gh_b, nb, 0.0, rni)
        wc_b *= bst_w
        eff_b *= bst_e
        e_boost = (wc_b * (p24 / P_SL_PSIA) / math.sqrt(t21 / T_SL_DEGR) - w21) / p.w21_design
        t25, h25, dh_b = compress(gas, t21, h21, pr_b, eff_b)
        pw_boost = w21 * dh_b
        p25 = p24 * pr_b
        p26 = p25 * (1.0 - (p.booster_duct_dp if not qd else
                            _loss(p.booster_duct_dp, qd[1], w21, t25, p25)))
        # HPC (stators on their nominal schedule)
        n2_rel = 100.0 * n2 / p.n2_design_rpm
        nc = n2_rel * math.sqrt(p.t25_design_degR / t25)
        rni = p26 * (t25 + p.reynolds_p_gain) / (p.reynolds_t2_gain * t25 * t25)
        pr_c, wc_c, eff_c = p.hpc.evaluate(gh_c, nc, 0.0, rni)
        wc_c *= hpc_w
        eff_c *= hpc_e
        e_hpc = (wc_c * (p26 / P_SL_PSIA) / math.sqrt(t25 / T_SL_DEGR) - w21) / p.w21_design
        t3, h3, dh_c = compress(gas, t25, h25, pr_c, eff_c)
        p3 = p26 * pr_c
        pw_hpc = w21 * dh_c
        # air system and burner with heat soak (Eq. 3)
        w3 = w21
        bleed = inp.loads.bleed_frac * w3
        wc1 = p.hpt_cooling_frac * w3
        wc2 = p.lpt_cooling_frac * w3
        w31 = w3 - bleed - wc1 - wc2
        wf = wf_pph / S_PER_H
        w4 = w31 + wf
        far4 = wf / w31
        eta_b = p.combustion_eff * burn_e
        h4a = (w31 * h3 + wf * eta_b * p.fuel_lhv_btu_lbm) / w4
        t4a = gas.t_products(h4a, far4, gas.t_from_hj_turbine_inlet)
        t_mean = 0.5 * (t3 + t4a)
        qpc = 0.0 if steady else p.soak_h_gain * w31 * (t_mean - tm)
        h4 = h4a - qpc / w4
        t4 = t4a if steady else gas.t_products(h4, far4, gas.t_from_hj_turbine_inlet)
        p4 = p3 * (1.0 - (p.burner_dp if not qd else _loss(p.burner_dp, qd[2], w31, t3, p3)))
        # HPT
        w41 = w4 + wc1
        h41 = (w4 * h4 + wc1 * h3) / w41
        far41 = wf / (w41 - wf)
        t41 = gas.t_products(h41, far41, gas.t_from_hj_turbine_inlet)
        ff_h, eff_h, hl_h_new, idx_h, om = p.hpt.evaluate(pr_h, n2, t41, hl_h, idx_h, steady)
        ff_h *= hpt_w
        eff_h *= hpt_e
        off_map = off_map or om
        e_hpt = (ff_h - w41 * math.sqrt(t41) / p4) / p.ff_hpt_design
        dh_h = eff_h * expand_ideal(gas, h41, t41, far41, pr_h)
        pw_hpt = w41 * dh_h
        # LPT cooling mixes at LPT inlet: EGT station
        w45 = w41 + wc2
        h45 = (w41 * (h41 - dh_h) + wc2 * h3) / w45
        far45 = wf / (w45 - wf)
        t45 = gas.t_products(h45, far45, gas.t_from_hj_turbine_exit)
        p45 = p4 / pr_h
        p48 = p45 * (1.0 - (p.hpt_lpt_duct_dp if not qd else
                            _loss(p.hpt_lpt_duct_dp, qd[3], w45, t45, p45)))
        ff_l, eff_l, hl_l_new, idx_l, om = p.lpt.evaluate(pr_l, n1, t45, hl_l, idx_l, steady)
        ff_l *= lpt_w
        eff_l *= lpt_e
        off_map = off_map or om
        e_lpt = (ff_l - w45 * math.sqrt(t45) / p48) / p.ff_lpt_design
        dh_l = eff_l * expand_ideal(gas, h45, t45, far45, pr_l)
        pw_lpt = w45 * dh_l
        h5 = h45 - dh_l
        t5 = gas.t_products(h5, far45, gas.t_from_hj_turbine_exit)
        p5 = p48 / pr_l
        # nozzles
        p7 = p5 * (1.0 - (p.core_exhaust_dp if not qd else
                          _loss(p.core_exhaust_dp, qd[4], w45, t5, p5)))
        g7 = gas.gamma_of_h(h5)
        w7 = p.core_area_in2 * core_a * convergent_flow(p7, t5, 1.0, pamb, g7)
        e_core = (w7 - w45) / p.w45_design
        p17 = p13 * (1.0 - (p.bypass_duct_dp if not qd else
                            _loss(p.bypass_duct_dp, qd[5], w13, t13, p13)))
        g17 = gas.gamma_of_h(h13)
        w17 = p.bypass_area_in2 * byp_a * convergent_flow(p17, t13, 1.0, pamb,
                                                                           g17)
        e_byp = (w17 - w13) / p.w13_design
        # thrust: gross of each stream less its own ram drag
        v0 = fl.v0_ft_s
        fg_core = convergent_gross_thrust(w45, t5, p7, g7, pamb, p.core_thrust_coeff)
        fg_byp = convergent_gross_thrust(w13, t13, p17, g17, pamb, p.bypass_thrust_coeff)
        f_core = fg_core - w21 * v0 / G_LBM_FT_PER_LBF_S2
        f_byp = fg_byp - w13 * v0 / G_LBM_FT_PER_LBF_S2
        # shafts (Eq. 2)
        par_lp = p.lp_parasitic_btu_s * (n1 / p.n1_design_rpm) ** 2
        par_hp = p.hp_parasitic_btu_s * (n2 / p.n2_design_rpm) ** 2
        fa = inp.faults
        if fa is not NO_FAULTS:          # a malfunction's drag torque on either shaft
            par_lp += fa.lp_drag_lbf_ft * n1 * BTU_S_PER_LBF_FT_RPM
            par_hp += fa.hp_drag_lbf_ft * n2 * BTU_S_PER_LBF_FT_RPM
        offtake = inp.loads.offtake_hp * BTU_S_PER_HP
        n1dot = RPM_DOT_PER_BTU_S * (pw_lpt - pw_fan - pw_boost - par_lp) / (
            p.lp_inertia_slug_ft2 * n1)
        n2dot = RPM_DOT_PER_BTU_S * (pw_hpt - pw_hpc - offtake - par_hp) / (
            p.hp_inertia_slug_ft2 * n2)
        err = (e_boost, e_hpc, e_hpt, e_lpt, e_core, e_byp)
        # energy audit of the whole evaluation: what enters (air enthalpy, fuel heat released)
        # against what leaves (exhaust and bleed enthalpy, heat to metal, shaft losses and
        # offtake) and what the spools store (their power imbalance)
        e_in = w2 * h2 + wf * eta_b * p.fuel_lhv_btu_lbm
        e_out = (w45 * h5 + w13 * h13 + bleed * h3 + qpc + par_lp + par_hp + offtake
                 + (pw_lpt - pw_fan - pw_boost - par_lp) + (pw_hpt - pw_hpc - offtake - par_hp))
        energy_error = (e_in - e_out) / (wf * eta_b * p.fuel_lhv_btu_lbm)
        out = TurbofanOutputs(
            inp.command.lever, "run", n1, n2, n1_rel, n2_rel, n1dot, n2dot, wf_pph, w2, bpr,
            p3 / p2, p3, t3, t4, t41, t45, t5, p5, f_core, f_byp, f_core + f_byp,
            w2 * v0 / G_LBM_FT_PER_LBF_S2, bleed, w7, w17, pw_fan, pw_boost, pw_hpc, pw_hpt,
            pw_lpt, offtake, par_lp, par_hp, pr_f, pr_c, pr_h, pr_l,
            max(abs(e) for e in err), 0, off_map, energy_error)
        if stations is not None:
            stations.update(locals())
        return _Eval(err, out, n1dot, n2dot, qpc, hl_h_new, hl_l_new, idx_h, idx_l, t_mean)

    # ----------------------------------------------------------------- balance
    def jacobian(self, x, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, steady=False):
        base = self.evaluate(x, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, steady)
        jac = np.empty((N_BAL, N_BAL))
        e0 = np.array(base.err)
        for j in range(N_BAL):
            xp = list(x)
            h = 1e-6 * max(abs(xp[j]), 0.01)
            xp[j] += h
            ev = self.evaluate(tuple(xp), n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, steady)
            jac[:, j] = (np.array(ev.err) - e0) / h
        return jac, base

    def step(self, s: TurbofanState, inp: EngineInputs, dt_s: float):
        p = self.p
        try:
            if dt_s > p.max_step_s * (1.0 + 1e-9):
                n = math.ceil(dt_s / p.max_step_s - 1e-9)
                for _ in range(n):
                    s, out = self._step(s, inp, dt_s / n)
                return s, out
            return self._step(s, inp, dt_s)
        except OFF_MAP + (np.linalg.LinAlgError,):
            return self._recover(s, inp, dt_s)

    def _recover(self, s: TurbofanState, inp: EngineInputs, dt_s: float):
        """A step that cannot be balanced (after an abrupt change of the engine face, or inputs
        that admit no flow): restart the balance from the design independents with a fresh
        Jacobian at the current speeds and fuel; failing that, hold the last state. Either way
        the step is flagged off_map; the model never raises."""
        p = self.p
        try:
            x = p.x_design
            for _ in range(12):
                jac, ev = self.jacobian(x, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR,
                                        p.hl_hpt_design, p.hl_lpt_design, p.idx_hpt_design,
                                        p.idx_lpt_design, inp, True)
                if ev.out.residual_max < 1e-6:
                    break
                x = self._limited(x, (_inverse(jac) @ np.array(ev.err)).tolist())
            out = ev.out._replace(off_map=True)
            new = s._replace(x=x, jac=jac, jinv=_inverse(jac), hl_hpt=ev.hl_hpt,
                             hl_lpt=ev.hl_lpt, idx_hpt=ev.idx_hpt, idx_lpt=ev.idx_lpt,
                             n1dot_rpm_s=0.0, n2dot_rpm_s=0.0, p3_psia=out.p3_psia,
                             egt_degR=out.t45_degR, last_out=out)
            return new, out
        except OFF_MAP + (np.linalg.LinAlgError,):
            return s, s.last_out._replace(off_map=True)

    def _step(self, s: TurbofanState, inp: EngineInputs, dt_s: float):
        """Integrate speeds and metal temperature over the step (derivatives at its start), run
        the control at the new time, then balance the cycle there with a fixed number of passes."""
        p = self.p
        n1 = s.n1_rpm + s.n1dot_rpm_s * dt_s
        n2 = s.n2_rpm + s.n2dot_rpm_s * dt_s
        tm = s.tm_burner_degR + s.qpc_btu_s * dt_s / p.soak_metal_capacity_btu_degR
        elapsed = s.ctrl_elapsed_s + dt_s
        wf, ru, trim = s.wf_pph, s.ctrl_ru, s.ctrl_trim
        fa = inp.faults
        faulted = fa is not NO_FAULTS
        if faulted:
            # a dragged spool stops, never turns backwards
            n1 = n1 if n1 > MIN_SPEED_RPM else MIN_SPEED_RPM
            n2 = n2 if n2 > MIN_SPEED_RPM else MIN_SPEED_RPM
        if elapsed >= p.control.sample_period_s - 1e-9:      # the EEC runs on its own frame
            wf, ru, trim = p.control.step(inp, elapsed, n1, n2, s.n1dot_rpm_s,
                                          s.n2dot_rpm_s, s.p3_psia, s.egt_degR, ru, trim,
                                          p.n1_design_rpm, p.n2_design_rpm)
            elapsed = 0.0
            if faulted:
                # metered: the EEC's command times the valve's error, capped at what the pump
                # gives (the EEC keeps its command, ru: it cannot see the error)
                wf *= fa.fuel_scale
                if wf > fa.fuel_max_pph:
                    wf = fa.fuel_max_pph
        x, jac, jinv = s.x, s.jac, s.jinv
        b = p.broyden_damping
        prev = None
        for k in range(p.balance_passes):
            ev = self._evaluate_safe(x, n1, n2, wf, tm, s, inp)
            if ev is None:                       # off every map: back to the last good point
                x = prev[0] if prev is not None else s.x
                jac, ev = self.jacobian(x, n1, n2, wf, tm, s.hl_hpt, s.hl_lpt, s.idx_hpt,
                                        s.idx_lpt, inp)
                jinv = _inverse(jac)
                prev = None
            e = np.array(ev.err)
            if prev is not None:                      # damped Broyden update, AIR4548B Eq. 14
                sx, ye = np.subtract(x, prev[0]), e - prev[1]
                ss = float(sx @ sx)
                if ss > 0.0:
                    u = b * (ye - jac @ sx)
                    jac = jac + np.outer(u, sx) / ss
                    # the same rank-one change applied to the inverse (Sherman-Morrison)
                    hu = jinv @ u
                    denom = ss + float(sx @ hu)
                    if abs(denom) > 1e-12 * ss:
                        jinv = jinv - np.outer(hu, sx @ jinv) / denom
                    else:
                        jinv = _inverse(jac)
            prev = (x, e)
            x = self._limited(x, (jinv @ e).tolist())
        refreshed = False
        if ev.out.residual_max > p.refresh_residual:
            # the carried Jacobian no longer describes the engine: recompute it here (costly,
            # rare: counted in the outputs) and take its Newton step for the next frame
            jac, ev2 = self.jacobian(prev[0], n1, n2, wf, tm, s.hl_hpt, s.hl_lpt, s.idx_hpt,
                                     s.idx_lpt, inp)
            jinv = _inverse(jac)
            x = self._limited(prev[0], (jinv @ np.array(ev2.err)).tolist())
            refreshed = True
        out = ev.out._replace(passes=p.balance_passes + (N_BAL + 1 if refreshed else 0))
        new = TurbofanState(n1, n2, ev.n1dot, ev.n2dot, tm, ev.qpc, ev.hl_hpt, ev.hl_lpt,
                            ev.idx_hpt, ev.idx_lpt, x, jac, jinv, wf, ru,
                            out.p3_psia, out.t45_degR, out, elapsed, trim)
        return new, out

    def _limited(self, x, dx):
        """x - dx with the step scaled so that no independent moves more than its limit."""
        scale = 1.0
        for d, lim in zip(dx, self.p.step_limits):
            if abs(d) * scale > lim:
                scale = lim / abs(d)
        gh_f, bpr, gh_b, gh_c, pr_h, pr_l = (v - scale * d for v, d in zip(x, dx))
        lo = self.p.independent_floors
        return (gh_f, max(bpr, lo[0]), gh_b, gh_c, max(pr_h, lo[1]), max(pr_l, lo[1]))

    def _evaluate_safe(self, x, n1, n2, wf, tm, s, inp):
        try:
            return self.evaluate(x, n1, n2, wf, tm, s.hl_hpt, s.hl_lpt, s.idx_hpt, s.idx_lpt, inp)
        except (ValueError, ZeroDivisionError, OverflowError, TypeError):
            return None

    def converged(self, s: TurbofanState, inp: EngineInputs, tol: float = 1e-10,
                  max_iter: int = 50):
        """The fully converged balance at the state's speeds, fuel and lagged values (Newton with
        a fresh Jacobian): the reference the fixed-pass solution is checked against."""
        x = s.x
        for _ in range(max_iter):
            jac, ev = self.jacobian(x, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR, s.hl_hpt,
                                    s.hl_lpt, s.idx_hpt, s.idx_lpt, inp)
            if ev.out.residual_max < tol:
                return ev.out
            x = tuple((np.array(x) - _inverse(jac) @ np.array(ev.err)).tolist())
        raise RuntimeError(f"{self.p.name}: balance did not converge")

    def rebalance(self, s: TurbofanState, inp: EngineInputs, tol: float = 1e-9):
        """The state with its cycle balanced at its own speeds, fuel and metal temperature, the
        turbine loss guesses at their fixed point (as a few steps into any transient): for
        starting this model from another's state, and for the transfer-function generator.
        Newton from the state's independents; from the design point's if that fails."""
        for x0 in (s.x, self.p.x_design):
            try:
                with np.errstate(all="ignore"):
                    return self._rebalance(s._replace(x=x0), inp, tol)
            except OFF_MAP + (np.linalg.LinAlgError, RuntimeError):
                continue
        raise RuntimeError(f"{self.p.name}: no balance at these speeds and fuel")

    def _rebalance(self, s, inp, tol):
        x, hl_h, hl_l = s.x, s.hl_hpt, s.hl_lpt
        for _ in range(60):
            for _ in range(40):
                jac, ev = self.jacobian(x, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR, hl_h,
                                        hl_l, s.idx_hpt, s.idx_lpt, inp)
                if ev.out.residual_max < tol:
                    break
                x = self._damped(x, (_inverse(jac) @ np.array(ev.err)).tolist(), ev, s, hl_h,
                                 hl_l, inp)
            else:
                raise RuntimeError("balance did not converge")
            if abs(ev.hl_hpt - hl_h) < 1e-10 and abs(ev.hl_lpt - hl_l) < 1e-10:
                out = ev.out._replace(passes=0)
                new = s._replace(x=x, jac=jac, jinv=_inverse(jac), hl_hpt=ev.hl_hpt,
                                 hl_lpt=ev.hl_lpt, idx_hpt=ev.idx_hpt, idx_lpt=ev.idx_lpt,
                                 n1dot_rpm_s=ev.n1dot, n2dot_rpm_s=ev.n2dot, qpc_btu_s=ev.qpc,
                                 p3_psia=out.p3_psia, egt_degR=out.t45_degR, last_out=out)
                return new, out
            hl_h, hl_l = ev.hl_hpt, ev.hl_lpt
        raise RuntimeError("turbine loss guesses did not converge")

    def _damped(self, x, dx, ev, s, hl_h, hl_l, inp):
        """The Newton step of a rebalance, halved until the largest continuity error falls (a
        full step that overshoots can cycle between two points: seen at a cold-day hand-up
        from the low-speed model, HPT pressure ratio 2.78 <-> 3.08)."""
        r0 = ev.out.residual_max
        x_full = self._limited(x, dx)              # the step within its limits, then halved
        for k in range(6):
            f = 0.5 ** k
            x_new = tuple(a + f * (b - a) for a, b in zip(x, x_full))
            try:
                r = self.evaluate(x_new, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR, hl_h,
                                  hl_l, s.idx_hpt, s.idx_lpt, inp).out.residual_max
            except OFF_MAP:
                continue
            if r < r0:
                return x_new
        return x_full

    # ----------------------------------------------------------------- steady state
    def initial_state(self, inp: EngineInputs, *, running: bool = True, tol: float = 1e-10):
        with np.errstate(all="ignore"):          # trial points off the maps are rejected anyway
            return self._initial_state(inp, running, tol)

    def _initial_state(self, inp: EngineInputs, running: bool, tol: float):
        """Steady state at this flight condition and throttle, solved directly: Newton on the six
        continuity errors, both spool accelerations, the governing control loop's error and the
        turbine loss fixed points, with the control's limiters as an active set."""
        if not running:
            raise ValueError(f"{self.p.name}: an engine at rest needs the sub-idle regimes, "
                             "which this model does not have yet")
        p = self.p
        # unknowns: x (6), n1, n2, wf, hl_hpt, hl_lpt
        # continuation from the design point (sea-level static, take-off), where the solution is
        # known exactly, to the requested condition: each intermediate steady state is the next
        # one's starting point (a path in the operating condition, not a march in time)
        # (health too: from new to the engine's)
        d_inp = engine_inputs(1.0, P_SL_PSIA * p.inlet_recovery, T_SL_DEGR, P_SL_PSIA, 0.0)
        z = list(p.x_design) + [p.n1_design_rpm, p.n2_design_rpm, p.wf_design_pph,
                                p.hl_hpt_design, p.hl_lpt_design]
        if inp == d_inp:
            return self._state_at(z, inp, "n1")
        fl, ld = inp.flight, inp.loads
        a_vec = (1.0, d_inp.flight.p2_psia, T_SL_DEGR, P_SL_PSIA, 0.0, 0.0, 0.0)
        b_vec = (inp.command.lever, fl.p2_psia, fl.t2_degR, fl.pamb_psia, fl.v0_ft_s,
                 ld.bleed_frac, ld.offtake_hp)
        try:
            z, loop = self._continued(z, "n1", a_vec, b_vec, inp, tol)
        except RuntimeError:
            # the straight path crosses a point where no steady state converges (near idle at
            # high Mach, where the governing loop changes): the flight condition first at the
            # design lever, then the lever
            mid_vec = (a_vec[0],) + b_vec[1:]
            z, loop = self._continued(z, "n1", a_vec, mid_vec, inp, 1e-8)
            z, loop = self._continued(z, loop, mid_vec, b_vec, inp, tol)
        return self._state_at(z, inp, loop)

    def _continued(self, z, loop, a_vec, b_vec, inp, tol):
        """Steady states along the straight path from the inputs a_vec to b_vec (lever, P2, T2,
        Pamb, V0, bleed, offtake; health from new to inp's), each the next one's starting point:
        (z, loop) at b_vec."""
        fl = inp.flight
        health = inp.health
        f, df = 0.0, 1.0 / 12.0
        while f < 1.0 - 1e-12:
            f_new = min(1.0, f + df)
            lev, p2, t2, pamb, v0, bleed, offtake = (a + f_new * (b - a)
                                                     for a, b in zip(a_vec, b_vec))
            h = health if health is NEW else Health(*(1.0 + f_new * (v - 1.0) for v in health))
            mid = engine_inputs(lev, p2, t2, pamb, v0, fl.mach, bleed_frac=bleed,
                                offtake_hp=offtake, health=h, on_ground=inp.command.on_ground,
                                approach=inp.command.approach)
            try:
                z, loop = self._steady_point(z, mid, loop, tol if f_new >= 1.0 else 1e-8)
            except RuntimeError:
                if df < 1.0 / 400.0:
                    raise
                df *= 0.5              # a kink or a governor change inside: shorter steps
                continue
            f = f_new
            df = min(1.0 / 12.0, df * 1.5)
        return z, loop

    def _steady_point(self, z0, inp, loop0, tol):
        """Steady state near z0 with the governing loop that the control's selection admits."""
        p = self.p
        c = p.control
        order = [loop0] + [lp for lp in c.steady_loops() if lp != loop0]
        last_err = None
        for loop in order:
            try:
                z = self._steady_solve(z0, inp, loop, tol)
            except RuntimeError as exc:
                last_err = exc
                continue
            _, ev = self._steady_residuals(z, inp, loop)
            if ev.out.n2_rpm < STEADY_N2_MIN_FRAC_OF_IDLE * c.idle_n2_pct(inp) / 100.0 \
                    * p.n2_design_rpm:
                # far below idle: a spurious root of the maps (fuel at its acceleration limit
                # with the core stalled, bypass ratio near 80): the low-speed model's domain
                last_err = RuntimeError(f"a root at N2 {ev.out.n2_pct:.1f} %, below idle")
                continue
            if c.steady_admissible(loop, inp, ev.out, p.n1_design_rpm, p.n2_design_rpm):
                return list(z), loop
        raise RuntimeError(f"{p.name}: no steady state found at {inp.describe()}"
                           + (f" ({last_err})" if last_err else ""))

    def _steady_residuals(self, z, inp, loop):
        p = self.p
        z = [float(v) for v in z]         # Python floats: an off-map trial raises, not warns
        x = tuple(z[:6])
        n1, n2, wf, hl_h, hl_l = z[6:]
        ev = self.evaluate(x, n1, n2, wf, 0.0, hl_h, hl_l, p.idx_hpt_design, p.idx_lpt_design,
                           inp, steady=True)
        o = ev.out
        r = list(ev.err) + [ev.n1dot / 1000.0, ev.n2dot / 1000.0,
                            p.control.steady_error(loop, inp, o, p.n1_design_rpm,
                                                   p.n2_design_rpm),
                            (ev.hl_hpt - hl_h) * 100.0, (ev.hl_lpt - hl_l) * 100.0]
        return np.array([float(v) for v in r]), ev      # a complex value (off map) raises here

    def _steady_solve(self, z0, inp, loop, tol):
        try:
            return newton(lambda z: self._steady_residuals(z, inp, loop)[0], z0, tol, accept=1e-7)
        except RuntimeError as exc:
            raise RuntimeError(f"{self.p.name}: {exc}") from None

    def _state_at(self, z, inp, loop):
        p = self.p
        x = tuple(float(v) for v in z[:6])
        n1, n2, wf, hl_h, hl_l = (float(v) for v in z[6:])
        ev = self.evaluate(x, n1, n2, wf, 0.0, hl_h, hl_l, p.idx_hpt_design, p.idx_lpt_design,
                           inp, steady=True)
        tm = ev.tm_steady
        jac, ev = self.jacobian(x, n1, n2, wf, tm, hl_h, hl_l, ev.idx_hpt, ev.idx_lpt, inp)
        out = ev.out._replace(passes=0)
        s = TurbofanState(n1, n2, ev.n1dot, ev.n2dot, tm, ev.qpc, hl_h, hl_l, ev.idx_hpt,
                          ev.idx_lpt, x, jac, _inverse(jac), wf, wf / out.p3_psia,
                          out.p3_psia, out.t45_degR, out, 0.0,
                          p.control.steady_trim(loop, inp, out, p.n1_design_rpm,
                                                p.n2_design_rpm))
        return s, out
