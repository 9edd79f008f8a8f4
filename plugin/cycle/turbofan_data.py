"""Loader of a turbofan engine folder, with the design-point calculation that sizes it.

The design point (sea-level static ISA take-off) is computed from the cycle choices of [design]:
component pressure ratios and efficiencies, bypass ratio and mass flow; the burner exit temperature
is found such that net thrust equals thrust_target_lbf; turbine pressure ratios follow from the
shaft power balances, nozzle areas from the flows they pass. The GEXX maps are then scaled so that
the off-design model, read at the design speeds and operating-line parameters, passes through
exactly this point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

from ..config import ConfigError, Section, load, num, nums, open_named
from ..control.fadec import TurbofanControl
from ..control.ratings import load_ratings
from ..units import BTU_S_PER_HP, P_SL_PSIA, T_SL_DEGR, degC_to_degR
from .compressor import CompressorMap
from .gas import STATION_EXIT, STATION_INLET, GasModel
from .maps import ScaledCompressor, ScaledTurbine
from .nozzle import convergent_flow, convergent_gross_thrust
from .thermo import compress, expand_ideal
from .turbine import TurbineMap
from .turbofan import LowSpeedMaps, SpeedCorrection, TurbofanEngine, TurbofanParams


@dataclass(frozen=True, slots=True)
class Design:
    thrust_target_lbf: float = num(1000, 200000)
    w2_lbm_s: float = num(10, 5000)
    bpr: float = num(0.2, 15)
    fan_pr: float = num(1.05, 3)
    fan_core_pr_ratio: float = num(0.3, 1.2)
    booster_pr: float = num(1.0, 4)
    hpc_pr: float = num(2, 30)
    fan_eff: float = num(0.6, 0.97)
    booster_eff: float = num(0.6, 0.97)
    hpc_eff: float = num(0.6, 0.97)
    hpt_eff: float = num(0.6, 0.97)
    lpt_eff: float = num(0.6, 0.97)
    n1_rpm: float = num(100, 50000)
    n2_rpm: float = num(100, 80000)
    fan_gh: float = num(-1, 1)
    booster_gh: float = num(-1, 1)
    hpc_gh: float = num(-1, 1)


@dataclass(frozen=True, slots=True)
class Losses:
    inlet_recovery: float = num(0.8, 1.0)
    fan_hub_duct_dp: float = num(0, 0.2)
    booster_duct_dp: float = num(0, 0.2)
    burner_dp: float = num(0, 0.2)
    hpt_lpt_duct_dp: float = num(0, 0.2)
    core_exhaust_dp: float = num(0, 0.2)
    bypass_duct_dp: float = num(0, 0.2)


@dataclass(frozen=True, slots=True)
class AirSystem:
    hpt_cooling_frac: float = num(0, 0.3)
    lpt_cooling_frac: float = num(0, 0.3)
    bleed_max_frac: float = num(0, 0.3)
    offtake_max_hp: float = num(0, 5000)
    offtake_design_hp: float = num(0, 5000)


@dataclass(frozen=True, slots=True)
class BurnerData:
    fuel_lhv_btu_lbm: float = num(15000, 25000)
    combustion_eff: float = num(0.8, 1.0)
    soak_h_gain: float = num(0, 1)
    soak_metal_capacity_btu_degR: float = num(1, 1e5)


@dataclass(frozen=True, slots=True)
class Nozzles:
    core_thrust_coeff: float = num(0.9, 1.0)
    bypass_thrust_coeff: float = num(0.9, 1.0)
    core_cd: float = num(0.8, 1.0)
    bypass_cd: float = num(0.8, 1.0)


@dataclass(frozen=True, slots=True)
class Shafts:
    lp_inertia_slug_ft2: float = num(1, 1e5)
    hp_inertia_slug_ft2: float = num(0.1, 1e4)
    lp_parasitic_frac: float = num(0, 0.1)
    hp_parasitic_frac: float = num(0, 0.1)


@dataclass(frozen=True, slots=True)
class Limits:
    n1_max_pct: float = num(50, 130)
    n2_max_pct: float = num(50, 130)
    egt_max_degC: float = num(300, 1500)


@dataclass(frozen=True, slots=True)
class Balance:
    passes: float = num(1, 3)            # an integer, checked by the loader
    broyden_damping: float = num(0, 1)
    jacobian_refresh_residual: float = num(1e-8, 1)
    step_limits: tuple[float, ...] = nums(6, lo=1e-3, hi=10)
    min_bpr: float = num(0.01, 10)
    min_turbine_pr: float = num(1.0001, 2)


@dataclass(frozen=True, slots=True)
class InputRangesTF:
    lever_default: float = num(0, 1)
    p2_min_psia: float = num(0.1, 100)
    p2_max_psia: float = num(0.1, 100)
    t2_min_degR: float = num(100, 1000)
    t2_max_degR: float = num(100, 1000)
    pamb_min_psia: float = num(0.1, 100)
    pamb_max_psia: float = num(0.1, 100)


@dataclass(frozen=True, slots=True)
class MapDesign:
    turbine_pr: float = num(1.1, 10)
    turbine_xnr: float = num(1, 1000)
    turbine_t_degR: float = num(500, 4000)
    reynolds_p_gain: float = num(0, 1000)
    reynolds_t2_gain: float = num(1e-6, 1)


def _turbine_pr(gas, h_in, t_in, far, eff, dh):
    """Pressure ratio at which the turbine delivers dh (bisection: monotone in PR)."""
    lo, hi = 1.0001, 40.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if eff * expand_ideal(gas, h_in, t_in, far, mid) < dh:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def design_cycle(gas, d: Design, t4: float, los: Losses, air: AirSystem, bur: BurnerData,
                 noz: Nozzles, sh: Shafts) -> dict:
    """Every station of the design point for burner exit temperature t4."""
    p2, t2, pamb = P_SL_PSIA * los.inlet_recovery, T_SL_DEGR, P_SL_PSIA
    h2 = gas.h_air(t2)
    c = {}
    pr21 = 1.0 + (d.fan_pr - 1.0) * d.fan_core_pr_ratio
    t13, h13, dh_f = compress(gas, t2, h2, d.fan_pr, d.fan_eff)
    t21, h21, dh_hub = compress(gas, t2, h2, pr21, d.fan_eff)
    w2 = d.w2_lbm_s
    w13 = w2 * d.bpr / (1.0 + d.bpr)
    w21 = w2 - w13
    p13, p24 = p2 * d.fan_pr, p2 * pr21 * (1.0 - los.fan_hub_duct_dp)
    t25, h25, dh_b = compress(gas, t21, h21, d.booster_pr, d.booster_eff)
    p26 = p24 * d.booster_pr * (1.0 - los.booster_duct_dp)
    t3, h3, dh_c = compress(gas, t25, h25, d.hpc_pr, d.hpc_eff)
    p3 = p26 * d.hpc_pr
    wc1, wc2 = air.hpt_cooling_frac * w21, air.lpt_cooling_frac * w21
    w31 = w21 - wc1 - wc2
    far = 0.02
    for _ in range(60):
        h4 = gas.h_products(t4, far)
        far = (h4 - h3) / (bur.combustion_eff * bur.fuel_lhv_btu_lbm - h4)
    wf = far * w31
    w4 = w31 + wf
    p4 = p3 * (1.0 - los.burner_dp)
    w41 = w4 + wc1
    h41 = (w4 * h4 + wc1 * h3) / w41
    far41 = wf / (w41 - wf)
    t41 = gas.t_products(h41, far41, STATION_INLET)
    pw_hpc = w21 * dh_c
    par_hp = sh.hp_parasitic_frac * pw_hpc
    pw_hpt = pw_hpc + par_hp + air.offtake_design_hp * BTU_S_PER_HP
    dh_h = pw_hpt / w41
    pr_h = _turbine_pr(gas, h41, t41, far41, d.hpt_eff, dh_h)
    w45 = w41 + wc2
    h45 = (w41 * (h41 - dh_h) + wc2 * h3) / w45
    far45 = wf / (w45 - wf)
    t45 = gas.t_products(h45, far45, STATION_EXIT)
    p45 = p4 / pr_h
    p48 = p45 * (1.0 - los.hpt_lpt_duct_dp)
    pw_fan, pw_boost = w13 * dh_f + w21 * dh_hub, w21 * dh_b
    par_lp = sh.lp_parasitic_frac * (pw_fan + pw_boost)
    dh_l = (pw_fan + pw_boost + par_lp) / w45
    pr_l = _turbine_pr(gas, h45, t45, far45, d.lpt_eff, dh_l)
    h5 = h45 - dh_l
    t5 = gas.t_products(h5, far45, STATION_EXIT)
    p5 = p48 / pr_l
    p7 = p5 * (1.0 - los.core_exhaust_dp)
    p17 = p13 * (1.0 - los.bypass_duct_dp)
    g7, g17 = gas.gamma_of_h(h5), gas.gamma_of_h(h13)
    fg_core = convergent_gross_thrust(w45, t5, p7, g7, pamb, noz.core_thrust_coeff)
    fg_byp = convergent_gross_thrust(w13, t13, p17, g17, pamb, noz.bypass_thrust_coeff)
    c.update(locals())
    return c


def load_turbofan(folder: Path, top: Section) -> TurbofanEngine:
    name = top.take_str("name")
    native_dt = top.take_float("native_dt_s", 1e-4, 0.2)
    max_step = top.take_float("max_step_s", 1e-4, 0.2)
    files = top.section("files")
    gas = GasModel.from_section(open_named(folder, files, "gas"))
    fmap = CompressorMap.from_section(open_named(folder, files, "fan_map"))
    cmap = CompressorMap.from_section(open_named(folder, files, "compressor_map"))
    tmap = TurbineMap.from_section(open_named(folder, files, "turbine_map"))
    control = TurbofanControl.from_section(open_named(folder, files, "control"))
    if files.has("ratings"):
        control = replace(control, ratings=load_ratings(open_named(folder, files, "ratings")))
    files.finish()
    sec = top.section("design")
    d = load(Design, sec)
    los = load(Losses, top.section("losses"))
    air = load(AirSystem, top.section("air_system"))
    bur = load(BurnerData, top.section("burner"))
    noz = load(Nozzles, top.section("nozzles"))
    sh = load(Shafts, top.section("shafts"))
    lim = load(Limits, top.section("limits"))
    bal = load(Balance, top.section("balance"))
    md = load(MapDesign, top.section("map_design"))
    rng = load(InputRangesTF, top.section("inputs"))
    lsm = _low_speed_maps(top.section("low_speed_maps")) if top.has("low_speed_maps") else None
    if bal.passes != int(bal.passes):
        raise ConfigError(f"{folder / 'engine.toml'}: key 'balance.passes': must be a whole number "
                          f"of passes (1, 2 or 3), got {bal.passes}")
    top.finish()
    # burner exit temperature for the target thrust (bisection: thrust rises with t4)
    lo, hi = 1800.0, 3800.0
    for _ in range(60):
        tb = 0.5 * (lo + hi)
        if _net(design_cycle(gas, d, tb, los, air, bur, noz, sh)) < d.thrust_target_lbf:
            lo = tb
        else:
            hi = tb
    c = design_cycle(gas, d, tb, los, air, bur, noz, sh)
    if abs(_net(c) / d.thrust_target_lbf - 1.0) > 1e-3 or not 1810 < tb < 3790:
        raise sec.fail("thrust_target_lbf", f"not reachable with this cycle (T4 {tb:.0f} degR)")
    th = math.sqrt
    rni = lambda p, t: p * (t + md.reynolds_p_gain) / (md.reynolds_t2_gain * t * t)  # noqa: E731
    wc = lambda w, p, t: w * th(t / T_SL_DEGR) / (p / P_SL_PSIA)                     # noqa: E731
    fan = ScaledCompressor.design(fmap, d.fan_gh, d.fan_pr, wc(c["w2"], c["p2"], c["t2"]),
                                  d.fan_eff, rni(c["p2"], c["t2"]))
    booster = ScaledCompressor.design(fmap, d.booster_gh, d.booster_pr,
                                      wc(c["w21"], c["p24"], c["t21"]), d.booster_eff,
                                      rni(c["p24"], c["t21"]))
    hpc = ScaledCompressor.design(cmap, d.hpc_gh, d.hpc_pr, wc(c["w21"], c["p26"], c["t25"]),
                                  d.hpc_eff, rni(c["p26"], c["t25"]))
    hpt, hl_h, idx_h = ScaledTurbine.design(
        tmap, md.turbine_pr, md.turbine_xnr, md.turbine_t_degR, c["pr_h"],
        d.n2_rpm / th(c["t41"]), c["t41"], c["w41"] * th(c["t41"]) / c["p4"], d.hpt_eff)
    lpt, hl_l, idx_l = ScaledTurbine.design(
        tmap, md.turbine_pr, md.turbine_xnr, md.turbine_t_degR, c["pr_l"],
        d.n1_rpm / th(c["t45"]), c["t45"], c["w45"] * th(c["t45"]) / c["p48"], d.lpt_eff)
    core_area = c["w45"] / convergent_flow(c["p7"], c["t5"], 1.0, c["pamb"], c["g7"])
    byp_area = c["w13"] / convergent_flow(c["p17"], c["t13"], 1.0, c["pamb"], c["g17"])
    summary = (("t4_degR", tb), ("thrust_lbf", _net(c)), ("wf_pph", c["wf"] * 3600.0),
               ("tsfc", c["wf"] * 3600.0 / _net(c)), ("opr", c["p3"] / c["p2"]),
               ("hpt_pr", c["pr_h"]), ("lpt_pr", c["pr_l"]), ("t41_degR", c["t41"]),
               ("t45_degR", c["t45"]), ("core_area_geometric_in2", core_area / noz.core_cd),
               ("bypass_area_geometric_in2", byp_area / noz.bypass_cd),
               ("thrust_core_lbf", c["fg_core"]), ("thrust_bypass_lbf", c["fg_byp"]))
    params = TurbofanParams(
        name=name, native_dt_s=native_dt, max_step_s=max_step, gas=gas, fan=fan,
        booster=booster, hpc=hpc, hpt=hpt, lpt=lpt,
        control=_with_limits(control, lim),
        fan_core_pr_ratio=d.fan_core_pr_ratio, reynolds_p_gain=md.reynolds_p_gain,
        reynolds_t2_gain=md.reynolds_t2_gain, inlet_recovery=los.inlet_recovery,
        fan_hub_duct_dp=los.fan_hub_duct_dp, booster_duct_dp=los.booster_duct_dp,
        burner_dp=los.burner_dp, hpt_lpt_duct_dp=los.hpt_lpt_duct_dp,
        core_exhaust_dp=los.core_exhaust_dp, bypass_duct_dp=los.bypass_duct_dp,
        hpt_cooling_frac=air.hpt_cooling_frac, lpt_cooling_frac=air.lpt_cooling_frac,
        bleed_max_frac=air.bleed_max_frac, offtake_max_hp=air.offtake_max_hp,
        fuel_lhv_btu_lbm=bur.fuel_lhv_btu_lbm, combustion_eff=bur.combustion_eff,
        soak_h_gain=bur.soak_h_gain, soak_metal_capacity_btu_degR=bur.soak_metal_capacity_btu_degR,
        core_thrust_coeff=noz.core_thrust_coeff, bypass_thrust_coeff=noz.bypass_thrust_coeff,
        core_area_in2=core_area, bypass_area_in2=byp_area,
        lp_inertia_slug_ft2=sh.lp_inertia_slug_ft2, hp_inertia_slug_ft2=sh.hp_inertia_slug_ft2,
        lp_parasitic_btu_s=c["par_lp"], hp_parasitic_btu_s=c["par_hp"],
        n1_design_rpm=d.n1_rpm, n2_design_rpm=d.n2_rpm, t21_design_degR=c["t21"],
        t25_design_degR=c["t25"],
        x_design=(d.fan_gh, d.bpr, d.booster_gh, d.hpc_gh, c["pr_h"], c["pr_l"]),
        w21_design=c["w21"], w13_design=c["w13"],
        ff_hpt_design=c["w41"] * th(c["t41"]) / c["p4"],
        ff_lpt_design=c["w45"] * th(c["t45"]) / c["p48"], w45_design=c["w45"],
        hl_hpt_design=hl_h, hl_lpt_design=hl_l, idx_hpt_design=idx_h, idx_lpt_design=idx_l,
        wf_design_pph=c["wf"] * 3600.0, balance_passes=int(bal.passes),
        broyden_damping=bal.broyden_damping,
        refresh_residual=bal.jacobian_refresh_residual, step_limits=bal.step_limits,
        independent_floors=(bal.min_bpr, bal.min_turbine_pr), lever_default=rng.lever_default,
        input_ranges=(
            rng.p2_min_psia, rng.p2_max_psia, rng.t2_min_degR, rng.t2_max_degR, rng.pamb_min_psia,
            rng.pamb_max_psia), design_summary=summary, low_speed_maps=lsm,
        duct_q_design=tuple(w * th(t) / p for w, t, p in (
            (c["w21"], c["t21"], c["p2"] * c["pr21"]), (c["w21"], c["t25"], c["p24"] * d.booster_pr),
            (c["w31"], c["t3"], c["p3"]), (c["w45"], c["t45"], c["p45"]),
            (c["w45"], c["t5"], c["p5"]), (c["w13"], c["t13"], c["p13"]))))
    return TurbofanEngine(params)


def _low_speed_maps(sec: Section) -> LowSpeedMaps:
    """[low_speed_maps]: per component (fan, booster, hpc, hpt, lpt; each optional) the knots
    speed_pct (its spool's corrected speed, ascending) and the flow and eff multipliers there,
    which reach 1 at the last knot."""
    given = {}
    for name in LowSpeedMaps._fields:
        if not sec.has(name):
            continue
        c = sec.section(name)
        xs = c.take_floats("speed_pct", min_len=2, lo=0.0, hi=150.0)
        fl = c.take_floats("flow", n=len(xs), lo=0.05, hi=5.0)
        ef = c.take_floats("eff", n=len(xs), lo=0.05, hi=2.0)
        c.finish()
        if any(b <= a for a, b in zip(xs, xs[1:])):
            raise sec.fail(f"{name}.speed_pct", "must be strictly ascending")
        if fl[-1] != 1.0 or ef[-1] != 1.0:
            raise sec.fail(name, "flow and eff must be 1 at the last knot (the maps as scaled "
                           "above it, where the design point is)")
        given[name] = SpeedCorrection(tuple(xs), tuple(fl), tuple(ef))
    sec.finish()
    return LowSpeedMaps(**given)


def _net(c: dict) -> float:
    return c["fg_core"] + c["fg_byp"]


def _with_limits(control: TurbofanControl, lim: Limits) -> TurbofanControl:
    """The red lines of engine.toml are the control's limiter set points."""
    from dataclasses import replace
    return replace(control, n1_max_pct=lim.n1_max_pct, n2_max_pct=lim.n2_max_pct,
                   egt_max_degR=degC_to_degR(lim.egt_max_degC))
