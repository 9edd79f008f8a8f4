"""The frame loop: the one place that wires JSBSim (through the bridge), the propulsion and the
sinks (CSV, recording, metrics) together. `fly` and `bench` both run exactly this frame.

One frame:
  read the commands, the flight condition and the feed tanks once        (bridge)
  step every engine, fuel drawn, starvation recomputed, forces           (propulsion)
  write every output, the forces and the tanks once                      (bridge)
  model choice, events, sinks fed from the outputs themselves            (the rest)
  JSBSim's own step                                                      (jsbsim)
Its cost is measured per layer: bridge, engines, the rest, jsbsim.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from .bridge import Bridge, read_script, unknown_plugin_properties
from .config import ConfigError
from .installation import Installation, load_installation
from .interfaces import Sink
from .paths import data_root
from .propulsion import Propulsion


_NONE: tuple = ()
LEVER_STILL_S = 0.5       # a throttle still this long ends a movement (one event per movement)
FROZEN_POLL_S = 0.01      # while frozen, the instructor's link is served this often (wall clock)
COST_EWMA = 0.05          # the frame's running cost (the link's handling budget follows it)


class FrameCost(NamedTuple):
    """Seconds of one frame spent in each layer (link: the instructor station's endpoint, 0
    without one)."""
    bridge_s: float
    engines_s: float
    rest_s: float
    jsbsim_s: float
    link_s: float = 0.0

    @property
    def plugin_s(self) -> float:
        """The plug-in's own work (everything but JSBSim's step)."""
        return self.bridge_s + self.engines_s + self.rest_s + self.link_s


class CostStats:
    """Frame costs per layer over a whole flight without keeping every frame (a flight may last
    hours): counts in log-spaced bins 1 % wide from 0.1 us to 10 s, so percentiles come within
    1 %."""

    LO_S = 1e-7
    PER_DECADE = 232                     # 10 ** (1 / 232) = 1.0100
    N_BINS = 8 * PER_DECADE

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.counts = {k: [0] * self.N_BINS for k in FrameCost._fields}
        self.n = 0

    def _bin(self, v: float) -> int:
        if v <= self.LO_S:
            return 0
        return min(self.N_BINS - 1, int(math.log10(v / self.LO_S) * self.PER_DECADE))

    def add(self, c: FrameCost) -> None:
        for k, v in zip(FrameCost._fields, c):
            self.counts[k][self._bin(v)] += 1
        self.n += 1

    def percentile_s(self, layer: str, q: float) -> float:
        """The q-th percentile (0..100) of a layer's cost, s (the bin's geometric centre)."""
        if not self.n:
            return math.nan
        want = q / 100.0 * (self.n - 1)
        seen = 0
        for b, c in enumerate(self.counts[layer]):
            seen += c
            if seen > want:
                return self.LO_S * 10.0 ** ((b + 0.5) / self.PER_DECADE)
        return math.nan


@dataclass
class FlightOptions:
    model: str | None = None           # None: the installation's [propulsion] model
    budget_ms: float | None = None
    trim: bool = False                 # also asked by simulation/plugin-trim in the script
    realtime: bool = False
    slow_hook: object = None           # test hook: (sim time s) -> extra seconds per AT step
    report: object = print             # where the propulsion's messages go (model choice)
    warn: object = print               # warnings (values out of range), said once each
    malfunctions: tuple = ()           # (t_s, malfunctions.Command): submitted at that time
    seed: int = 0                      # the malfunctions' noise (the same seed, the same flight)
    instructor: str | None = None      # the instructor station's endpoint URL (udpin:HOST:PORT)
    instructor_key: str | None = None  # its signing key file (a passphrase), None: unsigned


class Flight:
    """A runscript flown with the plug-in's engines. Build it with `Flight.open`, add sinks,
    then call `frame()` until it returns False (or `run()`)."""

    def __init__(self, script: Path, inst: Installation, bridge: Bridge, prop: Propulsion,
                 realtime: bool = False, *, trimmed: bool = False,
                 end_s: float | None = None, running_at_start: list[bool] | None = None) -> None:
        self.script = script
        self.inst = inst
        self.bridge = bridge
        self.prop = prop
        self.dt_s = bridge.dt_s
        self.realtime = realtime
        self.sinks: list = []
        self.cost_stats = CostStats()
        self.last_cost: FrameCost | None = None     # the previous frame's (its time: last_t_s)
        self.frames = 0
        self.t_s = bridge.sim_time()
        self.last_t_s = self.t_s
        self.controls = bridge.all_controls()
        self.trimmed = trimmed
        self.end_s = end_s                            # the runscript's end time, if it says
        self.running_at_start = running_at_start or [True] * prop.n
        self.events: list[tuple[float, str]] = []     # this frame's events (sinks read them)
        self.propulsion_events: list[tuple[float, str]] = []   # of which the propulsion's own
        self._n_prop_events = 0
        self._last_cmd = list(self.controls)
        self._moving: list = [None] * prop.n           # throttle movements in progress
        self._last_phase = [o.phase for o in prop.outs]
        self._last_ap = self.ap_modes = bridge.ap_modes()
        self._aircraft = None
        self._wall0 = time.perf_counter()
        self._sim0 = self.t_s
        self.scheduled = []                # (t_s, Command) still to submit, in time order
        self.warn = print
        self.link = None                   # the instructor station's endpoint, when one is open
        self.frozen = False                # the instructor's freeze: simulation time stands
        self._frozen_wall = 0.0
        self._held_events: list[tuple[float, str]] = []   # said while frozen, recorded after
        self._cost_ewma_s = 0.0
        self.link_events = _NONE           # this frame's events of the instructor's link

    # ------------------------------------------------------------- set-up
    @classmethod
    def open(cls, script: Path, opts: FlightOptions) -> "Flight":
        """Load the runscript in JSBSim, apply its events at t = 0, trim if asked, start the
        engines (running or at rest as set-running says)."""
        script = Path(script).resolve()
        if not script.is_file():
            raise ConfigError(f"{script}: no such runscript")
        info = read_script(script)
        inst = load_installation(info.aircraft)
        model = opts.model or inst.model
        budget = opts.budget_ms if opts.budget_ms is not None else \
            (inst.budget_ms if model == "auto" else None)   # the installation's, for auto
        unknown = unknown_plugin_properties(info.properties, len(inst.engine_types))
        if unknown:
            raise ConfigError(f"{script}: property {unknown[0]} is not in the interface "
                              "(docs/ICD.md lists the plug-in's properties)")
        try:
            prop = Propulsion(list(inst.engine_types), list(inst.feed_tanks), model, budget,
                              report=opts.report, slow_hook=opts.slow_hook, warn=opts.warn,
                              seed=opts.seed)
            for _, cmd in opts.malfunctions:      # refused before the flight, not during it
                prop.bus.check(cmd)
        except ValueError as exc:
            raise ConfigError(str(exc)) from None
        bridge = Bridge.load(script, data_root(), list(inst.feed_tanks), info, warn=opts.warn)
        loading = inst.initial_loading.get(info.initialize or "")
        if loading is not None:        # before the script's events at t = 0: they may change it
            bridge.set_initial_loading(
                f"aircraft/{info.aircraft}/installation.toml [initial_condition.{info.initialize}]",
                loading.gear_down, loading.tank_contents_lbs, loading.pointmass_weight_lbs)
        if inst.reference_height_on_gear_ft is not None:
            bridge.radio_ground_agl_ft = inst.reference_height_on_gear_ft \
                + inst.radio_altitude_ground_ft
        bridge.approach_flaps_deg = inst.approach_flaps_deg
        bridge.approach_gear_down = inst.approach_gear_down
        prop.approach_hold_s = inst.approach_hold_s
        bridge.run()                       # the script's events at t = 0 are applied here
        trim = opts.trim or bridge.trim_requested()
        if trim:
            from .trim import TrimError, trim_for_level_flight
            try:
                trim_for_level_flight(bridge, prop)
            except TrimError as exc:
                raise ConfigError(f"trim: {exc}") from None
        running = [bridge.set_running(i) for i in range(prop.n)]
        controls = bridge.all_controls()
        try:
            side = bridge.side()
            prop.start(bridge.ambient(), controls, running, bridge.feed_contents(), side)
            if prop.mode == "auto":
                prop.calibrate(bridge.dt_s)      # the models may change: start again
                prop.start(bridge.ambient(), controls, running, bridge.feed_contents(), side)
        except ValueError as exc:
            raise ConfigError(str(exc)) from None
        bridge.write(prop.outs, prop.codes(), prop.forces_lbf, prop.systems, prop.duct_psig)
        flight = cls(script, inst, bridge, prop, opts.realtime, trimmed=trim,
                     end_s=info.end_s, running_at_start=running)
        flight.scheduled = sorted(opts.malfunctions, key=lambda tc: tc[0])
        flight.warn = opts.warn
        if opts.instructor:
            from .instructor import LinkError, open_endpoint
            try:
                flight.link = open_endpoint(opts.instructor, prop, opts.instructor_key,
                                            report=opts.report)
            except LinkError as exc:
                raise ConfigError(str(exc)) from None
        return flight

    def set_frozen(self, on: bool, who: str) -> None:
        """The instructor's freeze: simulation time stands (the link is still served) until
        continue; a real-time flight then resumes its pace from where it stood."""
        if on == self.frozen:
            return
        now = time.perf_counter()
        said = self.link.events if self.link is not None else self._held_events
        if on:
            self._frozen_wall = now
            said.append((self.t_s, f"simulation frozen ({who})"))
        else:
            self._wall0 += now - self._frozen_wall
            said.append((self.t_s, f"simulation continued after {now - self._frozen_wall:.1f} s "
                                   f"frozen ({who})"))
        self.frozen = on

    def _malfunction_commands(self, t_s: float) -> None:
        """The runscript's malfunction properties that changed and the command line's commands
        now due, to the bus (a refused one is said, and its property set back to 0)."""
        prop = self.prop
        for cmd in self.bridge.malfunction_commands(self.dt_s):
            try:
                prop.submit(cmd)
            except ValueError as exc:
                self.warn(f"t = {t_s:.2f} s: {cmd.id} on engine {cmd.engine}: {exc}; ignored")
                self.bridge.mark_malfunction_refused(cmd)
        while self.scheduled and self.scheduled[0][0] <= t_s + 1e-9:
            prop.submit(self.scheduled.pop(0)[1])

    def add_sink(self, sink: "Sink") -> None:
        sink.begin(self)
        self.sinks.append(sink)

    # ------------------------------------------------------------- the frame
    def frame(self) -> bool:
        """One frame; False when the runscript has ended. While the instructor holds a freeze,
        a call serves the link only and returns True without advancing."""
        b, prop, link = self.bridge, self.prop, self.link
        t = self.t_s
        tl = 0.0
        if link is not None:
            tl0 = time.perf_counter()
            link.receive(self)
            if self.frozen:
                link.send(self, self.last_t_s, advance=False)
                self._said_outside_frames()
                time.sleep(FROZEN_POLL_S)
                return True
            tl = time.perf_counter() - tl0
        t0 = time.perf_counter()
        self.ap_modes = b.latch_autopilot()
        amb = b.ambient()
        controls = b.all_controls()
        tanks = b.feed_contents()
        side = b.side()
        self._malfunction_commands(t)
        t1 = time.perf_counter()
        left = prop.step(t, self.dt_s, amb, controls, tanks, side)
        t2 = time.perf_counter()
        b.write(prop.outs, prop.codes(), prop.forces_lbf, prop.systems, prop.duct_psig)
        if prop.bus.changed:
            b.write_malfunctions([{m: a.value for m, a in act.items()}
                                  for act in prop.bus.active], prop.bus.masks)
        if left is not None:
            b.set_feed_contents(left)
        t3 = time.perf_counter()
        send_s = 0.0
        if link is not None:
            link.send(self, t)
            send_s = time.perf_counter() - t3
            tl += send_s
        self.frames += 1
        self.controls = controls
        self._aircraft = None
        prop.watch(t, t2 - t1, self.dt_s)
        self._find_events(t, controls)
        for s in self.sinks:
            s.frame(self)
        wait_s = 0.0
        if self.realtime:
            lag = (t - self._sim0) - (time.perf_counter() - self._wall0)
            if lag > 0:
                tw = time.perf_counter()
                if link is not None:            # the link is served while the frame waits
                    link.serve_until(self, tw + lag)
                else:
                    time.sleep(lag)
                wait_s = time.perf_counter() - tw   # not the frame's cost
        t4 = time.perf_counter()
        more = b.run()
        t5 = time.perf_counter()
        self.last_cost = c = FrameCost((t1 - t0) + (t3 - t2), t2 - t1,
                                       t4 - t3 - send_s - wait_s, t5 - t4, tl)
        self.cost_stats.add(c)
        if link is not None:
            own = c.plugin_s - tl
            self._cost_ewma_s += COST_EWMA * (own - self._cost_ewma_s) if self._cost_ewma_s \
                else own
            link.frame_cost(self._cost_ewma_s)
        self.last_t_s = t
        self.t_s = b.sim_time()
        return more

    def aircraft(self) -> tuple[float, ...]:
        """The aircraft's state this frame (JSBSim's outputs, read once when a sink asks)."""
        if self._aircraft is None:
            self._aircraft = self.bridge.aircraft_state() + (self.bridge.fuel_total_lbs(),)
        return self._aircraft

    def motion(self):
        """The aircraft's speeds, attitude, sideslip, distance from the start and brakes now
        (bridge.Motion; read when asked, not every frame)."""
        return self.bridge.motion()

    def _find_events(self, t: float, controls) -> None:
        """Commands, regimes, autopilot modes and the propulsion's own events of this frame."""
        prop = self.prop
        if len(prop.events) > self._n_prop_events:
            self.propulsion_events = prop.events[self._n_prop_events:]
            self._n_prop_events = len(prop.events)
            ev = self.events = list(self.propulsion_events)
        else:
            self.propulsion_events = _NONE
            ev = self.events = []
        link = self.link
        if link is not None and (link.events or self._held_events):
            self.link_events = self._held_events + link.events
            ev.extend(self.link_events)
            self._held_events = []
            link.events = []
        else:
            self.link_events = _NONE
        for i, c in enumerate(controls):
            last = self._last_cmd[i]
            if c != last:
                if c.throttle_norm != last.throttle_norm:
                    self._lever_moved(i, t, last.throttle_norm)
                for name, was, now in zip(("fuel cutoff", "starter", "ignition"), last[1:4],
                                          c[1:4]):
                    if was != now:
                        ev.append((t, f"engine {i}: {name} {'on' if now else 'off'}"))
                if c.autostart != last.autostart:
                    ev.append((t, f"engine {i}: autostart {'armed' if c.autostart else 'off'}"))
                if (c.reverser_cmd_norm > 0.0) != (last.reverser_cmd_norm > 0.0):
                    ev.append((t, f"engine {i}: reverser "
                                  + ("deploy" if c.reverser_cmd_norm > 0.0 else "stow")))
                self._last_cmd[i] = c
            mv = self._moving[i]
            if mv is not None and t - mv[2] >= LEVER_STILL_S:
                ev.append(self._movement(i))
            ph = prop.outs[i].phase
            if ph != self._last_phase[i]:
                ev.append((t, f"engine {i}: {self._last_phase[i]} -> {ph}"))
                self._last_phase[i] = ph
        ap = self.ap_modes
        if ap != self._last_ap:
            for name, was, now in zip(("altitude hold", "heading hold"), self._last_ap, ap):
                if was != now:
                    ev.append((t, f"autopilot {name} {'engaged' if now >= 0.5 else 'off'}"))
            self._last_ap = ap

    def _lever_moved(self, i: int, t: float, was: float) -> None:
        """A throttle movement: from its first change until the lever has been still for
        LEVER_STILL_S it is one movement, said once (its start, end and duration)."""
        mv = self._moving[i]
        self._moving[i] = (t, was, t) if mv is None else (mv[0], mv[1], t)

    def _movement(self, i: int) -> tuple[float, str]:
        t0, was, t_last = self._moving[i]
        self._moving[i] = None
        now = self._last_cmd[i].throttle_norm
        return (t0, f"engine {i}: throttle {was:.2f} -> {now:.2f}"
                    + (f" over {t_last - t0:.1f} s" if t_last - t0 >= 0.05 else ""))

    # ------------------------------------------------------------- the whole flight
    def run(self, progress=None) -> bool:
        """Fly to the runscript's end; progress(flight) after every frame if given. Returns
        True when the flight ended, False when interrupted (Ctrl-C): the sinks are closed
        either way, so nothing recorded is lost."""
        try:
            while self.frame():
                if progress is not None:
                    progress(self)
            return True
        except KeyboardInterrupt:
            return False
        finally:
            self.close()

    def _said_outside_frames(self) -> None:
        """The instructor's events said while no frame runs (a freeze) or after the last one:
        to the sinks now (the recording keeps them at their times), nothing held back."""
        link = self.link
        if link is None or not (link.events or self._held_events):
            return
        said = self._held_events + link.events
        self._held_events, link.events = [], []
        for s in self.sinks:
            s.held_events(self, said)

    def close(self) -> None:
        if self.link is not None:
            self._said_outside_frames()
            self.link.close()
        late = [self._movement(i) for i in range(self.prop.n) if self._moving[i] is not None]
        for s in self.sinks:
            if late:
                s.late_events(self, late)   # a lever still moving when the flight ended
            s.close()
        self.sinks = []
