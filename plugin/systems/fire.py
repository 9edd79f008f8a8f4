"""Nacelle fire and its detection and extinguishing: a fire heats the nacelle zone, two detector
loops see the zone's temperature, the warning follows the dual-loop AND logic, and the bottles'
agent puts the fire out when enough of it reaches a fire whose fuel has been shut off.

Contract (plugin/installed.py calls exactly this):
    load_fire(engine_dir: Path) -> FireParams | None      # fire.toml; None: no file
    initial_state(p) -> FireState                         # no fire, the zone at its ambient
    step(p, state, inp: FireInputs, dt_s) -> (FireState, FireOutputs)

The physics, simple and explicit:
- zone: its temperature above the nacelle's ventilating air (t_nacelle_ambient_degR) is
  first-order: toward intensity x (flame - ambient) with heat_tau_s while the fire burns, toward
  0 with cool_tau_s otherwise (exact over the step). A fire burns from the step its intensity is
  above 0 until it is put out.
- loops: each is in alarm while the zone is above alarm_degR (a continuous thermistor loop:
  resistance falls with heat, systems.md 4.3); it resets when the zone cools below it. No
  confirmation timer (the 747-400's value was not found): the zone's heating is the delay.
- logic (757/767, systems.md 4.3): FIRE = loop A AND loop B. loops_failed 1: loop A is faulted
  (its fault is detected: FIRE LOOP FAULT) and dropped, FIRE from loop B alone (single-loop
  operation). loops_failed 2: both loops failed short, read as fire, so a false FIRE (the
  detectors cannot tell: malfunctions.md 3.2, "Both loops: FIRE"); no fault message.
- extinguishing: each bottle discharged (the count rising) delivers one bottle of agent over
  discharge_s. The agent counts only while no fuel reaches the nacelle (fuel_to_fire False: the
  handle pulled shuts fuel and oil off); a bottle fired while fuel still feeds is lost (the flame
  it knocks down relights at once on the fuel: modelled as no effect). The fire goes out when
  the agent credited reaches intensity x bottles_for_full (2: a severity-0.5 fire needs one
  bottle, a severity-1 fire both). Bottles fired before the fire started are spent. Once out it
  stays out while the malfunction lasts (intensity above 0); at intensity 0 everything resets
  (the zone cools on). A fire not put out keeps burning.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from ..config import load, num, open_section

REST_RISE_DEGR = 0.01       # a zone this close to its ambient is at rest (the state returns to
                            # initial_state's exactly, so a host can skip the step)
AGENT_ROUND_OFF = 1e-9      # agent within round-off of the need puts the fire out


class FireInputs(NamedTuple):
    intensity: float              # 0..1, the fire malfunction's severity (0: no fire)
    loops_failed: int             # 0, 1 (loop A faulted), 2 (both failed short)
    handle_pulled: bool           # the fire handle (fuel and bleed shut off, bottles armed)
    bottles_discharged: int       # 0, 1, 2: cumulative count of bottles fired into this nacelle
    fuel_to_fire: bool            # fuel and oil still reach the nacelle (fuel lever open and
                                  # handle not pulled)
    t_nacelle_ambient_degR: float  # the zone's ventilating air (engine-face total temperature)


class FireOutputs(NamedTuple):
    zone_temp_degR: float
    burning: bool
    loop_a_alarm: bool
    loop_b_alarm: bool
    warning: bool                 # FIRE ENG (handle light, master warning, bell)
    loop_fault: bool              # FIRE LOOP FAULT (one loop faulted: single-loop operation)
    out: bool                     # extinguished since it started (while the malfunction lasts)


class FireState(NamedTuple):
    zone_rise_degR: float         # zone temperature above its ambient
    burning: bool
    out: bool                     # put out (stays out while intensity > 0)
    agent_bottles: float          # agent credited against this fire, in bottles
    pending_bottles: float        # agent still discharging
    bottles_seen: int             # the bottle count already accounted for


# ------------------------------------------------------------------------------------ data
@dataclass(frozen=True, slots=True)
class _Zone:
    flame_degR: float = num(600.0, 5000.0)      # the zone's temperature under a fire of 1
    heat_tau_s: float = num(0.1, 60.0)
    cool_tau_s: float = num(0.1, 600.0)


@dataclass(frozen=True, slots=True)
class _Loops:
    alarm_degR: float = num(400.0, 3000.0)


@dataclass(frozen=True, slots=True)
class _Extinguisher:
    discharge_s: float = num(0.01, 30.0)
    bottles_for_full: float = num(0.1, 10.0)    # agent (bottles) a fire of intensity 1 needs


@dataclass(frozen=True, slots=True)
class FireParams:
    flame_degR: float
    heat_tau_s: float
    cool_tau_s: float
    alarm_degR: float
    discharge_s: float
    bottles_for_full: float


def load_fire(engine_dir: Path) -> FireParams | None:
    """engine_dir/fire.toml, or None when the engine has none."""
    path = Path(engine_dir) / "fire.toml"
    if not path.is_file():
        return None
    top = open_section(path)
    z_s = top.section("zone")
    z = load(_Zone, z_s)
    lp = load(_Loops, top.section("loops"))
    ex = load(_Extinguisher, top.section("extinguisher"))
    top.finish()
    if not lp.alarm_degR < z.flame_degR:
        raise z_s.fail("flame_degR", f"{z.flame_degR} must be above loops.alarm_degR "
                       f"{lp.alarm_degR} (a fire must be able to alarm the loops)")
    return FireParams(z.flame_degR, z.heat_tau_s, z.cool_tau_s, lp.alarm_degR, ex.discharge_s,
                      ex.bottles_for_full)


# ------------------------------------------------------------------------------------ model
REST = FireState(0.0, False, False, 0.0, 0.0, 0)


def initial_state(p: FireParams) -> FireState:
    """No fire, the zone at its ambient, no bottle fired."""
    return REST


def step(p: FireParams, s: FireState, inp: FireInputs,
         dt_s: float) -> tuple[FireState, FireOutputs]:
    rise, burning, out, agent, pending, seen = s
    intensity = inp.intensity
    intensity = 0.0 if not intensity > 0.0 else (1.0 if intensity > 1.0 else intensity)
    bottles = inp.bottles_discharged
    t_amb = inp.t_nacelle_ambient_degR
    if intensity <= 0.0:
        # no fire (or the malfunction cleared): reset; bottles fired now are spent
        burning, out, agent, pending, seen = False, False, 0.0, 0.0, bottles
    else:
        if not burning and not out:           # the fire starts: earlier bottles are spent
            burning, seen = True, bottles
        if bottles > seen:                    # a bottle fired: its agent discharges
            pending += bottles - seen
        seen = bottles
        if pending > 0.0:
            d = dt_s / p.discharge_s
            d = pending if d > pending else d
            pending -= d
            if not inp.fuel_to_fire:          # fuel still feeding: the agent's effect is lost
                agent += d
        if burning and agent >= intensity * p.bottles_for_full - AGENT_ROUND_OFF:
            burning, out = False, True
    # the zone's temperature above its ambient
    if burning:
        target = intensity * (p.flame_degR - t_amb)
        rise = target + (rise - target) * math.exp(-dt_s / p.heat_tau_s)
    else:
        rise *= math.exp(-dt_s / p.cool_tau_s)
        if rise < REST_RISE_DEGR:
            rise = 0.0
    zone = t_amb + rise
    hot = zone > p.alarm_degR
    failed = inp.loops_failed
    if failed <= 0:
        a = b = hot
        warning, fault = hot, False
    elif failed == 1:                         # loop A faulted, dropped: single loop B
        a, b = False, hot
        warning, fault = hot, True
    else:                                     # both shorted: read as fire
        a = b = warning = True
        fault = False
    if not burning and not out and rise == 0.0 and pending == 0.0:
        ns = REST if seen == 0 else FireState(0.0, False, False, 0.0, 0.0, seen)
    else:
        ns = FireState(rise, burning, out, agent, pending, seen)
    return ns, FireOutputs(zone, burning, a, b, warning, fault, out)
