"""Cockpit indications of one engine, kept apart from the truth: every value through a sensor
with its own lag (thermocouple EGT, fuel flow, oil transducers, damped quantity), vibration from
the rotors' imbalance, and the 747-type EICAS alerts with their hysteresis and delays.

Contract (fixed: plugin/installed.py calls exactly this):
    load_indications(engine_dir: Path) -> IndicationParams    # indications.toml (required)
    initial_state(p, inp: IndicationInputs) -> IndicationState  # sensors settled on inp
    step(p, state, inp: IndicationInputs, dt_s) -> (IndicationState, Indicated, Alerts)
Also: indicated(p, state) and alerts(state, inp) give the records of a state (of initial_state's:
the indications settled on the truth, the alerts without their delays run); step with dt_s = 0
gives the same.

Every sensor is a first-order lag integrated exactly (1 - exp(-dt/tau)), so the step size does not
matter; the alerts compare the indicated values (what the EICAS computer reads) against limits,
and their delays count the time a condition has held.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import exp
from pathlib import Path
from typing import NamedTuple

from ..config import load, num, open_section

ROUND_OFF_S = 1e-9    # a delay is reached when the summed steps are within round-off of it


class IndicationInputs(NamedTuple):
    n1_pct: float
    n2_pct: float
    egt_degR: float
    fuel_flow_pph: float
    p3_psia: float                # gas flow through the thermocouples (their time constant)
    oil_pressure_psid: float
    oil_temperature_degR: float
    oil_quantity_qt: float
    oil_filter_bypass: bool
    reverser_locked: bool
    reverser_deployed: bool
    start_valve_open: bool
    in_flight: bool
    fuel_on: bool                 # fuel lever open and fuel supplied
    starting: bool                # phase crank/lightoff/start (start EGT limit applies)
    autostart_fault: bool
    imbalance_n1: float = 0.0     # malfunction hooks (issue 14): added rotor imbalance, in the
    imbalance_n2: float = 0.0     # vibration units at 100 % speed


class Indicated(NamedTuple):
    n1_pct: float
    n2_pct: float
    egt_degR: float
    fuel_flow_pph: float
    oil_pressure_psid: float
    oil_temperature_degR: float
    oil_quantity_qt: float
    vibration_n1: float           # AVM units 0..5
    vibration_n2: float
    egt_max_degR: float           # the highest indicated EGT since the last reset


class Alerts(NamedTuple):
    eng_fail: bool
    oil_pressure_low: bool
    oil_temperature: bool
    oil_filter_bypass: bool
    reverser_unlocked: bool
    reverser_deployed: bool
    starter_cutout: bool
    egt_exceedance: bool
    autostart_fault: bool


def alert_text(name: str) -> str:
    """An alert's EICAS message (747-400 style): oil_pressure_low -> OIL PRESSURE LOW."""
    return name.replace("_", " ").upper()


# ------------------------------------------------------------------------------------ data
@dataclass(frozen=True, slots=True)
class SensorLags:
    """First-order time constants of the sensors whose lag does not depend on the flow."""
    speed_tau_s: float = num(1e-3, 2.0)             # N1, N2: tachometer and display filter
    fuel_flow_tau_s: float = num(1e-3, 10.0)        # flowmeter and its display filter
    oil_pressure_tau_s: float = num(1e-3, 5.0)      # transducer with its damping orifice
    oil_temperature_tau_s: float = num(1e-3, 60.0)  # probe's thermal mass in the oil stream
    oil_quantity_tau_s: float = num(1e-3, 120.0)    # tank float damped against sloshing
    # the sensors, the oil system they read and the alerts are sampled at this period (the
    # engine data bus to the EICAS); 0: every frame (plugin/installed.py)
    update_period_s: float = num(0.0, 0.25)


@dataclass(frozen=True, slots=True)
class EgtProbe:
    """Thermocouple harness: convective film coefficient h ~ (gas flow)^k, so the time constant
    tau = tau_ref (W_ref / W)^k with the gas flow W taken proportional to P3."""
    tau_ref_s: float = num(0.01, 10.0)      # at the reference flow
    p3_ref_psia: float = num(1.0, 2000.0)   # P3 at the reference flow (take-off)
    flow_exponent: float = num(0.0, 1.0)    # k of the Nusselt-Reynolds law
    tau_max_s: float = num(0.01, 30.0)      # cap: at very low flow (at rest, low windmill)


@dataclass(frozen=True, slots=True)
class Vibration:
    """Airborne vibration monitor: once-per-rev amplitude of each rotor, in AVM units."""
    residual_n1: float = num(0.0, 5.0)      # a healthy rotor's residual imbalance at 100 % speed
    residual_n2: float = num(0.0, 5.0)
    max_units: float = num(0.1, 10.0)       # the readout's full scale
    tau_s: float = num(1e-3, 10.0)          # the monitor's tracking filter
    n1_valid_pct: float = num(0.0, 50.0)    # N1 vibration reads 0 (dashes) below this N1


@dataclass(frozen=True, slots=True)
class AlertLimits:
    eng_fail_n2_pct: float = num(1.0, 100.0)          # below sustainable idle
    eng_fail_clear_n2_pct: float = num(1.0, 100.0)    # recovery
    eng_fail_delay_s: float = num(0.0, 30.0)
    oil_switch_close_psid: float = num(0.0, 200.0)    # low-pressure switch closes below
    oil_switch_open_psid: float = num(0.0, 200.0)     # and opens above
    oil_pressure_delay_s: float = num(0.0, 60.0)
    oil_temp_continuous_degR: float = num(460.0, 1500.0)
    oil_temp_transient_degR: float = num(460.0, 1500.0)
    oil_temp_transient_s: float = num(0.0, 7200.0)    # time allowed above the continuous limit
    oil_temp_hysteresis_degR: float = num(0.0, 100.0)
    filter_bypass_delay_s: float = num(0.0, 30.0)
    starter_cutout_pct: float = num(1.0, 100.0)       # the start valve should close here
    starter_cutout_margin_pct: float = num(0.0, 50.0)
    starter_cutout_delay_s: float = num(0.0, 60.0)
    start_egt_limit_degR: float = num(460.0, 4000.0)  # while starting
    egt_redline_degR: float = num(460.0, 4000.0)      # otherwise


@dataclass(frozen=True, slots=True)
class IndicationParams:
    sensors: SensorLags
    egt: EgtProbe
    vibration: Vibration
    alerts: AlertLimits
    # derived for the step (plain tuples: one attribute read each)
    rates_per_s: tuple    # 1/tau of speeds, fuel flow, oil pressure, temperature, quantity, AVM
    egt_law: tuple        # tau_ref_s, p3_ref_psia, k, P3 below which tau is at its cap (psia)
    avm: tuple            # residual_n1, residual_n2, max_units, n1_valid_pct
    limits: tuple         # the alert thresholds, delays less round-off (see step)


def load_indications(engine_dir: Path) -> IndicationParams:
    """engine_dir/indications.toml (required)."""
    top = open_section(Path(engine_dir) / "indications.toml")
    sn = load(SensorLags, top.section("sensors"))
    egt_s = top.section("egt_probe")
    egt = load(EgtProbe, egt_s)
    if egt.tau_max_s < egt.tau_ref_s:
        raise egt_s.fail("tau_max_s", f"{egt.tau_max_s} is below tau_ref_s = {egt.tau_ref_s}")
    v = load(Vibration, top.section("vibration"))
    al_s = top.section("alerts")
    al = load(AlertLimits, al_s)
    if al.eng_fail_clear_n2_pct < al.eng_fail_n2_pct:
        raise al_s.fail("eng_fail_clear_n2_pct", "must not be below eng_fail_n2_pct")
    if al.oil_switch_open_psid <= al.oil_switch_close_psid:
        raise al_s.fail("oil_switch_open_psid", "must be above oil_switch_close_psid "
                        "(the switch's hysteresis band)")
    if al.oil_temp_transient_degR <= al.oil_temp_continuous_degR:
        raise al_s.fail("oil_temp_transient_degR", "must be above oil_temp_continuous_degR")
    top.finish()
    # tau_ref (p3_ref / p3)^k reaches tau_max at p3 = p3_ref (tau_ref / tau_max)^(1/k)
    k = egt.flow_exponent
    floor = egt.p3_ref_psia * (egt.tau_ref_s / egt.tau_max_s) ** (1.0 / k) if k > 0.0 \
        else egt.p3_ref_psia
    rates = tuple(1.0 / t for t in (sn.speed_tau_s, sn.fuel_flow_tau_s, sn.oil_pressure_tau_s,
                                    sn.oil_temperature_tau_s, sn.oil_quantity_tau_s, v.tau_s))
    r = ROUND_OFF_S
    limits = (al.eng_fail_n2_pct, al.eng_fail_clear_n2_pct, al.eng_fail_delay_s - r,
              al.oil_switch_close_psid, al.oil_switch_open_psid, al.oil_pressure_delay_s - r,
              al.oil_temp_continuous_degR, al.oil_temp_transient_degR,
              al.oil_temp_transient_s - r,
              al.oil_temp_continuous_degR - al.oil_temp_hysteresis_degR,
              al.filter_bypass_delay_s - r,
              al.starter_cutout_pct + al.starter_cutout_margin_pct, al.starter_cutout_delay_s - r,
              al.start_egt_limit_degR, al.egt_redline_degR)
    return IndicationParams(sn, egt, v, al, rates, (egt.tau_ref_s, egt.p3_ref_psia, k, floor),
                            (v.residual_n1, v.residual_n2, v.max_units, v.n1_valid_pct), limits)


# ------------------------------------------------------------------------------------ state
class IndicationState(NamedTuple):
    n1_pct: float                 # the sensors' outputs (indicated values)
    n2_pct: float
    egt_degR: float
    fuel_flow_pph: float
    oil_pressure_psid: float
    oil_temperature_degR: float
    oil_quantity_qt: float
    vibration_n1: float           # the AVM's tracking filters (before the low-speed blanking)
    vibration_n2: float
    egt_max_degR: float
    eng_fail: bool                # the alerts that have a memory (delays, hysteresis, latch)
    eng_fail_s: float             # how long the ENG FAIL condition has held
    oil_switch_closed: bool       # the low oil pressure switch
    oil_pressure_low: bool
    oil_pressure_low_s: float     # how long the switch has been closed, alert not inhibited
    oil_temperature: bool
    oil_hot_s: float              # how long the oil has been above its continuous limit
    oil_filter_bypass: bool
    filter_bypass_s: float        # how long the oil system's bypass switch has been made
    starter_cutout: bool
    starter_cutout_s: float       # how long the start valve has been open past cut-out
    egt_exceedance: bool          # latched until the state is made again


# ------------------------------------------------------------------------------------ physics
def egt_tau_s(p: IndicationParams, p3_psia: float) -> float:
    """Thermocouple time constant: convection h ~ W^k with the gas flow W ~ P3; capped at low
    flow (below the floor P3)."""
    tau_ref, p3_ref, k, floor = p.egt_law
    return tau_ref * (p3_ref / (p3_psia if p3_psia > floor else floor)) ** k


def _avm(residual: float, imbalance: float, n_pct: float, cap: float) -> float:
    """Once-per-rev response of a rotor: unbalance force m e w^2, so amplitude ~ (N/100)^2."""
    x = (residual + imbalance) * (0.01 * n_pct) ** 2
    return cap if x > cap else (x if x > 0.0 else 0.0)


def indicated(p: IndicationParams, s: IndicationState) -> Indicated:
    """What the cockpit shows from a state (N1 vibration blanked at low N1)."""
    return Indicated(s.n1_pct, s.n2_pct, s.egt_degR, s.fuel_flow_pph, s.oil_pressure_psid,
                     s.oil_temperature_degR, s.oil_quantity_qt,
                     s.vibration_n1 if s.n1_pct >= p.avm[3] else 0.0,
                     s.vibration_n2, s.egt_max_degR)


def alerts(s: IndicationState, inp: IndicationInputs) -> Alerts:
    """The EICAS alerts of a state and this frame's discretes (reverser, autostart)."""
    return Alerts(s.eng_fail, s.oil_pressure_low, s.oil_temperature, s.oil_filter_bypass,
                  not inp.reverser_locked and not inp.reverser_deployed, inp.reverser_deployed,
                  s.starter_cutout, s.egt_exceedance, inp.autostart_fault)


# ------------------------------------------------------------------------------------ contract
def initial_state(p: IndicationParams, inp: IndicationInputs) -> IndicationState:
    """Every sensor settled on inp (indications equal the truth); the alerts evaluated with no
    delay run (a step of zero length from a settled, alert-free state)."""
    res1, res2, cap, _ = p.avm
    settled = IndicationState(
        inp.n1_pct, inp.n2_pct, inp.egt_degR, inp.fuel_flow_pph, inp.oil_pressure_psid,
        inp.oil_temperature_degR, inp.oil_quantity_qt,
        _avm(res1, inp.imbalance_n1, inp.n1_pct, cap),
        _avm(res2, inp.imbalance_n2, inp.n2_pct, cap),
        inp.egt_degR, False, 0.0,
        True,     # the low-pressure switch of an engine that came up from rest: closed until past
        False, 0.0, False, 0.0, False, 0.0, False, 0.0, False)  # its opening point
    return step(p, settled, inp, 0.0)[0]


def step(p: IndicationParams, state: IndicationState, inp: IndicationInputs,
         dt_s: float) -> tuple[IndicationState, Indicated, Alerts]:
    """One step of every sensor and alert. The sensors are first-order lags integrated exactly
    for an input held over the step; the alerts read the indicated values (what the EICAS
    computer reads) and their timers count how long a condition has held at the step's end."""
    (n1, n2, egt, ff, op, ot, oq, vib1, vib2, egt_max, eng_fail, t_fail, closed, _, t_oilp,
     oil_t, t_hot, _, t_byp, _, t_cut, exceeded) = state
    (n1_t, n2_t, egt_t, ff_t, p3, op_t, ot_t, oq_t, bypass_in, rev_locked, rev_deployed,
     valve_open, in_flight, fuel_on, starting, autostart_fault, imb1, imb2) = inp
    r_n, r_ff, r_op, r_ot, r_oq, r_v = p.rates_per_s
    tau_ref, p3_ref, k, floor = p.egt_law
    res1, res2, cap, n1_valid = p.avm
    (fail_set, fail_clear, fail_delay, sw_close, sw_open, op_delay, ot_cont, ot_trans,
     ot_trans_s, ot_clear, byp_delay, cut_pct, cut_delay, start_limit, redline) = p.limits

    # sensors: y += (u - y) (1 - exp(-dt/tau))
    a = 1.0 - exp(-dt_s * r_n)
    n1 += (n1_t - n1) * a
    n2 += (n2_t - n2) * a
    tau_egt = tau_ref * (p3_ref / (p3 if p3 > floor else floor)) ** k
    egt += (egt_t - egt) * (1.0 - exp(-dt_s / tau_egt))
    ff += (ff_t - ff) * (1.0 - exp(-dt_s * r_ff))
    op += (op_t - op) * (1.0 - exp(-dt_s * r_op))
    ot += (ot_t - ot) * (1.0 - exp(-dt_s * r_ot))
    oq += (oq_t - oq) * (1.0 - exp(-dt_s * r_oq))
    a = 1.0 - exp(-dt_s * r_v)
    vib1 += (_avm(res1, imb1, n1_t, cap) - vib1) * a
    vib2 += (_avm(res2, imb2, n2_t, cap) - vib2) * a
    if egt > egt_max:
        egt_max = egt

    # ENG FAIL: in flight with fuel on, N2 below sustainable idle, confirmed; clears on recovery
    # above the clearing speed, or at once with fuel off or on the ground
    powered = in_flight and fuel_on
    failed = powered and n2 < fail_set
    t_fail = t_fail + dt_s if failed else 0.0
    eng_fail = powered and ((eng_fail and n2 < fail_clear) or (failed and t_fail >= fail_delay))
    # low oil pressure switch with its hysteresis band; the alert after its delay, inhibited at
    # fuel cutoff (shut down or running down: the EICAS inhibit of the fuel control switch at
    # CUTOFF) and while starting (the pressure builds after light-up)
    closed = op < (sw_open if closed else sw_close)
    armed = closed and fuel_on and not starting
    t_oilp = t_oilp + dt_s if armed else 0.0
    oil_low = armed and t_oilp >= op_delay
    # oil temperature: past the transient limit at once, or past the continuous limit for longer
    # than the transient allowance; clears below the continuous limit less a hysteresis
    hot = ot > ot_cont
    t_hot = t_hot + dt_s if hot else 0.0
    oil_t = ot > ot_trans or (hot and t_hot >= ot_trans_s) or (oil_t and ot > ot_clear)
    # filter bypass: the oil system's impending-bypass switch, confirmed
    t_byp = t_byp + dt_s if bypass_in else 0.0
    bypass = bypass_in and t_byp >= byp_delay
    # starter cut-out: the start valve still open well past its cut-out speed
    over = valve_open and n2 > cut_pct
    t_cut = t_cut + dt_s if over else 0.0
    cutout = over and t_cut >= cut_delay
    # EGT exceedance: over the limit in force (the start limit while starting), latched
    exceeded = exceeded or egt > (start_limit if starting else redline)

    s = IndicationState(n1, n2, egt, ff, op, ot, oq, vib1, vib2, egt_max, eng_fail, t_fail,
                        closed, oil_low, t_oilp, oil_t, t_hot, bypass, t_byp, cutout, t_cut,
                        exceeded)
    return s, Indicated(n1, n2, egt, ff, op, ot, oq, vib1 if n1 >= n1_valid else 0.0, vib2,
                        egt_max), Alerts(eng_fail, oil_low, oil_t, bypass,
                                         not rev_locked and not rev_deployed, rev_deployed,
                                         cutout, exceeded, autostart_fault)
