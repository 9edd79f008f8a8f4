"""One engine on a rig: its model, the systems around it, its installation's controls
(reverser, autostart, pneumatic sources, fire handle and bottles), the aircraft's side (on the
ground or not) and its malfunction bus, stepped as the propulsion steps an installed engine. The
engine command line runs on it; so do the malfunction document's measurements and the tests."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import NamedTuple

from .engines import systems_folder
from .installed import InstalledEngine, load_systems
from .interfaces import (NO_EFFECTS, AircraftSide, Controls, EngineInputs, outputs,
                         with_command, with_lever)
from .malfunctions import Bus, FrameContext, clear, insert, load_bus
from .systems import start_air


MF_PREFIX = "mf."              # mf.<id>=VALUE: a malfunction (engines/malfunctions.toml)
SIDE_KEYS = ("reverser", "autostart", "apu_bleed", "ground_air", "fire_handle",
             "fire_bottles")   # the installation's controls


@dataclass(frozen=True, slots=True)
class Event:
    time_s: float
    key: str
    value: float


def apply(model, inp: EngineInputs, ev: Event, warn) -> EngineInputs:
    if ev.key == "pla":
        return with_lever(inp, ev.value)
    if ev.key == "throttle":
        v = min(max(ev.value, 0.0), 1.0)
        if v != ev.value:
            warn(f"throttle = {ev.value:g} is outside 0..1; set to {v:g}")
        return with_lever(inp, model.lever_from_throttle(v))
    if ev.key == "bleed":
        return inp._replace(loads=inp.loads._replace(bleed_frac=ev.value))
    if ev.key == "offtake":
        return inp._replace(loads=inp.loads._replace(offtake_hp=ev.value))
    if ev.key == "start_air_psia":
        return inp._replace(supply=inp.supply._replace(start_air_psia=ev.value))
    return with_command(inp, **{ev.key: ev.value != 0.0})      # the switches


def mf_command(ev: Event):
    """The bus's command of an mf.<id>=VALUE event (value 0 clears)."""
    mid = ev.key[len(MF_PREFIX):]
    if ev.value == 0.0:
        return clear(0, mid, "command line")
    return insert(0, mid, ev.value, source="command line")


def rig_parts(engine: str, model):
    """What a rig loads from files for an engine (its systems' data, its malfunction bus): load
    once, pass to many rigs (run(..., parts=...))."""
    return (load_systems(systems_folder(engine), model),
            load_bus([engine], {engine: systems_folder(engine)}))


class Rig:
    """engine: its name or folder; model: the model it runs on; on_ground: the aircraft's side."""
    """The one engine's systems, its installation's controls (reverser, autostart, pneumatic
    sources) and the aircraft's side (on the ground or not) for the engine command line."""

    def __init__(self, engine: str, model, on_ground: bool, quiet: bool = False,
                 parts=None) -> None:
        """parts: (Systems, Bus) already loaded for this engine (a fresh bus each rig: only
        its catalogue and magnitudes are shared), else loaded here."""
        if parts is None:
            parts = rig_parts(engine, model)
        systems, bus = parts
        self.eng = InstalledEngine(systems)
        self.bus = Bus(bus.types, bus.cat, {bus.types[0]: bus.mags[0]}, bus.seed)
        self.t_s = 0.0
        self.quiet = quiet             # the bus's events kept in self.events, not printed
        self.events: list = []
        self.vals = {"reverser": 0.0, "autostart": 0.0, "apu_bleed": 1.0, "ground_air": 0.0,
                     "fire_handle": 0.0, "fire_bottles": 0.0}
        self.on_ground = on_ground
        self.state = None
        self.last = None
        self.duct_psig = 0.0

    def apply(self, ev) -> None:
        """An installation control (ev.key one of self.vals) set to ev.value."""
        if ev.key not in self.vals:
            raise ValueError(f"{ev.key}: not an installation control (one of "
                             + ", ".join(self.vals) + ")")
        self.vals[ev.key] = ev.value

    def side(self, inp: EngineInputs) -> AircraftSide:
        v = self.vals
        at_rest = self.on_ground and inp.flight.v0_ft_s < 3.4
        return AircraftSide(self.on_ground, at_rest, v["apu_bleed"] != 0.0,
                            v["ground_air"] != 0.0, (False,))

    def controls(self, model, inp: EngineInputs) -> Controls:
        c = inp.command
        v = self.vals
        return Controls(model.throttle_from_lever(c.lever), c.cutoff or v["fire_handle"] != 0.0,
                        c.starter, c.ignition, v["reverser"], v["autostart"] != 0.0,
                        v["fire_handle"] != 0.0, int(v["fire_bottles"]))

    def start(self, o, inp: EngineInputs, running: bool) -> None:
        self.state = self.eng.initial_state(o, inp, self.side(inp), running)
        self.last = o
        self.duct_psig = self._duct(inp)

    def _duct(self, inp: EngineInputs) -> float:
        side = self.side(inp)
        data = self.eng.s.start_air
        return start_air.duct_pressure_psig(data, start_air.DuctInputs(
            inp.flight.pamb_psia, side.apu_bleed, side.ground_air, side.at_rest, (False,),
            (self.last.p3_psia,), (False,), self.state.out.valve.valve_open_norm))

    def step(self, model, mstate, inp: EngineInputs, dt: float):
        self.duct_psig = duct = self._duct(inp)
        if inp.supply.start_air_psia is not None:
            self.duct_psig = inp.supply.start_air_psia - inp.flight.pamb_psia
        c = self.controls(model, inp)
        eff = NO_EFFECTS
        if not self.bus.idle():
            o, s = self.last, self.state.out
            eff = self.bus.update(self.t_s, dt, [FrameContext(
                o.n1_pct, o.n2_pct, o.lit, o.phase, o.fuel_flow_pph, c.throttle_norm,
                s.oil.pressure_psid)])[0]
            if not self.quiet:
                for t, text in self.bus.events:
                    print(f"t = {t:.2f} s: {text}", file=sys.stderr)
            self.events += self.bus.events
            self.bus.events.clear()
        mstate, self.state, o, sysout, used = self.eng.step(
            model, mstate, self.state, inp, c, self.last, self.side(inp), duct, dt, eff,
            self.t_s)
        self.t_s += dt
        self.last = o
        return mstate, o, sysout, used

    def submit(self, ev: Event) -> None:
        """An mf.<id> event to the bus (value 0 clears)."""
        self.bus.submit(mf_command(ev))

    def event(self, model, inp: EngineInputs, ev: Event, warn) -> EngineInputs:
        """Any event: a malfunction, an installation control or an engine input."""
        if ev.key.startswith(MF_PREFIX):
            self.submit(ev)
            return inp
        if ev.key in SIDE_KEYS:
            self.apply(ev)
            return inp
        return apply(model, inp, ev, warn)


class Sample(NamedTuple):
    t_s: float
    out: object                   # interfaces.EngineOutputs
    systems: object               # installed.InstalledOutputs
    inputs: EngineInputs          # as the model was stepped


def run(engine: str, model, inp: EngineInputs, events: list[Event], until_s: float,
        dt_s: float, *, running: bool = True, on_ground: bool | None = None,
        every: int = 1, warn=None, quiet: bool = True, initial=None,
        parts=None) -> tuple[list[Sample], list]:
    """The engine on its rig from inp (its lever and flight condition; running or at rest) with
    the events (time order) until until_s: every `every`-th step's Sample, and the bus's events
    as (t, text). Events at t <= dt/2 set the initial condition. initial: the model's
    (state, detail) at that condition, when already solved (states are immutable: reusable);
    parts: rig_parts(engine, model), when already loaded."""
    warn = warn or (lambda m: None)
    on_ground = (inp.flight.mach == 0.0) if on_ground is None else on_ground
    inp = with_command(inp, on_ground=on_ground)      # the EEC's idle: ground or flight idle
    rig = Rig(engine, model, on_ground, quiet=quiet, parts=parts)
    pending = sorted(events, key=lambda e: e.time_s)
    while pending and pending[0].time_s - dt_s / 2 <= 0.0:
        inp = rig.event(model, inp, pending.pop(0), warn)
    inp = model.clamp_inputs(inp)[0]
    state, d = initial if initial is not None else model.initial_state(inp, running=running)
    o = outputs(d)
    rig.start(o, inp, running)
    samples = [Sample(0.0, o, rig.state.out, inp)]
    n = int(until_s / dt_s + 1e-9)
    for k in range(1, n + 1):
        t0 = (k - 1) * dt_s
        changed = False
        while pending and pending[0].time_s - dt_s / 2 <= t0 + 1e-12:
            ev = pending.pop(0)
            inp2 = rig.event(model, inp, ev, warn)
            changed = changed or inp2 is not inp
            inp = inp2
        if changed:
            inp = model.clamp_inputs(inp)[0]
        state, o, sysout, used = rig.step(model, state, inp, dt_s)
        if k % every == 0:
            samples.append(Sample(k * dt_s, o, sysout, used))
    return samples, rig.events


# ------------------------------------------------------------------------------------ conditions
class Condition(NamedTuple):
    """A stated condition for an engine on the rig: flight condition, lever, running or started
    from rest (the start's events), on the ground or not."""
    name: str
    alt_ft: float
    mach: float
    throttle: float
    running: bool
    on_ground: bool
    events: tuple = ()            # Events that make the condition (a start)
    settle_s: float = 0.0         # when it is established (a start: after light-off and idle)


# the malfunction document's and the robustness sweep's conditions (a standard day); a start:
# at rest, starter and ignition at 0 s, fuel on at 10 s (tests/test_regimes.py's ground start)
CONDITIONS = {
    "ground-idle": Condition("ground idle, sea level static", 0.0, 0.0, 0.0, True, True),
    "take-off": Condition("take-off power, sea level static", 0.0, 0.0, 1.0, True, True),
    "climb": Condition("climb, 10,000 ft M0.45, throttle 0.9", 10000.0, 0.45, 0.9, True, False),
    "cruise": Condition("cruise, FL350 M0.80, throttle 0.85", 35000.0, 0.80, 0.85, True, False),
    "start": Condition("ground start, sea level static (starter and ignition at 0 s, fuel at "
                       "10 s)", 0.0, 0.0, 0.0, False, True,
                       (Event(0.0, "starter", 1.0), Event(0.0, "ignition", 1.0),
                        Event(10.0, "cutoff", 0.0)), 0.0),
}


def condition_inputs(model, c: Condition) -> EngineInputs:
    """The engine's inputs at a condition (its lever from the condition's throttle; at rest, the
    fuel lever at cutoff until the start's event opens it)."""
    from .atmosphere import flight_condition
    from .interfaces import engine_inputs
    fc = flight_condition(c.alt_ft, c.mach, 0.0, model.p.inlet_recovery)
    inp = engine_inputs(model.lever_from_throttle(c.throttle), fc.p2_psia, fc.t2_degR,
                        fc.pamb_psia, fc.v0_ft_s, fc.mach)
    return inp if c.running else with_command(inp, lever=model.lever_range[0], cutoff=True)


def run_at(engine: str, model, c: Condition, events: list[Event], until_s: float,
           dt_s: float, every: int = 1, initial=None, parts=None):
    """run() at a stated condition, with its own events and these."""
    return run(engine, model, condition_inputs(model, c), list(c.events) + list(events),
               until_s, dt_s, running=c.running, on_ground=c.on_ground, every=every,
               initial=initial, parts=parts)
