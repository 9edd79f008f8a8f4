"""Thrust reverser of the CF6-80C2 type: translating sleeve over cascades, fan stream only,
pneumatic actuator (the engine's own bleed), locks, interlocks, the EEC's reverse limit, and the
thrust with the fan stream turned forward.

Contract (fixed: plugin/installed.py calls exactly this):
    load_reverser(engine_dir: Path) -> ReverserParams | None   # reverser.toml; None: none fitted
    initial_state(p) -> ReverserState                          # stowed and locked
    step(p, state, inp: ReverserInputs, dt_s) -> (ReverserState, ReverserOutputs)
    net_thrust_lbf(p, out: ReverserOutputs, thrust_core_lbf, thrust_bypass_lbf,
                   w_bypass_lbm_s, v0_ft_s) -> float
        the engine's net thrust with the sleeve where `out` says: thrust_core_lbf and
        thrust_bypass_lbf are the engine model's net core and bypass thrusts as if the nozzle
        were clear (each already less its ram drag), w_bypass_lbm_s the fan stream's flow.

The chain: a deploy command (on the ground, forward lever at idle) opens the locks (a short
release time, with air), then the pneumatic drive unit moves the sleeve at a speed that follows
its supply (an air motor against the sleeve's friction: no motion below a stall pressure, a
regulator above). The sleeve uncovers the cascades as it translates while its blocker doors
close the duct; the fan's exit area and the share of the fan flow through the cascades follow
from the two areas. The reversed share leaves forward at the cascades' efflux angle.

Malfunctions (issue 14; ReverserInputs, neutral by default):
- fails_deploy: the drive does not move the sleeve out; a stowed reverser's locks stay engaged
  (a deploy command does nothing). An unlocked sleeve can still stow.
- fails_stow: the sleeve will not move toward stowed: it stays where it is, unlocked (the EEC
  keeps reverse idle, reverse_mode, and the forward idle hold).
- unlock (uncommanded deploy): the locks release at once whatever the command and interlocks say
  and cannot re-engage while the fault lasts. In flight the air loads pull the sleeve out toward
  [uncommanded] air_load_position_norm at air_load_rate_per_s; the autostow pressurises the stow
  side and holds it there (held partly out, not oscillating; a sleeve further out is driven back
  to it). On the ground (no air load) the stow drive brings it home, where it cannot lock.
  Cleared, the autostow stows and locks it.
Whenever the sleeve is not stowed and locked, forward_idle_hold holds that engine at idle (an
in-flight reversal gives no more than flight idle: 14 CFR 23.933, systems.md 2.1); autostow says
the stow side is pressurised without a crew stow: unlocked in flight, or unlocked uncommanded.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from ..config import load, num, open_section
from ..units import G_LBM_FT_PER_LBF_S2


class ReverserInputs(NamedTuple):
    cmd_norm: float               # fcs/reverser-cmd-norm: 0 stowed; > 0 deploy; deployed: 0..1
    on_ground: bool               # weight on wheels or radio altitude below 10 ft
    throttle_at_idle: bool        # the forward thrust lever at idle
    actuator_supply_psid: float   # the pneumatic actuator's supply above ambient
    v0_ft_s: float                # true airspeed
    fails_deploy: bool = False    # malfunctions (issue 14): the drive will not deploy
    fails_stow: bool = False      # the sleeve will not move toward stowed
    unlock: bool = False          # the locks released without command (uncommanded deploy)


class ReverserOutputs(NamedTuple):
    position_norm: float          # sleeve: 0 stowed, 1 deployed
    locked: bool                  # stowed and locked
    deployed: bool                # fully deployed (the green indication)
    in_transit: bool              # unlocked and not deployed (the amber indication)
    reverse_power_norm: float     # what the EEC may give in reverse: 0 reverse idle .. 1 max
    reverse_mode: bool            # the EEC runs its reverse schedule (the sleeve is not stowed)
    forward_idle_hold: bool       # forward thrust held at idle (sleeve not stowed and locked)
    bypass_area_factor: float     # the fan stream's exit area relative to the clear nozzle
    effectiveness: float          # the reversed fan stream's forward share (0 when stowed)
    autostow: bool = False        # the autostow drives the sleeve home (unlocked in flight, or
                                  # unlocked without command)


# ------------------------------------------------------------------------------------ data
@dataclass(frozen=True, slots=True)
class _Eec:
    reverse_idle_lever: float = num(0.0, 1.0)
    max_reverse_lever: float = num(0.0, 1.0)
    power_interlock_position_norm: float = num(0.0, 1.0)


@dataclass(frozen=True, slots=True)
class _Actuator:
    ref_supply_psid: float = num(1.0, 500.0)
    stall_supply_psid: float = num(0.0, 500.0)
    regulated_supply_psid: float = num(1.0, 500.0)
    travel_time_at_ref_s: float = num(0.1, 30.0)


@dataclass(frozen=True, slots=True)
class _Locks:
    unlock_time_s: float = num(0.0, 5.0)
    relock_position_norm: float = num(0.0, 0.5)
    deployed_position_norm: float = num(0.5, 1.0)


@dataclass(frozen=True, slots=True)
class _Nozzle:
    deployed_area_factor: float = num(0.5, 2.0)
    blocker_closure_exponent: float = num(1.0, 5.0)


@dataclass(frozen=True, slots=True)
class _Cascade:
    efflux_angle_deg: float = num(0.0, 89.0)
    loss_factor: float = num(0.1, 1.0)
    full_effect_speed_ft_s: float = num(1.0, 500.0)
    rest_effect_frac: float = num(0.0, 1.0)


@dataclass(frozen=True, slots=True)
class _Uncommanded:
    air_load_position_norm: float = num(0.0, 1.0)
    air_load_rate_per_s: float = num(0.01, 10.0)


@dataclass(frozen=True, slots=True)
class ReverserParams:
    reverse_idle_lever: float           # engine lever the EEC commands in reverse idle
    max_reverse_lever: float            # ... and in maximum reverse (the EEC's reverse limit)
    power_interlock_position_norm: float  # reverse power held at idle below this position
    stall_supply_psid: float            # the air motor cannot move the sleeve below this
    regulated_supply_psid: float        # the regulator's limit on the motor's supply
    rate_per_psid: float                # sleeve speed (1/s) per psid above stall
    unlock_time_s: float
    relock_position_norm: float
    deployed_position_norm: float
    deployed_area_factor: float         # cascades' effective area / clear nozzle, deployed
    blocker_closure_exponent: float
    effectiveness_high: float           # cos(efflux angle) * cascade loss, at speed
    full_effect_speed_ft_s: float
    rest_effect_frac: float
    unlock_position_norm: float         # where the air loads hold an unlocked sleeve in flight
    unlock_rate_per_s: float            # ... and how fast they pull it there


def load_reverser(engine_dir: Path) -> ReverserParams | None:
    """engine_dir/reverser.toml, or None when the engine has no reverser fitted."""
    path = Path(engine_dir) / "reverser.toml"
    if not path.is_file():
        return None
    top = open_section(path)
    eec = load(_Eec, top.section("eec"))
    act = load(_Actuator, top.section("actuator"))
    lk = load(_Locks, top.section("locks"))
    noz = load(_Nozzle, top.section("nozzle"))
    cas = load(_Cascade, top.section("cascade"))
    unc = load(_Uncommanded, top.section("uncommanded"))
    top.finish()
    if eec.max_reverse_lever < eec.reverse_idle_lever:
        raise top.fail("eec.max_reverse_lever", "must not be below eec.reverse_idle_lever")
    if not act.stall_supply_psid < act.ref_supply_psid <= act.regulated_supply_psid:
        raise top.fail("actuator.ref_supply_psid", "needs stall_supply_psid < ref_supply_psid "
                       "<= regulated_supply_psid (the actuator moves at its reference supply)")
    if not lk.relock_position_norm < lk.deployed_position_norm:
        raise top.fail("locks.relock_position_norm", "must be below deployed_position_norm")
    rate = 1.0 / (act.travel_time_at_ref_s * (act.ref_supply_psid - act.stall_supply_psid))
    return ReverserParams(
        eec.reverse_idle_lever, eec.max_reverse_lever, eec.power_interlock_position_norm,
        act.stall_supply_psid, act.regulated_supply_psid, rate,
        lk.unlock_time_s, lk.relock_position_norm, lk.deployed_position_norm,
        noz.deployed_area_factor, noz.blocker_closure_exponent,
        math.cos(math.radians(cas.efflux_angle_deg)) * cas.loss_factor,
        cas.full_effect_speed_ft_s, cas.rest_effect_frac, unc.air_load_position_norm,
        unc.air_load_rate_per_s)


# ------------------------------------------------------------------------------------ state
class ReverserState(NamedTuple):
    position_norm: float          # sleeve travel, 0 stowed .. 1 deployed
    locked: bool                  # the locks are engaged (stowed)
    unlock_s: float               # how long the locks have been releasing (0 at rest)


def initial_state(p: ReverserParams) -> ReverserState:
    return ReverserState(0.0, True, 0.0)


# ------------------------------------------------------------------------------------ physics
def sleeve_rate_per_s(p: ReverserParams, supply_psid: float) -> float:
    """Air-motor speed: the regulated supply's excess over the stall pressure (the sleeve's
    friction and the drive's brake), 0 without air."""
    drive = min(supply_psid, p.regulated_supply_psid) - p.stall_supply_psid
    return drive * p.rate_per_psid if drive > 0.0 else 0.0


def exit_area_factor(p: ReverserParams, x: float) -> float:
    """Fan exit area / clear nozzle: the duct left open by the blocker doors (they close late in
    the travel) plus the cascades uncovered in proportion to the travel."""
    if x <= 0.0:
        return 1.0
    return 1.0 - x ** p.blocker_closure_exponent + x * p.deployed_area_factor


def effectiveness(p: ReverserParams, v0_ft_s: float) -> float:
    """Forward share of the reversed stream's momentum: cos(efflux angle) times the cascade
    loss, falling at low speed where the efflux reattaches and is re-ingested."""
    r = v0_ft_s / p.full_effect_speed_ft_s
    r = 0.0 if r < 0.0 else (1.0 if r > 1.0 else r)
    return p.effectiveness_high * (p.rest_effect_frac + (1.0 - p.rest_effect_frac) * r)


def step(p: ReverserParams, s: ReverserState, inp: ReverserInputs,
         dt_s: float) -> tuple[ReverserState, ReverserOutputs]:
    x, locked, unlock_s = s
    # interlocks: ground only (in the air a deployed sleeve stows: autostow); a stowed and
    # locked reverser unlocks only with the forward lever at idle (once the locks release, the
    # forward lever is itself held at idle: forward_idle_hold)
    deploy = (inp.cmd_norm > 0.0 and inp.on_ground
              and (inp.throttle_at_idle or not locked))
    rate = sleeve_rate_per_s(p, inp.actuator_supply_psid)
    unlock, fails_deploy, fails_stow = inp.unlock, inp.fails_deploy, inp.fails_stow
    move_s = dt_s
    if locked:
        move_s = 0.0
        if unlock:                              # the locks let go, uncommanded
            locked, unlock_s, move_s = False, 0.0, dt_s
        elif not deploy or fails_deploy:
            unlock_s = 0.0                      # locks spring back home
        elif rate > 0.0:                        # the lock pistons need air too
            unlock_s += dt_s
            if unlock_s >= p.unlock_time_s:
                move_s = unlock_s - p.unlock_time_s     # the rest of the frame is travel
                locked, unlock_s = False, 0.0
    if not locked:
        if unlock and not deploy:
            # in flight the air loads against the autostow hold it part out; on the ground
            # (no air load) the stow drive brings it home, where it cannot lock
            target = 0.0 if inp.on_ground else p.unlock_position_norm
            if x < target:
                dx = p.unlock_rate_per_s * move_s
                x = x + dx if x + dx < target else target
            elif not fails_stow:
                dx = rate * move_s
                x = x - dx if x - dx > target else target
        else:
            dx = rate * move_s
            if deploy:
                if not fails_deploy:
                    x = x + dx if x + dx < 1.0 else 1.0
            elif not fails_stow:
                x = x - dx if x - dx > 0.0 else 0.0
            if not deploy and not unlock and x < p.relock_position_norm:
                x, locked = 0.0, True           # proximity sensor: stowed, locks engage
    deployed = x > p.deployed_position_norm
    power = 0.0
    if deploy and x >= p.power_interlock_position_norm:
        c = inp.cmd_norm
        power = c if c < 1.0 else 1.0
    area = exit_area_factor(p, x)
    eff = effectiveness(p, inp.v0_ft_s) if x > 0.0 else 0.0
    out = ReverserOutputs(x, locked, deployed, not locked and not deployed, power,
                          not locked, not locked, area, eff,
                          not locked and not deploy and (unlock or not inp.on_ground))
    return ReverserState(x, locked, unlock_s), out


def cascade_flow_fraction(p: ReverserParams, x: float, area_factor: float) -> float:
    """Share of the fan flow through the cascades: the two exits see the same duct pressure, so
    the flow divides as their effective areas."""
    if x <= 0.0:
        return 0.0
    return x * p.deployed_area_factor / area_factor


def net_thrust_lbf(p: ReverserParams, out: ReverserOutputs, thrust_core_lbf: float,
                   thrust_bypass_lbf: float, w_bypass_lbm_s: float, v0_ft_s: float) -> float:
    """Core net thrust unchanged; the fan stream's gross thrust Fg13 leaves partly aft through
    the nozzle, partly forward through the cascades (eff * Fg13); its ram drag still acts:
        net = core + (1 - xc) Fg13 - xc eff Fg13 - w13 v0 / g
            = core + bypass_net - xc (1 + eff) Fg13."""
    xc = cascade_flow_fraction(p, out.position_norm, out.bypass_area_factor)
    if xc <= 0.0:
        return thrust_core_lbf + thrust_bypass_lbf
    fg13 = thrust_bypass_lbf + w_bypass_lbm_s * v0_ft_s / G_LBM_FT_PER_LBF_S2
    if fg13 < 0.0:
        fg13 = 0.0
    return thrust_core_lbf + thrust_bypass_lbf - xc * (1.0 + out.effectiveness) * fg13
