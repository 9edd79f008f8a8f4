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

Sensor failures (issue 14; IndicationInputs.sensor_faults, MAVLink FAILURE_TYPE numbers) act on
each sensor's reading after its normal lag. The healthy chain keeps running underneath (the
state's sensor fields stay the healthy readings), so clearing a mode (0) restores the healthy
reading at once. Each sensor's range ([sensor_faults]) has its low end as the zero signal (0 for
speeds, flow, pressure, quantity and vibration, -60 C for the temperatures). Per sensor:
  1 off: reads the zero signal and sets its bit of Indicated.invalid_mask (bit i = SensorFaults
    field i; the vibration bit covers both AVM channels): the display blanks it;
  2 stuck: holds the reading shown when it failed;
  3 garbage: a uniform random reading over the range at every sample;
  4 wrong: wrong_factor x the healthy reading, measured from the zero signal;
  5 slow: its time constant x slow_factor, lagging from the reading shown when it failed;
  6 delayed: the healthy reading delay_s late (a fixed-length ring of samples, one per
    [sensors] update_period_s, the data bus's period at which the host steps this);
  7 intermittent: off (as 1) and good in turns at random intervals (uniform over 0.25-1.75 x
    intermittent_mean_s), starting off.
Randomness is plugin/noise.py's counter hash (no generator in the state): garbage indexed by the
sample's time (t_s in microseconds), intermittence by its toggle count, each with a per-channel
seed mixed with noise_seed (per engine). The alerts read the failed readings (the EICAS reads the
sensor); an invalid (off) reading meets no alert condition (the EICAS does not evaluate a
parameter it flags invalid). The low oil pressure switch is a switch of its own: it keeps the
healthy transmitter's pressure. With no sensor fault (sensor_faults is NO_SENSOR_FAULTS) the step
is the healthy one, at the cost of an identity check.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import exp
from pathlib import Path
from typing import NamedTuple

from ..config import load, num, nums, open_section
from ..interfaces import NO_SENSOR_FAULTS, SensorFaults
from ..noise import uniform

ROUND_OFF_S = 1e-9    # a delay is reached when the summed steps are within round-off of it
INVALID = float("nan")  # an invalid (off) reading as the alerts see it: every comparison with it
                        # is false, so no alert condition is met on it (never stored or shown)
NOISE_TICKS_PER_S = 1e6  # garbage is indexed by the sample's time in microseconds
MAX_DELAY_SLOTS = 4096   # a delayed sensor's ring never holds more samples than this
# channels of the sensor chains, in the order of IndicationState's sensor fields; the sensor
# (SensorFaults field) each channel belongs to: the AVM's two channels share one
CHANNELS = ("n1", "n2", "egt", "fuel_flow", "oil_pressure", "oil_temperature", "oil_quantity",
            "vibration_n1", "vibration_n2")
CHANNEL_SENSOR = (0, 1, 2, 3, 4, 5, 6, 7, 7)
GARBAGE_SEED = 0x6A52_0000        # + 16 noise_seed + channel: garbage draws
INTERMITTENT_SEED = 0x1D7E_0000   # + 16 noise_seed + sensor: intermittent intervals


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
    sensor_faults: SensorFaults = NO_SENSOR_FAULTS   # failure mode of each sensor
    t_s: float = 0.0              # simulation time (the garbage sensors' noise index)
    noise_seed: int = 0           # per engine, so that engines' noise differs
    fire_warning: bool = False    # the fire system's FIRE (plugin/systems/fire.py)
    fire_loop_fault: bool = False  # ... and its loop fault
    chip: bool = False            # the magnetic chip detector made (debris in the oil)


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
    invalid_mask: int = 0         # failed-off sensors (the display blanks): bit i = SensorFaults
                                  # field i (n1 1, n2 2, egt 4, fuel_flow 8, oil_pressure 16,
                                  # oil_temperature 32, oil_quantity 64, vibration 128)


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
    fire: bool = False            # FIRE ENG warning (the detector loops' logic)
    fire_loop_fault: bool = False  # a detector loop faulted: single-loop operation
    oil_chip: bool = False        # the magnetic chip detector


# the EICAS messages that are not the alert's name upper-cased: the 747-400's FIRE ENG n warning
# (the engine's number follows in the host's message); the chip detector (no 747/CF6 cockpit chip
# light found, systems.md 1.5: the wording is notional)
ALERT_TEXT = {"fire": "FIRE ENG", "oil_chip": "OIL CHIP DETECTED"}


def alert_text(name: str) -> str:
    """An alert's EICAS message (747-400 style): oil_pressure_low -> OIL PRESSURE LOW, fire ->
    FIRE ENG."""
    text = ALERT_TEXT.get(name)
    return text if text is not None else name.replace("_", " ").upper()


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
class SensorFaultData:
    """What the sensor failure modes read: the ranges garbage spans (each sensor's), the wrong
    sensor's factor, the slow one's time-constant factor, the delayed one's delay, the
    intermittent one's mean interval between toggles."""
    n1_range_pct: tuple = nums(2, increasing=True, lo=0.0, hi=200.0)
    n2_range_pct: tuple = nums(2, increasing=True, lo=0.0, hi=200.0)
    egt_range_degR: tuple = nums(2, increasing=True, lo=0.0, hi=5000.0)
    fuel_flow_range_pph: tuple = nums(2, increasing=True, lo=0.0, hi=1e6)
    oil_pressure_range_psid: tuple = nums(2, increasing=True, lo=0.0, hi=2000.0)
    oil_temperature_range_degR: tuple = nums(2, increasing=True, lo=0.0, hi=2000.0)
    oil_quantity_range_qt: tuple = nums(2, increasing=True, lo=0.0, hi=200.0)
    vibration_range_units: tuple = nums(2, increasing=True, lo=0.0, hi=20.0)
    wrong_factor: float = num(0.0, 10.0)
    slow_factor: float = num(1.0, 1000.0)
    delay_s: float = num(0.0, 60.0)
    intermittent_mean_s: float = num(0.05, 600.0)


@dataclass(frozen=True, slots=True)
class IndicationParams:
    sensors: SensorLags
    egt: EgtProbe
    vibration: Vibration
    alerts: AlertLimits
    faults: SensorFaultData
    # derived for the step (plain tuples: one attribute read each)
    rates_per_s: tuple    # 1/tau of speeds, fuel flow, oil pressure, temperature, quantity, AVM
    egt_law: tuple        # tau_ref_s, p3_ref_psia, k, P3 below which tau is at its cap (psia)
    avm: tuple            # residual_n1, residual_n2, max_units, n1_valid_pct
    limits: tuple         # the alert thresholds, delays less round-off (see step)
    garbage_ranges: tuple  # per channel: (low, span) of the sensor's range (garbage spans it,
                           # off reads its low end)
    delay_slots: int      # the delayed sensor's delay in samples of update_period_s (its ring
                          # holds one more: the newest); 0: set at onset from the step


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
    sf = load(SensorFaultData, top.section("sensor_faults"))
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
    ranges = (sf.n1_range_pct, sf.n2_range_pct, sf.egt_range_degR, sf.fuel_flow_range_pph,
              sf.oil_pressure_range_psid, sf.oil_temperature_range_degR,
              sf.oil_quantity_range_qt, sf.vibration_range_units, sf.vibration_range_units)
    # the ring holds one sample per period of the data bus (the step's period in the
    # installation); with no period given (every frame), one per frame of the onset's step
    slots = (max(1, min(MAX_DELAY_SLOTS, round(sf.delay_s / sn.update_period_s)))
             if sn.update_period_s > 0.0 else 0)
    return IndicationParams(sn, egt, v, al, sf, rates,
                            (egt.tau_ref_s, egt.p3_ref_psia, k, floor),
                            (v.residual_n1, v.residual_n2, v.max_units, v.n1_valid_pct), limits,
                            tuple((lo, hi - lo) for lo, hi in ranges), slots)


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
    faults: object = None         # SensorFaultState while a sensor has failed; None: all healthy


class SensorFaultState(NamedTuple):
    """The failed sensors' memory, per channel (CHANNELS order)."""
    modes: tuple                  # each channel's mode at the last step
    readings: tuple               # what each channel shows (its failed reading, or the healthy)
    memory: tuple                 # per mode: stuck the held value; slow its lag's output;
                                  # delayed the ring of samples (oldest first); intermittent
                                  # (good, next toggle time s, toggles so far); else None
    invalid_mask: int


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
    """What the cockpit shows from a state (N1 vibration blanked at low N1; a failed sensor's
    reading in place of its healthy one)."""
    f = s.faults
    if f is None:
        return Indicated(s.n1_pct, s.n2_pct, s.egt_degR, s.fuel_flow_pph, s.oil_pressure_psid,
                         s.oil_temperature_degR, s.oil_quantity_qt,
                         s.vibration_n1 if s.n1_pct >= p.avm[3] else 0.0,
                         s.vibration_n2, s.egt_max_degR)
    r = f.readings
    return Indicated(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7] if r[0] >= p.avm[3] else 0.0,
                     r[8], s.egt_max_degR, f.invalid_mask)


def alerts(s: IndicationState, inp: IndicationInputs) -> Alerts:
    """The EICAS alerts of a state and this frame's discretes (reverser, autostart, fire,
    chip)."""
    return Alerts(s.eng_fail, s.oil_pressure_low, s.oil_temperature, s.oil_filter_bypass,
                  not inp.reverser_locked and not inp.reverser_deployed, inp.reverser_deployed,
                  s.starter_cutout, s.egt_exceedance, inp.autostart_fault, inp.fire_warning,
                  inp.fire_loop_fault, inp.chip)


def _failed(p: IndicationParams, prev: SensorFaultState | None, shown: tuple, healthy: tuple,
            truth: tuple, rates: tuple, sf: SensorFaults, t_s: float, seed: int,
            dt_s: float) -> SensorFaultState | None:
    """Each channel's mode applied to its healthy reading (after its lag). shown: what each
    channel showed before this step (a stuck sensor holds it, a slow one lags from it); truth and
    rates: each channel's input and 1/tau (the slow mode). None: every mode is 0."""
    modes = tuple(sf[c] for c in CHANNEL_SENSOR)
    if not any(modes):
        return None
    fd = p.faults
    p_modes = prev.modes if prev is not None else (0,) * len(CHANNELS)
    p_mem = prev.memory if prev is not None else (None,) * len(CHANNELS)
    readings, memory, mask = [], [], 0
    k_garbage = round(t_s * NOISE_TICKS_PER_S)
    for c, m in enumerate(modes):
        h = healthy[c]
        onset = m != p_modes[c]
        mem = None
        if m == 1:                                  # off: the zero signal, flagged invalid
            r = p.garbage_ranges[c][0]
            mask |= 1 << CHANNEL_SENSOR[c]
        elif m == 2:                                # stuck at what it showed when it failed
            r = mem = shown[c] if onset else p_mem[c]
        elif m == 3:                                # garbage over the sensor's range
            lo, span = p.garbage_ranges[c]
            r = lo + span * uniform(GARBAGE_SEED + 16 * seed + c, k_garbage)
        elif m == 4:                                # wrong: a fixed fraction of the signal
            lo = p.garbage_ranges[c][0]
            r = lo + fd.wrong_factor * (h - lo)
        elif m == 5:                                # slow: tau x slow_factor, from its reading
            y = shown[c] if onset else p_mem[c]
            r = mem = y + (truth[c] - y) * (1.0 - exp(-dt_s * rates[c] / fd.slow_factor))
        elif m == 6:                                # delayed: a ring of samples, oldest first
            ring = None if onset else p_mem[c]
            if ring is None:                        # n samples back, and the newest
                n = p.delay_slots if p.delay_slots > 0 else (
                    max(1, min(MAX_DELAY_SLOTS, round(fd.delay_s / dt_s))) if dt_s > 0.0 else 0)
                ring = (shown[c],) * (n + 1) if n > 0 else None
            if ring is None:                        # no period known yet (every frame, dt 0)
                r = shown[c]
            else:
                if dt_s > 0.0:                      # a sample: in at the end, the oldest out
                    ring = ring[1:] + (h,)
                r, mem = ring[0], ring
        elif m == 7:                                # intermittent: off and good in turns
            mean = fd.intermittent_mean_s
            s_i = INTERMITTENT_SEED + 16 * seed + CHANNEL_SENSOR[c]
            if onset:
                good, nxt, j = False, t_s + mean * (0.25 + 1.5 * uniform(s_i, 0)), 0
            else:
                good, nxt, j = p_mem[c]
            if t_s - nxt > 64.0 * mean:             # a jump in time: resume from now
                nxt = t_s
            while t_s >= nxt:
                good, j = not good, j + 1
                nxt += mean * (0.25 + 1.5 * uniform(s_i, j))
            mem = (good, nxt, j)
            if good:
                r = h
            else:
                r = p.garbage_ranges[c][0]
                mask |= 1 << CHANNEL_SENSOR[c]
        else:                                       # 0 (or a mode unknown): the healthy one
            r = h
        readings.append(r)
        memory.append(mem)
    return SensorFaultState(modes, tuple(readings), tuple(memory), mask)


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
    for an input held over the step; a failed sensor's mode acts on its lagged reading; the
    alerts read the indicated values (what the EICAS computer reads) and their timers count how
    long a condition has held at the step's end."""
    (n1, n2, egt, ff, op, ot, oq, vib1, vib2, egt_max, eng_fail, t_fail, closed, _, t_oilp,
     oil_t, t_hot, _, t_byp, _, t_cut, exceeded, faults0) = state
    (n1_t, n2_t, egt_t, ff_t, p3, op_t, ot_t, oq_t, bypass_in, rev_locked, rev_deployed,
     valve_open, in_flight, fuel_on, starting, autostart_fault, imb1, imb2, sf, t_s, seed,
     fire, loop_fault, chip) = inp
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
    avm1 = _avm(res1, imb1, n1_t, cap)
    avm2 = _avm(res2, imb2, n2_t, cap)
    vib1 += (avm1 - vib1) * a
    vib2 += (avm2 - vib2) * a
    # the low oil pressure switch with its hysteresis band: a switch of its own on the oil
    # pressure (the healthy transmitter's value: a failed transmitter does not move it)
    closed = op < (sw_open if closed else sw_close)

    fs = None
    if sf is not NO_SENSOR_FAULTS:
        fs = _failed(p, faults0, state[:9] if faults0 is None else faults0.readings,
                     (n1, n2, egt, ff, op, ot, oq, vib1, vib2),
                     (n1_t, n2_t, egt_t, ff_t, op_t, ot_t, oq_t, avm1, avm2),
                     (r_n, r_n, 1.0 / tau_egt, r_ff, r_op, r_ot, r_oq, r_v, r_v), sf, t_s, seed,
                     dt_s)
        if fs is not None:
            healthy = (n1, n2, egt, ff, op, ot, oq, vib1, vib2)
            # the alerts read the failed readings; an invalid one meets no condition
            rd, mask = fs.readings, fs.invalid_mask
            n2 = INVALID if mask & 2 else rd[1]
            egt = INVALID if mask & 4 else rd[2]
            ot = INVALID if mask & 32 else rd[5]
    if egt > egt_max:
        egt_max = egt

    # ENG FAIL: in flight with fuel on, N2 below sustainable idle, confirmed; clears on recovery
    # above the clearing speed, or at once with fuel off or on the ground
    powered = in_flight and fuel_on
    failed = powered and n2 < fail_set
    t_fail = t_fail + dt_s if failed else 0.0
    eng_fail = powered and ((eng_fail and n2 < fail_clear) or (failed and t_fail >= fail_delay))
    # low oil pressure: the alert after its delay, inhibited at fuel cutoff (shut down or running
    # down: the EICAS inhibit of the fuel control switch at CUTOFF) and while starting (the
    # pressure builds after light-up)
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

    al = Alerts(eng_fail, oil_low, oil_t, bypass, not rev_locked and not rev_deployed,
                rev_deployed, cutout, exceeded, autostart_fault, fire, loop_fault, chip)
    if fs is None:
        s = IndicationState(n1, n2, egt, ff, op, ot, oq, vib1, vib2, egt_max, eng_fail, t_fail,
                            closed, oil_low, t_oilp, oil_t, t_hot, bypass, t_byp, cutout, t_cut,
                            exceeded)
        return s, Indicated(n1, n2, egt, ff, op, ot, oq, vib1 if n1 >= n1_valid else 0.0, vib2,
                            egt_max), al
    s = IndicationState(*healthy, egt_max, eng_fail, t_fail, closed, oil_low, t_oilp, oil_t,
                        t_hot, bypass, t_byp, cutout, t_cut, exceeded, fs)
    return s, Indicated(rd[0], rd[1], rd[2], rd[3], rd[4], rd[5], rd[6],
                        rd[7] if rd[0] >= n1_valid else 0.0, rd[8], egt_max, mask), al
