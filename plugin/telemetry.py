"""Rerun adapter: a flight's traces, regimes, alerts, events and frame costs, recorded in batches.

Values are buffered per series and sent as columns (`send_columns`) every `flush_frames` recorded
frames, never one call per scalar. The regime and the alerts are states (Rerun's StateChange,
drawn as named, coloured lanes in a state-timeline view) recorded only when they change. The
recording opens on a stored blueprint laid out like an EICAS page: primary (N1, EGT) then secondary
(N2, fuel flow, oil pressure, temperature, quantity, vibration) indications, one row per parameter
with the four engines side by side in fixed colours, the indicated value bold and the true value a
thin dim line in the same view; a second tab with thrust, reverser and start valve, regimes and
alerts; a third with the aircraft, one view per unit; the event log under them. Any write failure
(unwritable folder, full disk) gives one warning and the flight goes on without the recording.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import NamedTuple

from .interfaces import PHASES, Sink
from .systems.indications import Alerts, alert_text


def _degC(t_degR: float) -> float:
    return t_degR / 1.8 - 273.15


class EngineRow(NamedTuple):
    """One engine's recorded values in a frame (the order of ENGINE_SERIES); degC, psi."""
    n1: float
    n2: float
    thrust_lbf: float
    fuel_flow_pph: float
    egt_degC: float
    phase: float
    model: float
    oil_pressure_psi: float
    oil_temperature_degC: float
    oil_quantity_qt: float
    reverser_pos: float
    start_valve_open: float
    starter_temp_degC: float
    ind_n1: float
    ind_n2: float
    ind_egt_degC: float
    ind_fuel_flow_pph: float
    ind_oil_pressure_psi: float
    ind_oil_temperature_degC: float
    ind_oil_quantity_qt: float
    vib_n1: float
    vib_n2: float
    ind_egt_max_degC: float


ENGINE_SERIES = EngineRow._fields
ALERTS = Alerts._fields
ENGINE_STATES = ("regime", "autostart", "malfunctions") + tuple(f"alert/{a}" for a in ALERTS)
AIRCRAFT_SERIES = ("altitude_ft", "cas_kt", "heading_deg", "yaw_rate_dps", "fuel_lbs",
                   "duct_pressure_psig")
ENGINE_COLOURS = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40))


def engine_row(o, model_code: int, systems) -> EngineRow:
    """The recorded values of one engine: its common outputs (interfaces.EngineOutputs), its
    model code and its systems (installed.InstalledOutputs); no reverser fitted: position 0."""
    oil, valve, ind, rev = systems.oil, systems.valve, systems.indicated, systems.reverser
    return EngineRow(
        n1=o.n1_pct, n2=o.n2_pct, thrust_lbf=o.thrust_lbf, fuel_flow_pph=o.fuel_flow_pph,
        egt_degC=_degC(o.egt_degR), phase=float(o.phase_code), model=float(model_code),
        oil_pressure_psi=oil.pressure_psid, oil_temperature_degC=_degC(oil.temperature_degR),
        oil_quantity_qt=oil.quantity_qt,
        reverser_pos=0.0 if rev is None else rev.position_norm,
        start_valve_open=valve.valve_open_norm, starter_temp_degC=_degC(valve.starter_temp_degR),
        ind_n1=ind.n1_pct, ind_n2=ind.n2_pct, ind_egt_degC=_degC(ind.egt_degR),
        ind_fuel_flow_pph=ind.fuel_flow_pph, ind_oil_pressure_psi=ind.oil_pressure_psid,
        ind_oil_temperature_degC=_degC(ind.oil_temperature_degR),
        ind_oil_quantity_qt=ind.oil_quantity_qt, vib_n1=ind.vibration_n1,
        vib_n2=ind.vibration_n2, ind_egt_max_degC=_degC(ind.egt_max_degR))


def engine_states(o, systems, malfunctions: str = "") -> tuple:
    """One engine's states in ENGINE_STATES order: the regime's name, the autostart's state ("" no
    autostart fitted), the active malfunctions (id=value+..., "" none) and per alert its name
    while it is on, "" (no state: a gap) while off."""
    auto = systems.autostart
    return (o.phase, "" if auto is None else auto.state, malfunctions,
            *(name if on else "" for name, on in zip(ALERTS, systems.alerts)))


# ------------------------------------------------------------------------------ the look
alert_label = alert_text     # an alert's lane is labelled as its events spell it


AMBER, RED, GREEN = (255, 176, 0), (230, 30, 30), (40, 200, 60)
ALERT_COLOURS = {"egt_exceedance": RED, "fire": RED, "reverser_deployed": GREEN}    # the rest: amber cautions
PHASE_COLOURS = {"off": (110, 110, 110), "crank": (0, 170, 255), "lightoff": (255, 176, 0),
                 "start": (240, 230, 60), "run": (40, 200, 60), "windmill": (190, 80, 230),
                 "rundown": (160, 120, 70)}
AUTOSTART_STATES = ("off", "motoring", "fuel", "purge", "done", "failed")
AUTOSTART_COLOURS = ((110, 110, 110), (0, 170, 255), (240, 230, 60), (190, 80, 230),
                     (40, 200, 60), (230, 30, 30))

# How each engine series is drawn in its engine's view: its legend label and its weight (bold:
# the engine's colour; true: the same colour thin and translucent; aux: lighter, thinner).
STYLE = {"ind_n1": ("indicated", "bold"), "n1": ("true", "true"),
         "ind_egt_degC": ("indicated", "bold"), "egt_degC": ("true", "true"),
         "ind_egt_max_degC": ("max", "aux"),
         "ind_n2": ("indicated", "bold"), "n2": ("true", "true"),
         "ind_fuel_flow_pph": ("indicated", "bold"), "fuel_flow_pph": ("true", "true"),
         "ind_oil_pressure_psi": ("indicated", "bold"), "oil_pressure_psi": ("true", "true"),
         "ind_oil_temperature_degC": ("indicated", "bold"),
         "oil_temperature_degC": ("true", "true"),
         "ind_oil_quantity_qt": ("indicated", "bold"), "oil_quantity_qt": ("true", "true"),
         "vib_n1": ("N1", "bold"), "vib_n2": ("N2", "aux"),
         "reverser_pos": ("reverser", "bold"), "start_valve_open": ("start valve", "aux"),
         "thrust_lbf": ("thrust", "bold"), "starter_temp_degC": ("starter", "bold")}
WIDTHS = {"bold": 2.5, "true": 1.0, "aux": 1.5}

# (title, series drawn, y range or None): one row of four engine views each. The ranges are fixed
# where every engine type shares a scale (percent speeds, temperatures, pressures against their
# limits: no auto-scaled 0.1 % wiggle drawn full height, engines compared at one scale); automatic
# where the size of the engine sets it (fuel flow, thrust, oil quantity).
PERCENT, TEMP_C = (0.0, 110.0), (-60.0, 1000.0)
PRIMARY = (("N1 %", ("ind_n1", "n1"), PERCENT),
           ("EGT C", ("ind_egt_degC", "egt_degC", "ind_egt_max_degC"), TEMP_C))
SECONDARY = (("N2 %", ("ind_n2", "n2"), PERCENT),
             ("fuel flow pph", ("ind_fuel_flow_pph", "fuel_flow_pph"), None),
             ("oil pressure psi", ("ind_oil_pressure_psi", "oil_pressure_psi"), (0.0, 150.0)),
             ("oil temperature C", ("ind_oil_temperature_degC", "oil_temperature_degC"),
              (-60.0, 180.0)),
             ("oil quantity qt", ("ind_oil_quantity_qt", "oil_quantity_qt"), None),
             ("vibration", ("vib_n1", "vib_n2"), (0.0, 5.0)))
SYSTEMS = (("thrust lbf", ("thrust_lbf",), None),
           ("reverser and start valve", ("reverser_pos", "start_valve_open"), (-0.05, 1.05)),
           ("starter temperature C", ("starter_temp_degC",), (-60.0, 250.0)))
AIRCRAFT = (("altitude ft", "altitude_ft"), ("airspeed kt", "cas_kt"),
            ("heading deg", "heading_deg"), ("yaw rate deg/s", "yaw_rate_dps"),
            ("fuel lb", "fuel_lbs"), ("duct pressure psig", "duct_pressure_psig"))


def series_style(i: int, key: str) -> tuple:
    """(colour RGBA, width, legend name) of engine i's series `key`."""
    label, weight = STYLE.get(key, (key, "bold"))
    r, g, b = ENGINE_COLOURS[i % len(ENGINE_COLOURS)]
    if weight == "true":
        colour = (r, g, b, 150)
    elif weight == "aux":
        colour = ((r + 255) // 2, (g + 255) // 2, (b + 255) // 2, 255)
    else:
        colour = (r, g, b, 255)
    return colour, WIDTHS[weight], f"eng {i} {label}"


def view_name(title: str, i: int) -> str:
    return f"{title} eng {i}"


def blueprint(n_engines: int):
    """Four tabs: the EICAS page (primary rows above secondary rows, one view per engine side by
    side in each row), the engine systems (thrust, reverser and start valve, starter, the regime
    and autostart lanes), the alert lanes with the event log, and the aircraft (a view per unit)."""
    import rerun as rr
    import rerun.blueprint as rrb
    # every view opens on the whole flight; linked to the viewer's global range instead, each
    # would follow a window of the last seconds (zoom: drag in a view; reset: double-click)
    inf = rr.TimeRangeBoundary.infinite()
    whole = rr.TimeRange(start=inf, end=inf)
    link = rrb.archetypes.TimeAxis(link=rrb.components.LinkAxis.Independent, view_range=whole)
    no_legend = rrb.PlotLegend(visible=False)      # small views: hover names the lines

    def row(title, keys, y_range, legend=no_legend):
        axis = None if y_range is None else rrb.ScalarAxis(range=y_range)
        return rrb.Horizontal(*(rrb.TimeSeriesView(
            name=view_name(title, i), origin=f"/engines/{i}",
            contents=[f"/engines/{i}/{k}" for k in keys], axis_x=link, axis_y=axis,
            plot_legend=legend) for i in range(n_engines)), name=title)

    def events():
        return rrb.TextLogView(name="events", origin="/events")

    eicas = rrb.Vertical(
        rrb.Vertical(*(row(*r) for r in PRIMARY), name="primary"),
        rrb.Vertical(*(row(*r) for r in SECONDARY), name="secondary"),
        row_shares=[1.5 * len(PRIMARY), len(SECONDARY)], name="EICAS")
    lanes = rrb.StateTimelineView(
        name="regime, autostart, malfunctions", origin="/engines", time_view=link,
        contents=[f"/engines/{i}/{k}" for i in range(n_engines)
                  for k in ("regime", "autostart", "malfunctions")])
    systems = rrb.Vertical(
        *(row(*r, legend=rrb.PlotLegend(rrb.components.Corner2D.LeftTop)) for r in SYSTEMS),
        lanes, row_shares=[1.0] * len(SYSTEMS) + [2.0], name="engine systems")
    alerts = rrb.Vertical(
        rrb.Horizontal(*(rrb.StateTimelineView(
            name=view_name("alerts", i), origin=f"/engines/{i}/alert", time_view=link)
            for i in range(n_engines)), name="alert lanes"),
        events(), row_shares=[3, 2], name="alerts and events")
    aircraft = rrb.Vertical(
        rrb.Grid(*(rrb.TimeSeriesView(name=title, origin="/aircraft",
                                      contents=[f"/aircraft/{key}"], axis_x=link,
                                      plot_legend=no_legend)
                   for title, key in AIRCRAFT), grid_columns=3),
        rrb.Horizontal(rrb.TimeSeriesView(name="frame cost us", origin="/frame", axis_x=link,
                                          plot_legend=no_legend), events()),
        row_shares=[2, 1], name="aircraft")
    return rrb.Blueprint(rrb.Tabs(eicas, systems, alerts, aircraft, active_tab=0),
                         collapse_panels=True)


# ------------------------------------------------------------------------------ the recorder
class Recorder:
    def __init__(self, path: Path, n_engines: int, live: bool = False,
                 flush_frames: int = 600) -> None:
        self.path = path
        self.n = n_engines
        self.flush_frames = flush_frames
        self.ok = True
        self.rec = None
        self.times: list[float] = []
        self.engine: list[list] = [[] for _ in range(n_engines)]    # per engine its rows
        self.aircraft: list = []                                     # the aircraft's rows
        self.last_states: list = [None] * n_engines
        self.changes = self._no_changes()
        self.cost: list[float] = []
        self.cost_times: list[float] = []
        self.events: list[tuple[float, str]] = []
        try:
            import rerun as rr
            path.parent.mkdir(parents=True, exist_ok=True)
            with open(path, "ab"):
                pass                          # writable? (rerun's own sink reports late)
            self.rec = rr.RecordingStream("propulsion-plugin")
            self.rec.save(str(path), default_blueprint=blueprint(n_engines))
            if live:
                try:
                    self.rec.connect_grpc("rerun+http://127.0.0.1:9876/proxy")
                except Exception as exc:      # no viewer listening: the file still records
                    self._warn(f"--rerun-live: no viewer on 127.0.0.1:9876 ({exc})")
            self._log_styles(rr)
        except OSError as exc:
            self._fail(exc)

    def _no_changes(self):
        return [[([], []) for _ in ENGINE_STATES] for _ in range(self.n)]

    def _log_styles(self, rr) -> None:
        """The static look: each series' colour, width and name; each state's label and colour."""
        for i in range(self.n):
            for key in ENGINE_SERIES:
                colour, width, name = series_style(i, key)
                self.rec.log(f"engines/{i}/{key}", rr.SeriesLines(
                    colors=[colour], widths=[width], names=[name]), static=True)
            self.rec.log(f"engines/{i}/regime", rr.StateConfiguration(
                values=list(PHASES), labels=list(PHASES),
                colors=[PHASE_COLOURS[p] for p in PHASES]), static=True)
            self.rec.log(f"engines/{i}/autostart", rr.StateConfiguration(
                values=list(AUTOSTART_STATES), labels=[f"autostart {s}" for s in AUTOSTART_STATES],
                colors=list(AUTOSTART_COLOURS), visible=[s != "off" for s in AUTOSTART_STATES]),
                static=True)                  # "off" (not armed) draws nothing: an empty lane
            for a in ALERTS:
                self.rec.log(f"engines/{i}/alert/{a}", rr.StateConfiguration(
                    values=[a], labels=[alert_label(a)],
                    colors=[ALERT_COLOURS.get(a, AMBER)]), static=True)

    def _warn(self, msg: str) -> None:
        print(f"warning: {msg}", file=sys.stderr)

    def _fail(self, exc: Exception) -> None:
        if self.ok:
            self._warn(f"recording to {self.path} failed ({exc}); the flight goes on without it")
        self.ok = False

    def cost_of_frame(self, t: float, cost_us: float) -> None:
        """The plug-in's work in every frame (recorded at the frame rate)."""
        if self.ok:
            self.cost_times.append(t)
            self.cost.append(cost_us)

    def frame(self, t: float, engine_values, aircraft_values, engine_state_values=()) -> None:
        """The traces, at the recording rate: per engine its values in ENGINE_SERIES order (an
        EngineRow) and its states in ENGINE_STATES order (kept only where they change)."""
        if not self.ok:
            return
        self.times.append(t)
        for rows, vals in zip(self.engine, engine_values):
            rows.append(vals)                     # one row per frame, columns at the flush
        self.aircraft.append(aircraft_values)
        for i, states in enumerate(engine_state_values):
            last = self.last_states[i]
            if states != last:
                for k, s in enumerate(states):
                    if last is None or s != last[k]:
                        ts, vs = self.changes[i][k]
                        ts.append(t)
                        vs.append(s)
                self.last_states[i] = states
        if len(self.times) >= self.flush_frames:
            self.flush()

    def event(self, t: float, text: str) -> None:
        """One text entry per instant: events of the same frame are joined."""
        if not self.ok:
            return
        if self.events and self.events[-1][0] == t:
            self.events[-1] = (t, self.events[-1][1] + "; " + text)
        else:
            self.events.append((t, text))

    def flush(self) -> None:
        if not self.ok or self.rec is None:
            return
        import rerun as rr
        try:
            if self.times:
                idx = [rr.TimeColumn("sim_time", duration=self.times)]
                for i, rows in enumerate(self.engine):
                    for key, col in zip(ENGINE_SERIES, zip(*rows)):
                        self.rec.send_columns(f"engines/{i}/{key}", indexes=idx,
                                              columns=rr.Scalars.columns(scalars=col))
                for key, col in zip(AIRCRAFT_SERIES, zip(*self.aircraft)):
                    self.rec.send_columns(f"aircraft/{key}", indexes=idx,
                                          columns=rr.Scalars.columns(scalars=col))
            for i in range(self.n):
                for key, (ts, vs) in zip(ENGINE_STATES, self.changes[i]):
                    if ts:
                        self.rec.send_columns(
                            f"engines/{i}/{key}",
                            indexes=[rr.TimeColumn("sim_time", duration=ts)],
                            columns=rr.StateChange.columns(state=vs))
            if self.cost:
                self.rec.send_columns("frame/cost_us", indexes=[rr.TimeColumn(
                    "sim_time", duration=self.cost_times)],
                    columns=rr.Scalars.columns(scalars=self.cost))
            if self.events:
                self.rec.send_columns(
                    "events", indexes=[rr.TimeColumn("sim_time",
                                                     duration=[t for t, _ in self.events])],
                    columns=rr.TextLog.columns(text=[s for _, s in self.events]))
        except Exception as exc:              # the SDK reports sink errors as its own types
            self._fail(exc)
        self.times = []
        self.engine = [[] for _ in range(self.n)]
        self.aircraft = []
        self.changes = self._no_changes()
        self.cost = []
        self.cost_times = []
        self.events = []

    def close(self) -> None:
        self.flush()
        if self.rec is not None:
            try:
                self.rec.flush()
                self.rec.disconnect()
            except Exception as exc:
                self._fail(exc)


class RecordingSink(Sink):
    """A flight's sink that records it: the traces and states from the engines' outputs and
    systems every `every` frames, the frame cost (the plug-in's own work) and the events every
    frame."""

    def __init__(self, path: Path, n_engines: int, every: int = 4, live: bool = False) -> None:
        self.rec = Recorder(path, n_engines, live=live)
        self.every = every
        self.flight = None
        self._cost_t = None                       # time of the last frame cost recorded

    def _cost(self, flight) -> None:
        if flight.last_cost is not None and flight.last_t_s != self._cost_t:
            self._cost_t = flight.last_t_s
            self.rec.cost_of_frame(flight.last_t_s, 1e6 * flight.last_cost.plugin_s)

    @property
    def ok(self) -> bool:
        return self.rec.ok

    @property
    def path(self) -> Path:
        return self.rec.path

    def begin(self, flight) -> None:
        self.flight = flight
        t0 = flight.t_s
        for i, o in enumerate(flight.prop.outs):
            if flight.running_at_start[i]:
                self.rec.event(t0, f"engine {i}: running at throttle "
                                   f"{flight.controls[i].throttle_norm:.2f} (N1 {o.n1_pct:.1f} %, "
                                   f"{o.thrust_lbf:.0f} lbf)")
            else:
                self.rec.event(t0, f"engine {i}: at rest ({o.phase})")
        if flight.trimmed:
            self.rec.event(t0, "trimmed for level flight at the initial condition")

    def frame(self, flight) -> None:
        self._cost(flight)                        # the previous frame's, complete now
        for t_ev, text in flight.events:
            self.rec.event(t_ev, text)
        if flight.frames % self.every:
            return
        prop = flight.prop
        rows = [engine_row(o, m, s) for o, m, s in zip(prop.outs, prop.model_codes, prop.systems)]
        bus = prop.bus
        states = [engine_states(o, s, bus.active_text(i) if bus.active[i] else "")
                  for i, (o, s) in enumerate(zip(prop.outs, prop.systems))]
        vg, vc, h, psi, r, _w, fuel = flight.aircraft()
        self.rec.frame(flight.t_s, rows, (h, vc, psi, r * 57.29577951308232, fuel,
                                          prop.duct_psig), states)

    def late_events(self, flight, events) -> None:
        for t_ev, text in events:
            self.rec.event(t_ev, text)

    def close(self) -> None:
        if self.flight is not None:
            self._cost(self.flight)
        self.rec.close()
