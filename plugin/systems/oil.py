"""Oil system of one engine (gearbox-driven pump, jets and bearings, filter with bypass valve,
tank and scavenge, heat balance with the fuel-oil heat exchanger and an air-oil cooler).

Contract (fixed: plugin/installed.py calls exactly this):
    load_oil(engine_dir: Path) -> OilParams | None      # engines/<name>/oil.toml; None: no file
    initial_state(p, inp: OilInputs, *, running: bool) -> OilState
    step(p, state, inp: OilInputs, dt_s) -> (OilState, OilOutputs)

The physics, in the order of a step:
- oil viscosity from its temperature (Walther's law, ASTM D341, through two points of the oil's
  specification);
- a positive-displacement pump on the gearbox: flow proportional to N2 (times its health and the
  share of liquid at its pickup); full flow, no regulating valve: the jets and bearings are the
  restriction (orifices, dp ~ flow^2, and passages, dp ~ viscosity x flow), so pressure rises with
  N2 and cold oil reads high; a pressure-limiting valve at the pump outlet spills only in a very
  cold start;
- the main filter in series (laminar through its media: dp ~ viscosity x flow / open area) with a
  bypass valve in parallel and the impending-bypass dp switch (hysteresis);
- a lumped oil mass (tank, lines, coolers) heated by the bearings and gears (viscous drag,
  Palmgren, windage, and the thrust bearing's load) and cooled by the fuel-oil heat exchanger
  (fuel flow the sink), an air-oil cooler (air flow with N1) and the nacelle; integrated with the
  exact solution of the linear heat balance over the step; a distressed bearing's heat
  (extra_heat_btu_s, a malfunction) adds to the bearings';
- the tank: oil held outside it (lines filled, oil in transit through sumps and gearbox, growing
  with the flow: gulping) lags its target, filling with the pump and draining back after
  shutdown; thermal expansion; consumption and leaks drain the inventory.
Hydraulics use the state at the step's start (the temperature moves over minutes); temperature and
quantity are reported at its end. `lit` is not used: the oil sees the spools, the fuel and the load.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from ..config import load, num, open_section
from ..units import DEGR_PER_K, S_PER_H, degC_to_degR

S_PER_MIN = 60.0
QT_PER_GAL = 4.0
CR_BALANCED = 1e-6               # exchanger streams this close in capacity: the balanced formula


class OilInputs(NamedTuple):
    n1_pct: float
    n2_pct: float
    fuel_flow_pph: float          # the heat sink of the fuel-oil heat exchanger
    fuel_temp_degR: float         # fuel at the heat exchanger inlet (the tank's: ambient soak)
    air_temp_degR: float          # engine-face total temperature: the air-oil cooler's air, soak
    thrust_norm: float            # net thrust / rated take-off thrust (bearing load), >= 0
    lit: bool
    # malfunction hooks (issue 14), neutral by default
    leak_qt_per_min: float = 0.0
    pump_health: float = 1.0      # 1 new, 0 no delivery
    filter_clog: float = 0.0      # 0 clean, 1 blocked
    extra_heat_btu_s: float = 0.0  # a distressed bearing's heat into the oil (with the bearings')


class OilOutputs(NamedTuple):
    pressure_psid: float          # oil pressure above the sump (what the transmitter reads)
    temperature_degR: float       # at the supply pump inlet (the limit's station)
    quantity_qt: float            # in the tank
    filter_dp_psid: float
    filter_bypass: bool           # impending bypass (the differential-pressure switch)
    pump_air: bool                # the tank is below the pickup: the pump draws air
    heat_btu_s: float             # heat into the oil from bearings and gears


class OilState(NamedTuple):
    temperature_degR: float       # the lumped oil mass (tank, lines, coolers)
    inventory_qt: float           # all the oil in the system, as its volume at the service
                                  # temperature (consumption and leaks take from it)
    held_qt: float                # oil outside the tank: lines, sumps, gearbox (gulping)
    bypass_indicated: bool        # the filter's impending-bypass switch (latched with hysteresis)


# ------------------------------------------------------------------------------------ data
@dataclass(frozen=True, slots=True)
class FluidData:
    t_cold_degC: float = num(-20.0, 80.0)
    nu_cold_cSt: float = num(1.0, 1e4)
    t_hot_degC: float = num(50.0, 200.0)
    nu_hot_cSt: float = num(0.5, 100.0)
    walther_offset_cSt: float = num(0.5, 1.0)
    pour_point_degC: float = num(-80.0, 0.0)
    density_lbm_per_qt: float = num(1.0, 3.0)
    cp_btu_lbm_degR: float = num(0.2, 1.0)
    expansion_per_degR: float = num(0.0, 2e-3)
    service_degC: float = num(-60.0, 60.0)


@dataclass(frozen=True, slots=True)
class PumpData:
    rated_flow_gpm: float = num(0.1, 200.0)
    relief_psid: float = num(10.0, 2000.0)


@dataclass(frozen=True, slots=True)
class JetsData:
    orifice_psid: float = num(0.1, 500.0)
    passage_psid: float = num(0.0, 500.0)


@dataclass(frozen=True, slots=True)
class FilterData:
    clean_dp_psid: float = num(0.01, 100.0)
    bypass_crack_psid: float = num(1.0, 200.0)
    bypass_full_flow_psid: float = num(0.1, 200.0)
    switch_on_psid: float = num(1.0, 200.0)
    switch_off_psid: float = num(0.5, 200.0)


@dataclass(frozen=True, slots=True)
class TankData:
    serviced_qt: float = num(0.5, 200.0)
    lines_qt: float = num(0.0, 50.0)
    lines_full_flow_frac: float = num(0.01, 1.0)
    transit_qt: float = num(0.0, 50.0)
    fill_tau_s: float = num(0.1, 600.0)
    drain_tau_s: float = num(0.1, 3600.0)
    pickup_qt: float = num(0.0, 50.0)
    pickup_dry_qt: float = num(0.0, 50.0)
    consumption_qt_per_h: float = num(0.0, 5.0)


@dataclass(frozen=True, slots=True)
class HeatData:
    hp_viscous_btu_s: float = num(0.0, 2000.0)
    lp_viscous_btu_s: float = num(0.0, 2000.0)
    viscous_speed_exponent: float = num(1.0, 3.0)
    viscous_nu_exponent: float = num(0.0, 1.0)
    viscous_nu_ratio_max: float = num(1.0, 1e4)
    hp_windage_btu_s: float = num(0.0, 2000.0)
    lp_windage_btu_s: float = num(0.0, 2000.0)
    windage_speed_exponent: float = num(1.0, 4.0)
    thrust_bearing_btu_s: float = num(0.0, 2000.0)
    metal_btu_per_degR: float = num(0.1, 1000.0)     # > 0: an emptied system keeps a mass
    nacelle_btu_s_degR: float = num(1e-4, 10.0)


@dataclass(frozen=True, slots=True)
class FuelCoolerData:
    ua_btu_s_degR: float = num(0.0, 100.0)
    fuel_cp_btu_lbm_degR: float = num(0.2, 1.0)


@dataclass(frozen=True, slots=True)
class AirCoolerData:
    ua_btu_s_degR: float = num(0.0, 100.0)
    ua_speed_exponent: float = num(0.0, 2.0)
    air_flow_lbm_s: float = num(0.0, 1000.0)
    air_cp_btu_lbm_degR: float = num(0.2, 0.3)


@dataclass(frozen=True, slots=True)
class OilParams:
    """What a step needs, flat (the data records above, plus what is derived from them)."""
    data: tuple                   # the records as loaded (fluid, pump, jets, filter, tank, heat,
                                  # fuel_cooler, air_oil_cooler), for reference
    walther_a: float              # log10 log10(nu + offset) = a - b log10(T_K)
    walther_b: float
    walther_offset_cSt: float
    nu_ref_cSt: float             # the hot specification point: the figures below are quoted at it
    pour_point_degR: float
    expansion_per_degR: float
    service_degR: float
    heat_capacity_btu_per_qt_degR: float
    metal_btu_per_degR: float
    orifice_psid: float           # jets and bearings at rated flow: orifices (~ x^2) ...
    passage_psid: float           # ... and passages (~ nu x) at nu_ref
    relief_psid: float
    filter_clean_psid: float
    bypass_crack_psid: float
    bypass_g: float               # bypass valve conductance, rated-flow fractions per psid
    switch_on_psid: float
    switch_off_psid: float
    serviced_qt: float
    lines_qt: float
    lines_full_flow_frac: float
    transit_qt: float
    fill_tau_s: float
    drain_tau_s: float
    pickup_dry_qt: float
    pickup_per_qt: float          # 1 / (pickup - pickup_dry)
    consumption_qt_per_s: float   # at 100 % N2
    hp_viscous_btu_s: float
    lp_viscous_btu_s: float
    viscous_speed_exponent: float
    viscous_nu_exponent: float
    viscous_nu_ratio_max: float
    hp_windage_btu_s: float
    lp_windage_btu_s: float
    windage_speed_exponent: float
    thrust_bearing_btu_s: float
    nacelle_btu_s_degR: float
    c_oil_rated_btu_s_degR: float  # capacity rate of the rated pump flow
    foc_ua_btu_s_degR: float
    c_fuel_btu_s_degR_per_pph: float
    aoc_ua_btu_s_degR: float
    aoc_ua_speed_exponent: float
    c_air_rated_btu_s_degR: float  # the cooler's air at 100 % N1


def load_oil(engine_dir: Path) -> OilParams | None:
    """engines/<name>/oil.toml, or None when the engine has none."""
    path = Path(engine_dir) / "oil.toml"
    if not path.is_file():
        return None
    top = open_section(path)
    fs, ps, fis, ts = (top.section(k) for k in ("fluid", "pump", "filter", "tank"))
    fl = load(FluidData, fs)
    pump = load(PumpData, ps)
    jets = load(JetsData, top.section("jets"))
    filt = load(FilterData, fis)
    tank = load(TankData, ts)
    heat = load(HeatData, top.section("heat"))
    foc = load(FuelCoolerData, top.section("fuel_cooler"))
    aoc = load(AirCoolerData, top.section("air_oil_cooler"))
    top.finish()
    if fl.t_hot_degC <= fl.t_cold_degC:
        raise fs.fail("t_hot_degC", "must be above t_cold_degC")
    if fl.nu_hot_cSt >= fl.nu_cold_cSt:
        raise fs.fail("nu_hot_cSt", "must be below nu_cold_cSt (viscosity falls with temperature)")
    if fl.pour_point_degC >= fl.t_cold_degC:
        raise fs.fail("pour_point_degC", "must be below t_cold_degC")
    if filt.switch_off_psid >= filt.switch_on_psid:
        raise fis.fail("switch_off_psid", "must be below switch_on_psid (hysteresis)")
    if pump.relief_psid <= filt.bypass_crack_psid:
        raise ps.fail("relief_psid", "must be above filter.bypass_crack_psid")
    if tank.pickup_dry_qt >= tank.pickup_qt:
        raise ts.fail("pickup_dry_qt", "must be below pickup_qt")
    if tank.pickup_qt + tank.lines_qt + tank.transit_qt >= tank.serviced_qt:
        raise ts.fail("serviced_qt", "must exceed pickup_qt + lines_qt + transit_qt")
    a, b = walther_constants(fl)
    return OilParams(
        data=(fl, pump, jets, filt, tank, heat, foc, aoc),
        walther_a=a, walther_b=b, walther_offset_cSt=fl.walther_offset_cSt,
        nu_ref_cSt=fl.nu_hot_cSt, pour_point_degR=degC_to_degR(fl.pour_point_degC),
        expansion_per_degR=fl.expansion_per_degR, service_degR=degC_to_degR(fl.service_degC),
        heat_capacity_btu_per_qt_degR=fl.density_lbm_per_qt * fl.cp_btu_lbm_degR,
        metal_btu_per_degR=heat.metal_btu_per_degR,
        orifice_psid=jets.orifice_psid, passage_psid=jets.passage_psid,
        relief_psid=pump.relief_psid, filter_clean_psid=filt.clean_dp_psid,
        bypass_crack_psid=filt.bypass_crack_psid, bypass_g=1.0 / filt.bypass_full_flow_psid,
        switch_on_psid=filt.switch_on_psid, switch_off_psid=filt.switch_off_psid,
        serviced_qt=tank.serviced_qt, lines_qt=tank.lines_qt,
        lines_full_flow_frac=tank.lines_full_flow_frac, transit_qt=tank.transit_qt,
        fill_tau_s=tank.fill_tau_s, drain_tau_s=tank.drain_tau_s,
        pickup_dry_qt=tank.pickup_dry_qt, pickup_per_qt=1.0 / (tank.pickup_qt - tank.pickup_dry_qt),
        consumption_qt_per_s=tank.consumption_qt_per_h / S_PER_H,
        hp_viscous_btu_s=heat.hp_viscous_btu_s, lp_viscous_btu_s=heat.lp_viscous_btu_s,
        viscous_speed_exponent=heat.viscous_speed_exponent,
        viscous_nu_exponent=heat.viscous_nu_exponent,
        viscous_nu_ratio_max=heat.viscous_nu_ratio_max,
        hp_windage_btu_s=heat.hp_windage_btu_s, lp_windage_btu_s=heat.lp_windage_btu_s,
        windage_speed_exponent=heat.windage_speed_exponent,
        thrust_bearing_btu_s=heat.thrust_bearing_btu_s,
        nacelle_btu_s_degR=heat.nacelle_btu_s_degR,
        c_oil_rated_btu_s_degR=(pump.rated_flow_gpm * QT_PER_GAL / S_PER_MIN
                                * fl.density_lbm_per_qt * fl.cp_btu_lbm_degR),
        foc_ua_btu_s_degR=foc.ua_btu_s_degR,
        c_fuel_btu_s_degR_per_pph=foc.fuel_cp_btu_lbm_degR / S_PER_H,
        aoc_ua_btu_s_degR=aoc.ua_btu_s_degR, aoc_ua_speed_exponent=aoc.ua_speed_exponent,
        c_air_rated_btu_s_degR=aoc.air_flow_lbm_s * aoc.air_cp_btu_lbm_degR)


# ------------------------------------------------------------------------------------ physics
def walther_constants(f: FluidData) -> tuple[float, float]:
    """Walther's law (ASTM D341) through the oil's two specified viscosities."""
    def ll(nu: float) -> float:
        return math.log10(math.log10(nu + f.walther_offset_cSt))
    x1 = math.log10(degC_to_degR(f.t_cold_degC) / DEGR_PER_K)
    x2 = math.log10(degC_to_degR(f.t_hot_degC) / DEGR_PER_K)
    b = (ll(f.nu_cold_cSt) - ll(f.nu_hot_cSt)) / (x2 - x1)
    return ll(f.nu_cold_cSt) + b * x1, b


def viscosity_cSt(p: OilParams, t_degR: float) -> float:
    """Kinematic viscosity (Walther); held at its pour-point value below the pour point."""
    t_k = (t_degR if t_degR > p.pour_point_degR else p.pour_point_degR) / DEGR_PER_K
    return 10.0 ** (10.0 ** (p.walther_a - p.walther_b * math.log10(t_k))) - p.walther_offset_cSt


def exchanger_btu_s_degR(ua: float, c_a: float, c_b: float) -> float:
    """Counterflow heat exchanger (epsilon-NTU): effectiveness x the smaller capacity rate, the
    heat it moves per degree between its two inlets."""
    if c_a <= 0.0 or c_b <= 0.0 or ua <= 0.0:
        return 0.0
    c_min, c_max = (c_a, c_b) if c_a < c_b else (c_b, c_a)
    ntu = ua / c_min
    cr = c_min / c_max
    if cr > 1.0 - CR_BALANCED:
        return c_min * ntu / (1.0 + ntu)
    e = math.exp(-ntu * (1.0 - cr))
    return c_min * (1.0 - e) / (1.0 - cr * e)


def _limited_flow(p: OilParams, a: float, g_e: float) -> tuple[float, float]:
    """The pump-outlet limiting valve spills back to the pump inlet: the flow x the jets get, and
    the filter dp, where jets (orifice x^2 + a x) and filter (s x + c, its branch at the
    solution) need exactly the valve's setting."""
    b, crack, relief = p.orifice_psid, p.bypass_crack_psid, p.relief_psid
    xk = g_e * crack                      # the flow at which the filter's bypass cracks
    if (b * xk + a) * xk + crack >= relief:
        s, c = 1.0 / g_e, 0.0
    else:
        s = 1.0 / (g_e + p.bypass_g)
        c = p.bypass_g * crack * s
    k = a + s
    x = 2.0 * (relief - c) / (k + math.sqrt(k * k + 4.0 * b * (relief - c)))
    return x, s * x + c


def _rates(p: OilParams, s: OilState, inp: OilInputs):
    """Everything a step needs from the state at its start and the inputs:
    (jet pressure psid, filter dp psid, liquid share at the pickup, bearing heat Btu/s, total
    conductance Btu/(s degR), steady temperature degR, held-oil target qt)."""
    n1 = inp.n1_pct * 0.01 if inp.n1_pct > 0.0 else 0.0
    n2 = inp.n2_pct * 0.01 if inp.n2_pct > 0.0 else 0.0
    t = s.temperature_degR
    nu = viscosity_cSt(p, t) / p.nu_ref_cSt
    # the tank and the pump's pickup
    tank = s.inventory_qt * (1.0 + p.expansion_per_degR * (t - p.service_degR)) - s.held_qt
    share = (tank - p.pickup_dry_qt) * p.pickup_per_qt
    share = 0.0 if share < 0.0 else (1.0 if share > 1.0 else share)
    # positive-displacement pump: flow (fraction of rated) with N2, health and liquid share
    health = inp.pump_health
    x = n2 * share * (0.0 if health < 0.0 else (1.0 if health > 1.0 else health))
    # filter element (laminar: dp ~ nu x / open area) with its bypass valve in parallel
    clog = inp.filter_clog
    g_e = (1.0 - (0.0 if clog < 0.0 else (1.0 if clog > 1.0 else clog))) / (
        p.filter_clean_psid * nu)
    crack = p.bypass_crack_psid
    if x <= g_e * crack:
        dp = x / g_e if x > 0.0 else 0.0
    else:
        dp = (x + p.bypass_g * crack) / (g_e + p.bypass_g)
    # jets and bearings, the restriction of the full-flow system (psid above the sump)
    a = p.passage_psid * nu
    pj = (p.orifice_psid * x + a) * x
    if pj + dp > p.relief_psid:
        x, dp = _limited_flow(p, a, g_e)
        pj = (p.orifice_psid * x + a) * x
    # heat from bearings and gears: viscous drag (Palmgren, torque ~ (nu n)^(2/3)), windage and
    # churning (~ n^3), the thrust bearing's load friction (~ load x n)
    v = (nu if nu < p.viscous_nu_ratio_max else p.viscous_nu_ratio_max) ** p.viscous_nu_exponent
    e, w = p.viscous_speed_exponent, p.windage_speed_exponent
    thrust = inp.thrust_norm if inp.thrust_norm > 0.0 else 0.0
    q = (v * (p.hp_viscous_btu_s * n2 ** e + p.lp_viscous_btu_s * n1 ** e)
         + p.hp_windage_btu_s * n2 ** w + p.lp_windage_btu_s * n1 ** w
         + p.thrust_bearing_btu_s * thrust * n1)
    if inp.extra_heat_btu_s > 0.0:            # a distressed bearing (malfunction)
        q += inp.extra_heat_btu_s
    # sinks: fuel-oil exchanger (the burned fuel), air-oil cooler (fan air ~ N1), nacelle
    c_oil = x * p.c_oil_rated_btu_s_degR
    wf = inp.fuel_flow_pph if inp.fuel_flow_pph > 0.0 else 0.0
    g_f = exchanger_btu_s_degR(p.foc_ua_btu_s_degR, wf * p.c_fuel_btu_s_degR_per_pph, c_oil)
    g_a = exchanger_btu_s_degR(p.aoc_ua_btu_s_degR * n1 ** p.aoc_ua_speed_exponent,
                               p.c_air_rated_btu_s_degR * n1, c_oil) + p.nacelle_btu_s_degR
    g = g_f + g_a
    t_ss = (q + g_f * inp.fuel_temp_degR + g_a * inp.air_temp_degR) / g
    # oil held outside the tank, settled: lines full above a small flow, transit with the flow
    lf = x / p.lines_full_flow_frac
    held = p.lines_qt * (lf if lf < 1.0 else 1.0) + p.transit_qt * x
    return pj, dp, share, q, g, t_ss, held


# ------------------------------------------------------------------------------------ model
def initial_state(p: OilParams, inp: OilInputs, *, running: bool) -> OilState:
    """running: settled at inp (temperature at its steady heat balance, the tank after gulping);
    else soaked at the air temperature, everything in the tank (serviced quantity)."""
    s = OilState(inp.air_temp_degR, p.serviced_qt, 0.0, False)
    if not running:
        return s
    for _ in range(3):            # the held oil and the tank's level settle together (pickup)
        # steady heat balance, by bisection on t_ss(T) - T (falls with T: the oil thins, its drag
        # falls): between the coldest sink and the steady temperature seen from there
        lo = min(inp.fuel_temp_degR, inp.air_temp_degR)
        hi = max(_rates(p, s._replace(temperature_degR=lo), inp)[5], lo)
        for _ in range(50):
            tm = 0.5 * (lo + hi)
            if _rates(p, s._replace(temperature_degR=tm), inp)[5] > tm:
                lo = tm
            else:
                hi = tm
        s = s._replace(temperature_degR=0.5 * (lo + hi))
        r = _rates(p, s, inp)
        s = s._replace(held_qt=r[6], bypass_indicated=r[1] >= p.switch_on_psid)
    return s


def step(p: OilParams, state: OilState, inp: OilInputs, dt_s: float
         ) -> tuple[OilState, OilOutputs]:
    pj, dp, share, q, g, t_ss, target = _rates(p, state, inp)
    # the impending-bypass switch, with its hysteresis
    bypass = dp >= p.switch_on_psid or (state.bypass_indicated and dp > p.switch_off_psid)
    # heat balance of the lumped oil: exact over the step for its heat and conductances
    inv0 = state.inventory_qt
    cap = inv0 * p.heat_capacity_btu_per_qt_degR + p.metal_btu_per_degR
    t = t_ss + (state.temperature_degR - t_ss) * math.exp(-g * dt_s / cap)
    # inventory: consumption with speed, leaks; the oil held outside the tank lags its target
    # (the pump fills the sumps, they drain back after shutdown)
    n2 = inp.n2_pct if inp.n2_pct > 0.0 else 0.0
    leak = inp.leak_qt_per_min if inp.leak_qt_per_min > 0.0 else 0.0
    inv = inv0 - (p.consumption_qt_per_s * n2 * 0.01 + leak / S_PER_MIN) * dt_s
    if inv < 0.0:
        inv = 0.0
    h0 = state.held_qt
    held = target + (h0 - target) * math.exp(-dt_s / (p.fill_tau_s if target > h0
                                                        else p.drain_tau_s))
    expanded = inv * (1.0 + p.expansion_per_degR * (t - p.service_degR))
    if held > expanded:           # the tank ran dry: what is held is all there is
        held = expanded
    return (OilState(t, inv, held, bypass),
            OilOutputs(pj, t, expanded - held, dp, bypass, share < 1.0, q))
