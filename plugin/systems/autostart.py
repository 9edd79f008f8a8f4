"""The EEC's autostart (propulsion/engine[i]/autostart-cmd): with it armed, the starter switch
starts the whole sequence; the EEC gives ignition and fuel at its N2, watches the start, aborts on
a hot start, a hung start or no light-off (fuel off, dry motoring to purge, one more attempt), and
gives up with an alert.

Contract (fixed: plugin/installed.py calls exactly this):
    load_autostart(engine_dir: Path) -> AutostartParams | None   # autostart.toml; None: none
    initial_state(p) -> AutostartState
    step(p, state, inp: AutostartInputs, dt_s) -> (AutostartState, AutostartOutputs)

The sequence (state names as in AutostartOutputs.state):
- off: the crew's controls pass through, except that on the ground an armed autostart holds the
  fuel of an engine that is not lit (the crew's RUN only enables it); in flight the crew's fuel
  passes through (a windmill relight). Armed, a press of the starter switch starts attempt 1
  (an engine already at idle goes straight to done: the sequence never cuts a running engine).
- motoring: starter on, ignition off, fuel off. Fuel and ignition come at fuel_on_n2_pct, or at
  maximum motoring (N2 above min_fuel_n2_pct and rising slower than max_motoring_rate_pct_s), and
  only with the crew's fuel lever open (crew_cutoff False).
- fuel: starter on (the engine's own latch cuts it out), ignition on, fuel on. It watches:
  hot start: EGT within hot_margin_degR of the start limit, or within hot_watch_degR of it and
  rising fast enough to cross it within hot_lookahead_s; no light-off: no light (EGT risen by
  lightoff_egt_rise_degR above its value at fuel on, or the flame seen) within lightoff_time_s
  of fuel on; hung start: after light-off and below hung_ceiling_pct, N2 rising slower than
  hung_rate_pct_s for hung_time_s. Idle reached: done. The crew's cutoff here sends the sequence
  back to motoring (fuel off; fuel again when the crew opens the lever).
- purge: after an abort, fuel and ignition off, the starter motors for purge_s; then the next
  attempt (motoring), or after the last one failed (fault; starter, ignition and fuel off).
- done: the crew's controls pass through. failed: starter and fuel off, fault, until the crew
  releases the starter switch or disarms. Releasing the switch or disarming during the sequence
  stops it (off, the crew's controls).
Rates are those of a lag filter (x - lag)/tau, exact for any step size on a ramp. In motoring and
purge, a starter that has cut out (N2 at or above cutout_pct) is dropped and engaged again only
below reengage_n2_pct (the clutch re-engages on a slow spool only).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from ..config import load, num, open_section


class AutostartInputs(NamedTuple):
    armed: bool                   # autostart-cmd
    starter_switch: bool          # the crew's starter switch
    crew_cutoff: bool             # the crew's fuel lever at cutoff: always wins (fuel off)
    crew_ignition: bool
    n2_pct: float
    egt_degR: float
    lit: bool
    idle: bool                    # the engine reached idle (phase run)
    cutout_pct: float             # the starter's cut-out N2
    start_egt_limit_degR: float
    in_flight: bool = False       # in flight the crew's fuel passes through (a relight)


class AutostartOutputs(NamedTuple):
    starter: bool                 # the effective controls the engine gets
    ignition: bool
    cutoff: bool
    state: str                    # off, motoring, fuel, purge, done, failed
    attempt: int
    fault: bool                   # autostart-fault alert (gave up)
    event: str                    # a message for this frame ("" none): abort reasons, give-up


OFF, MOTORING, FUEL, PURGE, DONE, FAILED = "off", "motoring", "fuel", "purge", "done", "failed"
_ACTIVE = (MOTORING, FUEL, PURGE)


class AutostartState(NamedTuple):
    mode: str                     # the sequence state (AutostartOutputs.state)
    attempt: int                  # 0 off, then 1, 2, ...
    timer_s: float                # time in this mode
    n2_lag_pct: float             # lag filters for the N2 and EGT rates
    egt_lag_degR: float
    egt_fuel_degR: float          # EGT when fuel came on (the light-off reference)
    light_seen: bool
    slow_s: float                 # how long N2 has been stagnating after light-off
    starter_hold: bool            # starter dropped after a cut-out, until below re-engage N2
    reason: str                   # the last abort's reason


@dataclass(frozen=True, slots=True)
class AutostartParams:
    fuel_on_n2_pct: float = num(1.0, 60.0)
    min_fuel_n2_pct: float = num(1.0, 60.0)
    max_motoring_rate_pct_s: float = num(0.0, 10.0)
    rate_tau_s: float = num(0.05, 20.0)
    lightoff_time_s: float = num(1.0, 120.0)
    lightoff_egt_rise_degR: float = num(1.0, 1000.0)
    hot_margin_degR: float = num(0.0, 500.0)
    hot_watch_degR: float = num(0.0, 1000.0)
    hot_lookahead_s: float = num(0.0, 60.0)
    hung_rate_pct_s: float = num(0.0, 10.0)
    hung_time_s: float = num(0.5, 300.0)
    hung_ceiling_pct: float = num(1.0, 100.0)
    reengage_n2_pct: float = num(0.0, 100.0)
    purge_s: float = num(0.0, 300.0)
    max_attempts: float = num(1.0, 5.0)


def load_autostart(engine_dir: Path) -> AutostartParams | None:
    """autostart.toml of the engine folder, or None when the engine has none."""
    path = Path(engine_dir) / "autostart.toml"
    if not path.is_file():
        return None
    top = open_section(path)
    s = top.section("autostart")
    p = load(AutostartParams, s)
    top.finish()
    if p.max_attempts != int(p.max_attempts):
        raise s.fail("max_attempts", f"{p.max_attempts} must be a whole number")
    if p.min_fuel_n2_pct > p.fuel_on_n2_pct:
        raise s.fail("min_fuel_n2_pct", f"{p.min_fuel_n2_pct} must not exceed fuel_on_n2_pct "
                     f"{p.fuel_on_n2_pct}")
    if p.hot_watch_degR < p.hot_margin_degR:
        raise s.fail("hot_watch_degR", f"{p.hot_watch_degR} must be at least hot_margin_degR "
                     f"{p.hot_margin_degR}")
    return p


_IDLE_STATE = AutostartState(OFF, 0, 0.0, 0.0, 0.0, 0.0, False, 0.0, False, "")


def initial_state(p: AutostartParams) -> AutostartState:
    return _IDLE_STATE


def _crew(inp: AutostartInputs, state: str, attempt: int = 0, event: str = "") -> AutostartOutputs:
    """The crew's own controls, passed through."""
    return AutostartOutputs(inp.starter_switch, inp.crew_ignition, inp.crew_cutoff, state,
                            attempt, False, event)


def _begin(s: AutostartState, inp: AutostartInputs, mode: str, attempt: int) -> AutostartState:
    """Enter a mode with fresh timers (the rate filters keep running)."""
    return s._replace(mode=mode, attempt=attempt, timer_s=0.0, light_seen=False, slow_s=0.0,
                      egt_fuel_degR=inp.egt_degR)


def step(p: AutostartParams, state: AutostartState, inp: AutostartInputs, dt_s: float):
    """One frame of the sequence (module docstring): (new state, the engine's effective
    controls)."""
    s = state
    mode = s.mode
    if not inp.armed or not inp.starter_switch:
        event = ""
        if mode == FUEL and inp.idle:        # at idle as the switch is released: complete
            event = f"autostart complete (attempt {s.attempt})"
        elif mode in _ACTIVE:
            event = ("autostart stopped: disarmed" if not inp.armed
                     else "autostart stopped: starter switch released")
        out = _crew(inp, OFF, 0, event)
        if inp.armed and not inp.lit and not inp.in_flight:
            out = out._replace(cutoff=True)  # on the ground the EEC opens the fuel in its sequence
        return _IDLE_STATE, out
    if mode == DONE:
        return s, _crew(inp, DONE, s.attempt)
    if mode == FAILED:
        return s, AutostartOutputs(False, False, True, FAILED, s.attempt, True, "")
    if mode == OFF:
        if inp.idle:                         # already running: nothing to start
            s = s._replace(mode=DONE, attempt=0)
            return s, _crew(inp, DONE, 0)
        s = AutostartState(MOTORING, 1, 0.0, inp.n2_pct, inp.egt_degR, inp.egt_degR, False, 0.0,
                           False, "")
        mode = MOTORING

    # rate filters: (x - lag)/tau, the lag integrated exactly
    a = 1.0 - math.exp(-dt_s / p.rate_tau_s)
    n2, egt = inp.n2_pct, inp.egt_degR
    n2_lag = s.n2_lag_pct + (n2 - s.n2_lag_pct) * a
    egt_lag = s.egt_lag_degR + (egt - s.egt_lag_degR) * a
    n2_rate = (n2 - n2_lag) / p.rate_tau_s
    egt_rate = (egt - egt_lag) / p.rate_tau_s
    timer = s.timer_s + dt_s
    # the starter cut out at cutout_pct (the engine's latch holds it out while it is commanded):
    # dropped, and engaged again in motoring or purge only once the spool is below re-engage N2
    hold = s.starter_hold
    if n2 >= inp.cutout_pct:
        hold = True
    elif hold and mode != FUEL and n2 < p.reengage_n2_pct:
        hold = False
    s = s._replace(n2_lag_pct=n2_lag, egt_lag_degR=egt_lag, timer_s=timer, starter_hold=hold)

    if mode == FUEL:
        if inp.crew_cutoff:                  # the crew's lever wins: back to motoring
            s = _begin(s, inp, MOTORING, s.attempt)
            return s, AutostartOutputs(not s.starter_hold, False, True, MOTORING, s.attempt,
                                       False, "autostart: fuel cut off by the crew, motoring")
        if inp.idle:
            s = s._replace(mode=DONE)
            return s, _crew(inp, DONE, s.attempt, f"autostart complete (attempt {s.attempt})")
        reason = ""
        limit = inp.start_egt_limit_degR
        if egt >= limit - p.hot_margin_degR or (
                egt >= limit - p.hot_watch_degR and egt + egt_rate * p.hot_lookahead_s >= limit):
            reason = "hot start"
        light = s.light_seen or inp.lit or egt - s.egt_fuel_degR >= p.lightoff_egt_rise_degR
        slow = 0.0
        if not reason and not light and timer >= p.lightoff_time_s:
            reason = "no light-off"
        if not reason and light and n2 < p.hung_ceiling_pct and n2_rate < p.hung_rate_pct_s:
            slow = s.slow_s + dt_s
            if slow >= p.hung_time_s:
                reason = "hung start"
        if reason:
            s = _begin(s, inp, PURGE, s.attempt)._replace(reason=reason)
            return s, AutostartOutputs(not hold, False, True, PURGE, s.attempt, False,
                                       f"autostart abort: {reason} (attempt {s.attempt}): "
                                       f"fuel off, motoring to purge")
        s = s._replace(light_seen=light, slow_s=slow)
        return s, AutostartOutputs(True, True, False, FUEL, s.attempt, False, "")

    if mode == PURGE:
        if timer >= p.purge_s:
            if s.attempt < p.max_attempts:
                s = _begin(s, inp, MOTORING, s.attempt + 1)
                return s, AutostartOutputs(not hold, False, True, MOTORING, s.attempt, False,
                                           f"autostart retry: attempt {s.attempt} after "
                                           f"{s.reason}")
            s = s._replace(mode=FAILED)
            return s, AutostartOutputs(False, False, True, FAILED, s.attempt, True,
                                       f"autostart failed: {s.reason} on attempt {s.attempt}; "
                                       f"starter and fuel off")
        return s, AutostartOutputs(not hold, False, True, PURGE, s.attempt, False, "")
    # motoring
    if not inp.crew_cutoff and not hold and (
            n2 >= p.fuel_on_n2_pct
            or (n2 >= p.min_fuel_n2_pct and n2_rate < p.max_motoring_rate_pct_s)):
        s = _begin(s, inp, FUEL, s.attempt)
        return s, AutostartOutputs(True, True, False, FUEL, s.attempt, False, "")
    return s, AutostartOutputs(not hold, False, True, MOTORING, s.attempt, False, "")
