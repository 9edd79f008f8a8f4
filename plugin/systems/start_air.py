"""Start air: the pneumatic duct (APU bleed, ground cart, cross-bleed from running engines), each
engine's start valve and its air-turbine starter's thermal state and duty-cycle limit.

Contract (fixed: plugin/installed.py and plugin/propulsion.py call exactly this):
    load_start_air(engine_dir: Path) -> StartAirParams       # start_air.toml (required)
    duct_pressure_psig(p, inp: DuctInputs) -> float           # aircraft-wide, once per frame
    initial_valve(p, *, running: bool, t_degR: float) -> ValveState
    step_valve(p, state, inp: ValveInputs, dt_s) -> (ValveState, ValveOutputs)
The duct is one manifold for the aircraft (propulsion computes it once per frame with the first
engine's parameters); each engine has its valve and starter.

The physics:
- every source is a pressure behind an internal restriction: it delivers its no-flow pressure p0
  less R W^2 for the flow W it gives (an orifice-like loss; R = p0 / capacity^2, the capacity being
  the flow at which nothing would be left). The starters' turbine nozzles draw a flow proportional
  to the duct pressure (starter_demand x the flow of one starter at the duct pressure), so the
  delivered pressure solves p = p0 - R (k p)^2: two starters on one source, or a source of small
  capacity (a donor engine at idle), give a lower pressure. Check valves: the strongest source
  sets the duct pressure.
- APU: a no-flow pressure falling with the ambient pressure, and no bleed above its altitude
  limit (a minimum ambient pressure). Ground cart: only at rest on the ground. Cross-bleed: a
  running donor with its engine-bleed command gives a fraction of its compressor delivery
  pressure above ambient, its capacity proportional to P3 (a choked bleed port), through a
  pressure-regulating valve.
- the start valve slews open and closed at constant rates (a motor- or pneumatically-driven
  butterfly); the starter's turbine inlet is ambient plus the opening times the duct pressure.
- the starter's lumped temperature is first-order: toward ambient + rise x (air passed relative to
  a normal start) with the heating time constant while air flows, toward ambient with the (slower,
  natural convection) cooling one otherwise. Above the limit temperature the duty cycle is
  exceeded (latched until it cools below the reset temperature) and the torque falls with the
  excess temperature.
- a start valve stuck open (issue 14) opens when commanded and will not close: past cut-out the
  starter's clutch overruns and its turbine, unloaded, overspeeds on the duct's air. Above the
  overspeed N2 the time at a normal start's air (the opening x duct pressure / the reference
  pressure, accumulated over the steps; it restarts from zero when the condition lapses) reaches
  [overspeed] time_s and the starter fails, latched: no torque from then on (as the
  starter_failed input), ValveOutputs.starter_failed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from ..config import load, num, open_section


class DuctInputs(NamedTuple):
    pamb_psia: float
    apu_bleed: bool               # pneumatic/apu-bleed-cmd
    ground_air: bool              # pneumatic/ground-air-cmd (effective only at rest on the ground)
    at_rest_on_ground: bool
    donor_bleed: tuple            # per engine: pneumatic/engine-bleed-cmd[i] (bool)
    donor_p3_psia: tuple          # per engine: its compressor delivery pressure
    donor_running: tuple          # per engine: lit and at or above idle
    starter_demand: float         # sum over engines of their start valves' opening (0..1 each)


class ValveInputs(NamedTuple):
    cmd_open: bool                # the starter switch held and the engine not past cut-out
    duct_psig: float
    pamb_psia: float
    n2_pct: float
    t_degR: float                 # ambient (the starter's cooling sink)
    stuck_open: bool = False      # malfunction hook (issue 14)
    starter_failed: bool = False  # malfunction hook (issue 14)


class ValveOutputs(NamedTuple):
    valve_open_norm: float        # 0 closed .. 1 open
    supply_psia: float            # the starter turbine's inlet pressure (the engine model's
                                  # Supply.start_air_psia): ambient when closed
    starter_temp_degR: float
    duty_exceeded: bool           # the starter is past its duty-cycle limit (torque suffers)
    torque_factor: float          # 1 normal; < 1 once overheated (applied to supply above ambient)
    starter_failed: bool = False  # the starter burst from overspeed (latched in ValveState)


class ValveState(NamedTuple):
    open_norm: float              # the valve's opening, 0..1
    temp_degR: float              # the starter's lumped (bearing and oil) temperature
    exceeded: bool                # duty-cycle limit exceeded (latched until reset_degR)
    overspeed_s: float = 0.0      # time at a normal start's air above the overspeed N2
    failed: bool = False          # the starter failed from overspeed (latched)


# ------------------------------------------------------------------------------------ data
@dataclass(frozen=True, slots=True)
class ApuSource:
    pressure_sl_psig: float = num(0.0, 100.0)      # no-flow pressure at ref_pamb_psia
    ref_pamb_psia: float = num(5.0, 16.0)
    psig_per_psia: float = num(0.0, 10.0)          # no-flow pressure lost per psi of pamb lost
    min_pamb_psia: float = num(0.0, 16.0)          # no APU bleed below this ambient pressure
    flow_capacity_lbm_s: float = num(1e-3, 1000.0)


@dataclass(frozen=True, slots=True)
class CartSource:
    pressure_psig: float = num(0.0, 100.0)
    flow_capacity_lbm_s: float = num(1e-3, 1000.0)


@dataclass(frozen=True, slots=True)
class CrossBleedSource:
    port_frac: float = num(0.0, 1.0)               # of the donor's (P3 - pamb) at the duct
    regulated_psig: float = num(1.0, 200.0)        # the pressure-regulating valve's setting
    capacity_lbm_s_per_psia: float = num(1e-5, 10.0)   # the port's capacity per psia of P3


@dataclass(frozen=True, slots=True)
class StarterAir:
    ref_psig: float = num(1.0, 200.0)              # duct pressure of a normal start
    flow_ref_lbm_s: float = num(1e-3, 100.0)       # one starter's air at ref_psig


@dataclass(frozen=True, slots=True)
class ValveData:
    open_s: float = num(0.01, 30.0)                # closed to open
    close_s: float = num(0.01, 30.0)               # open to closed


@dataclass(frozen=True, slots=True)
class StarterThermal:
    heat_tau_s: float = num(1.0, 1e5)              # while air flows through the starter
    cool_tau_s: float = num(1.0, 1e5)              # valve closed
    rise_degR: float = num(1.0, 5000.0)            # equilibrium rise above ambient, normal air
    limit_degR: float = num(300.0, 5000.0)         # duty cycle exceeded above this
    reset_degR: float = num(300.0, 5000.0)         # ... until cooled below this
    torque_span_degR: float = num(1.0, 5000.0)     # torque lost from reset_degR to zero over this


@dataclass(frozen=True, slots=True)
class StarterOverspeed:
    n2_pct: float = num(1.0, 150.0)                # above it an open valve overspeeds the starter
    time_s: float = num(0.1, 3600.0)               # at a normal start's air, until it fails


@dataclass(frozen=True, slots=True)
class StartAirParams:
    apu: ApuSource
    ground_cart: CartSource
    cross_bleed: CrossBleedSource
    starter: StarterAir
    valve: ValveData
    thermal: StarterThermal
    overspeed: StarterOverspeed


def load_start_air(engine_dir: Path) -> StartAirParams:
    """The engine folder's start_air.toml (required): ConfigError naming the file and key."""
    top = open_section(Path(engine_dir) / "start_air.toml")
    th_s = top.section("thermal")
    th = load(StarterThermal, th_s)
    if not th.reset_degR < th.limit_degR:
        raise th_s.fail("reset_degR", f"{th.reset_degR} must be below limit_degR "
                        f"{th.limit_degR} (the duty-cycle flag's hysteresis)")
    p = StartAirParams(load(ApuSource, top.section("apu")),
                       load(CartSource, top.section("ground_cart")),
                       load(CrossBleedSource, top.section("cross_bleed")),
                       load(StarterAir, top.section("starter")),
                       load(ValveData, top.section("valve")), th,
                       load(StarterOverspeed, top.section("overspeed")))
    top.finish()
    return p


# ------------------------------------------------------------------------------------ duct
def _delivered_psig(p0_psig: float, capacity_lbm_s: float, k_lbm_s_psi: float) -> float:
    """A source of no-flow pressure p0 behind an orifice-like loss (p0 - R W^2, R = p0/cap^2)
    feeding starters that draw W = k p: the root of p = p0 - R (k p)^2."""
    if p0_psig <= 0.0:
        return 0.0
    a = k_lbm_s_psi * p0_psig / capacity_lbm_s
    return 2.0 * p0_psig / (1.0 + math.sqrt(1.0 + 4.0 * a * a))


def duct_pressure_psig(p: StartAirParams, inp: DuctInputs) -> float:
    """The start-air duct's pressure: the strongest of the open sources under the starters'
    demand (check valves), 0 with none."""
    return duct_supply(p, inp)[0]


def duct_supply(p: StartAirParams, inp: DuctInputs) -> tuple[float, int, float]:
    """(duct pressure psig, the source that sets it: the index of the donor engine, or -1 for
    the APU, the cart or none, the starters' air flow lbm/s drawn from it)."""
    pamb = inp.pamb_psia
    k = inp.starter_demand * p.starter.flow_ref_lbm_s / p.starter.ref_psig
    best, source = 0.0, -1
    apu = p.apu
    if inp.apu_bleed and pamb >= apu.min_pamb_psia:
        p0 = apu.pressure_sl_psig - apu.psig_per_psia * (apu.ref_pamb_psia - pamb)
        best = _delivered_psig(p0, apu.flow_capacity_lbm_s, k)
    if inp.ground_air and inp.at_rest_on_ground:
        cart = p.ground_cart
        best = max(best, _delivered_psig(cart.pressure_psig, cart.flow_capacity_lbm_s, k))
    xb = p.cross_bleed
    for i, (bleed, p3, running) in enumerate(zip(inp.donor_bleed, inp.donor_p3_psia,
                                                 inp.donor_running)):
        if bleed and running and p3 > pamb:
            pu = _delivered_psig(xb.port_frac * (p3 - pamb), xb.capacity_lbm_s_per_psia * p3, k)
            pu = min(xb.regulated_psig, pu)                # the regulating valve
            if pu > best:
                best, source = pu, i
    return best, source, k * best


# ------------------------------------------------------------------------- valve and starter
def initial_valve(p: StartAirParams, *, running: bool, t_degR: float) -> ValveState:
    """Valve closed (a running engine is past cut-out), the starter soaked at ambient."""
    return ValveState(0.0, t_degR, False)


def _torque_factor(th: StarterThermal, temp_degR: float, exceeded: bool) -> float:
    if not exceeded:
        return 1.0
    f = 1.0 - (temp_degR - th.reset_degR) / th.torque_span_degR
    return 0.0 if f < 0.0 else (1.0 if f > 1.0 else f)


def step_valve(p: StartAirParams, state: ValveState, inp: ValveInputs, dt_s: float):
    """One step of the start valve (constant-rate travel; stuck_open: it opens but will not
    close), the starter's temperature and duty-cycle flag, and its overspeed failure."""
    v = p.valve
    x = state.open_norm
    if inp.cmd_open:
        x = min(1.0, x + dt_s / v.open_s)
    elif not inp.stuck_open:
        x = max(0.0, x - dt_s / v.close_s)
    duct = inp.duct_psig if inp.duct_psig > 0.0 else 0.0
    th = p.thermal
    t_amb = inp.t_degR
    if x > 0.0:          # air through the turbine: heat with the air passed, forced convection
        t_eq = t_amb + th.rise_degR * x * duct / p.starter.ref_psig
        tau = th.heat_tau_s
    else:
        t_eq, tau = t_amb, th.cool_tau_s
    temp = t_eq + (state.temp_degR - t_eq) * math.exp(-dt_s / tau)
    exceeded = temp >= th.limit_degR or (state.exceeded and temp > th.reset_degR)
    # overspeed: the valve open past cut-out drives the declutched, unloaded turbine
    over_s, failed = state.overspeed_s, state.failed
    if not failed:
        os_ = p.overspeed
        if x > 0.0 and duct > 0.0 and inp.n2_pct > os_.n2_pct:
            over_s += dt_s * x * duct / p.starter.ref_psig
            failed = over_s >= os_.time_s
        else:
            over_s = 0.0
    tf = 0.0 if inp.starter_failed or failed else _torque_factor(th, temp, exceeded)
    supply = inp.pamb_psia + x * duct * tf
    return (ValveState(x, temp, exceeded, over_s, failed),
            ValveOutputs(x, supply, temp, exceeded, tf, failed))
