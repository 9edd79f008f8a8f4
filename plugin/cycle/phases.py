"""Every change of regime, phase, flame and starter engagement of one engine, in one function.

Phases (code = position in interfaces.PHASES, also the JSBSim property propulsion/engine[i]/phase):
  off       at rest (N2 below 1 %), no flame, no starter
  crank     starter engaged, no flame (dry or wet motoring)
  lightoff  fuel and ignition on, flame not (yet) established
  start     flame established, below idle (low-speed model): start or relight acceleration
  run       idle and above (full model)
  windmill  no flame, no starter, rotors driven by the ram air stream (P2/Pamb above 1.02)
  rundown   no flame, no starter, spinning down without ram air

Fuel reaches the burner when the fuel lever is open and the feed tank gives fuel
(``EngineInputs.fuel_on``): a dry tank is a cutoff for the engine.

Malfunctions (the inputs' Faults record): while ``blowout`` lasts the burner holds no flame (a lit
engine flames out and goes to the low-speed regime; no light-off), the fuel still flowing as the
start schedule meters it; ``igniters_failed`` leaves no spark (no light-off, the phase stays
``lightoff`` with fuel on and the switch on; a lit engine stays lit); a faulted running engine
whose fan has nearly stopped (a seized LP spool) leaves the full model, and a lit engine joins it
only with its fan turning (``PhaseLimits.n1_min_rpm``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ..interfaces import NO_FAULTS
from ..units import S_PER_H

LOW, FULL = 0, 1                 # regimes: the low-speed gas path, the full (running) model
RAM_RATIO_WINDMILL = 1.02        # P2/Pamb above which a dead engine is windmilling (about M0.17)
REST_SPEED_RPM = 1e-6            # below this the engine is at rest


class PhaseLimits(NamedTuple):
    """What the transitions need of an engine: its burner's light-off and blow-out limits
    (fullrange.BurnerLimits), the starter cut-out speed, the design N2 and the N1 below which
    the full model cannot run (its fan maps; a single spool: 0)."""
    burner: object
    cutout_pct: float
    n2_design_rpm: float
    n1_min_rpm: float = 0.0


class Phase(NamedTuple):
    """The outcome of one step's transitions."""
    regime: int             # the regime the step ends in (LOW, FULL)
    phase: str              # of the step's outputs
    lit: bool
    starter_engaged: bool
    cutout_latched: bool    # the starter cut out: it re-arms when its switch is released
    ignite_s: float         # how long the light-off conditions have held


RUNNING = Phase(FULL, "run", True, False, False, 0.0)


def _flame_holds(fa) -> bool:
    """Whether a running engine's burner keeps its flame under the faults fa: not while it
    blows out, nor when the metering or the pump delivers no fuel at all."""
    return not fa.blowout and fa.fuel_scale > 0.0 and fa.fuel_max_pph > 0.0


def transitions(lim: PhaseLimits, s, inp, n2_rpm: float, n2_down_rpm: float,
                n2_up_rpm: float, wf_pph: float, dt_s: float, n1_rpm: float = math.inf) -> Phase:
    """The transitions of one step from state s (fullrange.FullRangeState) under inp.

    Running (s.regime FULL): the engine stays (RUNNING) while fuel reaches it and N2 is at least
    n2_down_rpm (with faults also: the burner holds its flame and N1 is at least lim.n1_min_rpm);
    otherwise it goes down to the low-speed model, its flame out if the fuel has stopped, the
    burner blows out or no fuel is delivered (``_flame_holds``), the starter cut out (latched while its switch is held); n2_down_rpm
    infinite: the full model cannot go on (its balance failed), down.
    Below idle (LOW), at N2 n2_rpm, N1 n1_rpm and the start fuel wf_pph: starter engagement and
    cut-out, light-off (after the light-off delay inside the light-off fuel-air and loading
    limits, with a spark) and blow-out, the phase, and the hand-up of a lit engine to the full
    model at n2_up_rpm with N1 at least lim.n1_min_rpm (unless a failed hand-up is waiting for
    its retry)."""
    fuel = inp.fuel_on
    cmd = inp.command
    fa = inp.faults
    if s.regime == FULL:
        if fuel and n2_rpm >= n2_down_rpm and (fa is NO_FAULTS or (
                _flame_holds(fa) and n1_rpm >= lim.n1_min_rpm)):
            return RUNNING
        return Phase(LOW, "run", fuel and (fa is NO_FAULTS or _flame_holds(fa)), False,
                     bool(cmd.starter), 0.0)
    if fa is NO_FAULTS:
        flame, spark = True, cmd.ignition
    else:                       # a burner that cannot hold a flame; igniters that give no spark
        flame = not fa.blowout
        spark = cmd.ignition and flame and not fa.igniters_failed
    latched = s.cutout_latched and bool(cmd.starter)
    engaged = bool(cmd.starter) and not latched
    if engaged and 100.0 * n2_rpm / lim.n2_design_rpm >= lim.cutout_pct:
        engaged, latched = False, True        # the start valve closes by itself
    b = lim.burner
    w36 = s.w36_lbm_s
    far = wf_pph / S_PER_H / w36 if w36 > 1e-6 else (math.inf if wf_pph > 0 else 0.0)
    lit, ignite_s = s.lit, s.ignite_s
    if lit:
        if not flame or wf_pph <= 0.0 or far < b.far_blowout_lean or far > b.far_blowout_rich \
                or s.theta_rel < b.theta_blowout_min:
            lit, ignite_s = False, 0.0
    elif spark and wf_pph > 0.0 and b.far_lightoff_lean <= far <= b.far_lightoff_rich \
            and s.theta_rel >= b.theta_lightoff_min:
        ignite_s += dt_s
        if ignite_s >= b.lightoff_delay_s:
            lit = True
    else:
        ignite_s = 0.0
    if lit:
        phase = "start"
    elif wf_pph > 0.0 and cmd.ignition:
        phase = "lightoff"
    elif engaged:
        phase = "crank"
    elif inp.flight.p2_psia / inp.flight.pamb_psia > RAM_RATIO_WINDMILL:
        phase = "windmill"
    else:
        phase = "off" if n2_rpm < REST_SPEED_RPM else "rundown"
    up = lit and fuel and s.retry_s - dt_s <= 0.0 and n2_rpm >= n2_up_rpm \
        and n1_rpm >= lim.n1_min_rpm
    return Phase(FULL if up else LOW, phase, lit, engaged, latched, ignite_s)
