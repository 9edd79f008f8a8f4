"""One installed engine: its model and the systems around it, stepped in the frame's order
(DESIGN.md, The frame):

    autostart (the crew's controls -> the EEC's) -> start valve and starter (the duct's air) ->
    reverser sleeve (interlocks, the EEC's reverse limit, the fan's exit area) -> engine step ->
    reverser on the thrust -> oil -> indications and alerts

The model is whichever the propulsion runs the engine on (aerothermo or TF): the systems keep
their own state across a model switch. Everything here is pure: `initial_state` and `step` take
and return explicit states.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from .atmosphere import engine_face
from .interfaces import (NEW, NO_EFFECTS, TRUE_SENSORS, AircraftSide, Controls,
                         EngineEffects, EngineInputs, EngineOutputs, Sensed, Supply,
                         engine_inputs, outputs)
from .systems import autostart as ast
from .systems import fire as firem
from .systems import indications as ind
from .systems import oil as oilm
from .systems import reverser as rev
from .systems import start_air as sa
from .units import P_SL_PSIA, T_SL_DEGR

THROTTLE_IDLE_NORM = 0.02     # the forward lever counts as at idle below this (reverser interlock)
STARTING_PHASES = ("crank", "lightoff", "start")
QUIET_AUTOSTART = ("off",)    # no sequence running (done becomes off when the switch is released)


class InstalledOutputs(NamedTuple):
    """What the systems around one engine give in a frame (the engine's own common outputs stay
    in Propulsion.outs; their thrust_lbf already includes the reverser's effect)."""
    oil: object                   # systems.oil.OilOutputs
    reverser: object              # systems.reverser.ReverserOutputs, or None (none fitted)
    valve: object                 # systems.start_air.ValveOutputs
    autostart: object             # systems.autostart.AutostartOutputs, or None (none fitted)
    indicated: object             # systems.indications.Indicated
    alerts: object                # systems.indications.Alerts
    fire: object = None           # systems.fire.FireOutputs, or None (no fire detection data)
    eec_alternate: bool = False   # the EEC governs N2 (its N1 signal lost or the mode failed)


class SystemsState(NamedTuple):
    oil: object
    reverser: object              # None: no reverser
    valve: object
    autostart: object             # None: no autostart
    indications: object
    starter_cmd: bool             # the effective starter switch of the last frame
    out: InstalledOutputs         # the last frame's outputs (the next frame reads them)
    since_sample_s: float = 0.0   # time since the oil and the indications were last sampled
    valve_since_s: float = 0.0    # time since the start valve (closed) was last stepped
    fire: object = None           # systems.fire.FireState, or None


@dataclass(frozen=True)
class Systems:
    """The systems data of one engine type (engines/<type>/*.toml)."""
    oil: object
    reverser: object | None
    start_air: object
    autostart: object | None
    indications: object
    fire: object | None           # fire detection and extinguishing (fire.toml), or None
    rated_thrust_lbf: float       # sea-level static take-off thrust (the bearing load's scale)
    cutout_pct: float             # the starter's cut-out N2 (the engine's low-speed data)
    start_egt_limit_degR: float


def load_systems(folder: Path, model) -> Systems:
    """The systems of the engine in `folder` around `model` (its aerothermo model)."""
    data = getattr(model, "data", None)            # low-speed data: starter and start limits
    cutout = data.starter.cutout_pct if data is not None else 0.0
    egt_lim = data.start_egt_limit_degR if data is not None else float("inf")
    return Systems(oilm.load_oil(folder), rev.load_reverser(folder),
                   sa.load_start_air(folder),
                   ast.load_autostart(folder) if data is not None else None,
                   ind.load_indications(folder), firem.load_fire(folder), _rated_thrust(model),
                   cutout, egt_lim)


def _rated_thrust(model) -> float:
    """The model's take-off thrust at sea level static, standard day (throttle 1)."""
    p2, t2 = engine_face(P_SL_PSIA, T_SL_DEGR, 0.0, model.p.inlet_recovery)
    _, d = model.initial_state(engine_inputs(model.lever_from_throttle(1.0), p2, t2, P_SL_PSIA))
    return max(d.thrust_lbf, 1.0)


class InstalledEngine:
    """The systems of one engine position around the model it runs on."""

    def __init__(self, systems: Systems, noise_seed: int = 0) -> None:
        self.s = systems
        self.noise_seed = noise_seed      # the sensors' garbage and intermittence (the position)
        self._fire_rest = firem.initial_state(systems.fire) if systems.fire else None
        self._period_s = systems.indications.sensors.update_period_s - 1e-9
        # the reverser at rest: stowed, locked, no unlock in progress (its step is skipped)
        self._r_rest = rev.initial_state(systems.reverser) if systems.reverser else None
        self._r_rest_out = None if self._r_rest is None else rev.step(
            systems.reverser, self._r_rest, rev.ReverserInputs(0.0, True, True, 0.0, 0.0),
            0.0)[1]                                 # its outputs: stowed and locked

    # ------------------------------------------------------------- inputs of each system
    def _oil_inputs(self, o: EngineOutputs, inp: EngineInputs,
                    eff: EngineEffects = NO_EFFECTS) -> oilm.OilInputs:
        t2 = inp.flight.t2_degR
        f = eff.systems
        return oilm.OilInputs(o.n1_pct, o.n2_pct, o.fuel_flow_pph, t2, t2,
                              max(o.thrust_lbf, 0.0) / self.s.rated_thrust_lbf, o.lit,
                              f.oil_leak_qt_per_min, f.oil_pump_health, f.oil_filter_clog,
                              f.bearing_heat_btu_s)

    def _ind_inputs(self, o: EngineOutputs, oil, r, valve_open: bool, in_flight: bool,
                    fuel_on: bool, fault: bool, eff: EngineEffects = NO_EFFECTS,
                    t_s: float = 0.0, fire_o=None) -> ind.IndicationInputs:
        """fuel_on: the crew's fuel control switch at RUN (the EICAS's inhibit: a dry tank still
        leaves ENG FAIL to show)."""
        f = eff.systems
        return ind.IndicationInputs(
            o.n1_pct, o.n2_pct, o.egt_degR, o.fuel_flow_pph, o.p3_psia, oil.pressure_psid,
            oil.temperature_degR, oil.quantity_qt, oil.filter_bypass,
            True if r is None else r.locked, False if r is None else r.deployed, valve_open,
            in_flight, fuel_on, o.phase in STARTING_PHASES, fault, f.imbalance_n1,
            f.imbalance_n2, sensor_faults=f.sensors, t_s=t_s, noise_seed=self.noise_seed,
            fire_warning=fire_o is not None and fire_o.warning,
            fire_loop_fault=fire_o is not None and fire_o.loop_fault, chip=f.chip)

    # ------------------------------------------------------------- start
    def initial_state(self, o: EngineOutputs, inp: EngineInputs, side: AircraftSide,
                      running: bool, sample_phase: float = 0.0) -> SystemsState:
        """The systems settled on the engine's initial state: warm and pressurised where it
        runs, soaked and still where it is at rest. sample_phase (0..1): where in the data
        bus's period this engine's first sample falls (the propulsion spreads its engines'
        samples over the period, so that no frame carries all of them)."""
        s = self.s
        oil_s = oilm.initial_state(s.oil, self._oil_inputs(o, inp), running=running)
        _, oil_o = oilm.step(s.oil, oil_s, self._oil_inputs(o, inp), 0.0)
        r_s, r_o = self._r_rest, self._r_rest_out
        v_s = sa.initial_valve(s.start_air, running=running, t_degR=inp.flight.t2_degR)
        pamb = inp.flight.pamb_psia
        _, v_o = sa.step_valve(s.start_air, v_s, sa.ValveInputs(
            False, 0.0, pamb, o.n2_pct, inp.flight.t2_degR), 0.0)
        a_s = ast.initial_state(s.autostart) if s.autostart is not None else None
        a_o = None
        if a_s is not None:
            c = inp.command
            _, a_o = ast.step(s.autostart, a_s, self._auto_inputs(
                Controls(0.0, c.cutoff, c.starter, c.ignition), o, side), 0.0)
        f_s, f_o = self._fire_rest, None
        if f_s is not None:
            _, f_o = firem.step(s.fire, f_s, self._fire_inputs(NO_EFFECTS, Controls(0.0), inp),
                                0.0)
        fault = a_o.fault if a_o is not None else False
        ii = self._ind_inputs(o, oil_o, r_o, False, not side.on_ground,
                              not inp.command.cutoff, fault, fire_o=f_o)
        i_s = ind.initial_state(s.indications, ii)
        _, indicated, alerts = ind.step(s.indications, i_s, ii, 0.0)
        out = InstalledOutputs(oil_o, r_o, v_o, a_o, indicated, alerts, f_o, False)
        return SystemsState(oil_s, r_s, v_s, a_s, i_s, False, out,
                            sample_phase * max(self._period_s, 0.0), 0.0, f_s)

    def _auto_inputs(self, c: Controls, o: EngineOutputs,
                     side: AircraftSide) -> ast.AutostartInputs:
        return ast.AutostartInputs(c.autostart, c.starter, c.cutoff, c.ignition, o.n2_pct,
                                   o.egt_degR, o.lit, o.phase == "run", self.s.cutout_pct,
                                   self.s.start_egt_limit_degR, not side.on_ground)

    def _fire_inputs(self, eff: EngineEffects, c: Controls, inp: EngineInputs):
        f = eff.systems
        return firem.FireInputs(f.fire_intensity, f.fire_loops_failed, c.fire_handle,
                                c.fire_bottles, not c.cutoff and not c.fire_handle,
                                inp.flight.t2_degR)

    # ------------------------------------------------------------- the frame
    def step(self, model, mstate, sstate: SystemsState, inp: EngineInputs, c: Controls,
             last: EngineOutputs, side: AircraftSide, duct_psig: float, dt_s: float,
             eff: EngineEffects = NO_EFFECTS, t_s: float = 0.0):
        """One frame of the engine and its systems. inp: the engine's inputs from the crew's
        controls (lever from the throttle, the fuel the tank gives); c: the crew's controls;
        last: the engine's outputs of the last frame; duct_psig: the pneumatic duct; eff: what
        the active malfunctions do to this engine (t_s: simulation time, their noise). Returns
        (model state, systems state, common outputs, InstalledOutputs, the inputs the model
        was stepped with)."""
        since = sstate.since_sample_s + dt_s
        out = sstate.out
        auto = out.autostart
        if c.starter or c.reverser_cmd_norm > 0.0 or eff is not NO_EFFECTS \
                or sstate.reverser is not self._r_rest or out.valve.valve_open_norm != 0.0 \
                or (auto is not None and (auto.state not in QUIET_AUTOSTART or (
                    c.autostart and not last.lit and side.on_ground))) \
                or inp.supply.start_air_psia is not None or sstate.fire is not self._fire_rest:
            return self._step(model, mstate, sstate, inp, c, last, side, duct_psig, dt_s, eff,
                              t_s)
        # nothing but the engine moves: no start, the start valve closed, the reverser stowed
        # and locked, no malfunction; between two samples of the data bus the oil and the
        # sensors hold
        mstate, d = model.step(mstate, inp, dt_s)
        o = outputs(d)
        v_dt = sstate.valve_since_s + dt_s
        if since < self._period_s:
            return mstate, SystemsState(sstate.oil, sstate.reverser, sstate.valve,
                                        sstate.autostart, sstate.indications, False, out, since,
                                        v_dt, sstate.fire), o, out, inp
        fl = inp.flight
        v_s, v_o = sa.step_valve(self.s.start_air, sstate.valve, sa.ValveInputs(
            False, duct_psig, fl.pamb_psia, o.n2_pct, fl.t2_degR), v_dt)
        oil_s, oil_o, i_s, indicated, alerts, f_s, f_o = self._sample(
            sstate, o, inp, out.reverser, out.autostart, False, side, c, since, eff, t_s)
        out = InstalledOutputs(oil_o, out.reverser, v_o, out.autostart, indicated, alerts, f_o,
                               False)
        return mstate, SystemsState(oil_s, sstate.reverser, v_s, sstate.autostart, i_s, False,
                                    out, 0.0, 0.0, f_s), o, out, inp

    def _sample(self, sstate: SystemsState, o: EngineOutputs, inp: EngineInputs, r_o, a_o,
                valve_open: bool, side: AircraftSide, c: Controls, since_s: float,
                eff: EngineEffects, t_s: float):
        """The data bus's sample: the oil system, the fire detection and the sensors over the
        time since the last one. (oil state, oil outputs, sensor state, Indicated, Alerts,
        fire state, fire outputs)"""
        s = self.s
        oil_s, oil_o = oilm.step(s.oil, sstate.oil, self._oil_inputs(o, inp, eff), since_s)
        f_s, f_o = sstate.fire, sstate.out.fire
        if f_s is not None and (f_s is not self._fire_rest or eff.systems.fire_intensity > 0.0
                                or eff.systems.fire_loops_failed or c.fire_handle
                                or c.fire_bottles):
            f_s, f_o = firem.step(s.fire, f_s, self._fire_inputs(eff, c, inp), since_s)
            if eff.systems.fire_intensity <= 0.0 and not eff.systems.fire_loops_failed \
                    and not f_o.burning and not f_o.warning and not f_o.loop_fault \
                    and not c.fire_handle and not c.fire_bottles \
                    and f_o.zone_temp_degR < inp.flight.t2_degR + 1.0:
                f_s = self._fire_rest          # cooled and quiet: at rest again
        i_s, indicated, alerts = ind.step(s.indications, sstate.indications, self._ind_inputs(
            o, oil_o, r_o, valve_open, not side.on_ground, not c.cutoff,
            a_o is not None and a_o.fault, eff, t_s, f_o), since_s)
        return oil_s, oil_o, i_s, indicated, alerts, f_s, f_o

    def _sensed(self, eff: EngineEffects, indicated) -> tuple[Sensed, bool]:
        """What the EEC reads where a sensor has failed (the cockpit's reading of the last
        sample), and whether it has lost its N1 signal (off or invalid: alternate mode)."""
        m = eff.systems.sensors
        if m.n1 == 0 and m.n2 == 0 and m.egt == 0:
            return TRUE_SENSORS, False
        bad = indicated.invalid_mask
        n1_lost = m.n1 != 0 and bool(bad & 1)
        n1 = indicated.n1_pct if m.n1 != 0 and not n1_lost else None
        n2 = indicated.n2_pct if m.n2 != 0 and not bad & 2 else None
        egt = indicated.egt_degR if m.egt != 0 and not bad & 4 else None
        if n1 is None and n2 is None and egt is None:
            return TRUE_SENSORS, n1_lost
        return Sensed(n1_pct=n1, n2_pct=n2, egt_degR=egt), n1_lost

    def _step(self, model, mstate, sstate: SystemsState, inp: EngineInputs, c: Controls,
              last: EngineOutputs, side: AircraftSide, duct_psig: float, dt_s: float,
              eff: EngineEffects = NO_EFFECTS, t_s: float = 0.0):
        s = self.s
        fl = inp.flight
        pamb = fl.pamb_psia
        cmd = inp.command
        sf = eff.systems
        # autostart: the EEC's controls in place of the crew's while it runs a start
        a_s, a_o = sstate.autostart, None
        if a_s is not None and (c.autostart or sstate.out.autostart.state != "off"):
            a_s, a_o = ast.step(s.autostart, a_s, self._auto_inputs(c, last, side), dt_s)
            cmd = cmd._replace(starter=a_o.starter, ignition=a_o.ignition, cutoff=a_o.cutoff)
        elif a_s is not None:
            a_o = sstate.out.autostart
        # start valve: opens with the starter switch, closes when the engine's N2 card cuts
        # the starter out (the engine reports the starter no longer engaged)
        starter = cmd.starter
        cmd_open = starter and (last.starter_engaged or not sstate.starter_cmd)
        if inp.supply.start_air_psia is not None:      # a duct pressure given (engine CLI)
            duct_psig = inp.supply.start_air_psia - pamb
        since = sstate.since_sample_s + dt_s
        sample = since >= self._period_s              # the oil and the sensors sampled (bus)
        v_dt = sstate.valve_since_s + dt_s
        v_o = sstate.out.valve
        stuck, failed = sf.start_valve_stuck_open, sf.starter_failed
        if cmd_open or v_o.valve_open_norm > 0.0 or sample:
            v_s = sstate.valve
            if sstate.valve_since_s > 0.0:     # closed since its last step: it cooled
                v_s, _ = sa.step_valve(s.start_air, v_s, sa.ValveInputs(
                    False, duct_psig, pamb, last.n2_pct, fl.t2_degR, stuck, failed),
                    sstate.valve_since_s)
            v_s, v_o = sa.step_valve(s.start_air, v_s, sa.ValveInputs(
                cmd_open, duct_psig, pamb, last.n2_pct, fl.t2_degR, stuck, failed), dt_s)
            v_dt = 0.0
        else:                  # closed and staying closed: the starter cools, seen at the bus
            v_s = sstate.valve
        # reverser: interlocks, the EEC's reverse schedule, the fan's exit area
        r_s, r_o = sstate.reverser, None
        health = eff.health if eff.health is not NEW else inp.health
        if r_s is not None:
            r_o0 = sstate.out.reverser
            faulted = sf.reverser_unlock or sf.reverser_fails_deploy or sf.reverser_fails_stow
            if c.reverser_cmd_norm > 0.0 or r_s is not self._r_rest or faulted:
                r_s, r_o = rev.step(s.reverser, r_s, rev.ReverserInputs(
                    c.reverser_cmd_norm, side.on_ground, c.throttle_norm <= THROTTLE_IDLE_NORM,
                    max(last.p3_psia - pamb, 0.0), fl.v0_ft_s, sf.reverser_fails_deploy,
                    sf.reverser_fails_stow, sf.reverser_unlock), dt_s)
                if r_o.locked and r_s == self._r_rest and not faulted:
                    r_s, r_o = self._r_rest, self._r_rest_out    # back at rest: skipped again
            else:
                r_o = r_o0                               # stowed, locked, not commanded
            rp = s.reverser
            if r_o.reverse_mode:
                cmd = cmd._replace(lever=rp.reverse_idle_lever + r_o.reverse_power_norm
                                   * (rp.max_reverse_lever - rp.reverse_idle_lever))
            elif r_o.forward_idle_hold:
                cmd = cmd._replace(lever=model.lever_from_throttle(0.0))
            if r_o.bypass_area_factor != 1.0:
                health = health._replace(
                    bypass_nozzle_area=health.bypass_nozzle_area * r_o.bypass_area_factor)
        # the EEC's sensors and the model's faults
        faults = eff.faults
        sensed, n1_lost = (TRUE_SENSORS, False) if eff is NO_EFFECTS else \
            self._sensed(eff, sstate.out.indicated)
        if n1_lost and not faults.n1_control_lost:
            faults = faults._replace(n1_control_lost=True)
        if cmd is inp.command and health is inp.health and not starter \
                and v_o.valve_open_norm == 0.0 and faults is inp.faults \
                and sensed is inp.sensed:
            einp = inp          # nothing changed it, and no starter to take the duct's air
        else:
            einp = EngineInputs(fl, cmd, inp.loads, Supply(inp.supply.fuel, v_o.supply_psia),
                                health, sensed, faults)
        mstate, d = model.step(mstate, einp, dt_s)
        o = outputs(d)
        if r_o is not None and not r_o.locked:
            o = o._replace(thrust_lbf=rev.net_thrust_lbf(
                s.reverser, r_o, o.thrust_core_lbf, o.thrust_bypass_lbf, o.w_bypass_lbm_s,
                fl.v0_ft_s))
        if eff.egt_add_degR != 0.0:       # pooled fuel burning behind the turbine
            o = o._replace(egt_degR=o.egt_degR + eff.egt_add_degR)
        f_s = sstate.fire
        if sample:
            oil_s, oil_o, i_s, indicated, alerts, f_s, f_o = self._sample(
                sstate, o, einp, r_o, a_o, v_o.valve_open_norm > 0.5, side, c, since, eff, t_s)
            since = 0.0
        else:
            last_out = sstate.out
            oil_s, oil_o, i_s = sstate.oil, last_out.oil, sstate.indications
            indicated, alerts, f_o = last_out.indicated, last_out.alerts, last_out.fire
        out = sstate.out
        alt = faults.n1_control_lost
        if not (oil_o is out.oil and r_o is out.reverser and v_o is out.valve
                and a_o is out.autostart and indicated is out.indicated and f_o is out.fire
                and alt == out.eec_alternate):
            out = InstalledOutputs(oil_o, r_o, v_o, a_o, indicated, alerts, f_o, alt)
        return mstate, SystemsState(oil_s, r_s, v_s, a_s, i_s, starter, out, since, v_dt,
                                    f_s), o, out, einp


ALERT_NAMES = ind.Alerts._fields


def alert_changes(before, after) -> list[tuple[str, bool]]:
    """(name, now on) of each alert that changed between two Alerts records."""
    if before == after:
        return []
    return [(n, a) for n, b, a in zip(ALERT_NAMES, before, after) if a != b]
