"""Rerun adapter: a flight's traces, events and frame costs, recorded in batches.

Values are buffered per series and sent as columns (`send_columns`) every `flush_frames` recorded
frames, never one call per scalar. The recording opens on a stored blueprint laid out like an
engine display: one time-series view per engine parameter with the four engines together in fixed
colours, an aircraft view and the event log. Any write failure (unwritable folder, full disk)
gives one warning and the flight goes on without the recording.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .interfaces import Sink

ENGINE_SERIES = ("n1", "n2", "thrust_lbf", "fuel_flow_pph", "egt_degC", "phase", "model")
AIRCRAFT_SERIES = ("altitude_ft", "cas_kt", "heading_deg", "yaw_rate_dps", "fuel_lbs")
ENGINE_COLOURS = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40))
DISPLAY = (("N1 %", "n1"), ("EGT C", "egt_degC"), ("N2 %", "n2"),
           ("fuel flow pph", "fuel_flow_pph"), ("thrust lbf", "thrust_lbf"),
           ("phase", "phase"))


def blueprint(n_engines: int):
    import rerun.blueprint as rrb
    views = [rrb.TimeSeriesView(name=title, origin="/engines",
                                contents=[f"/engines/{i}/{key}" for i in range(n_engines)])
             for title, key in DISPLAY]
    return rrb.Blueprint(rrb.Vertical(
        rrb.Grid(*views),
        rrb.Horizontal(rrb.TimeSeriesView(name="aircraft", origin="/aircraft"),
                       rrb.TextLogView(name="events", origin="/events"),
                       rrb.TimeSeriesView(name="frame cost us", origin="/frame")),
        row_shares=[3, 1]), collapse_panels=True)


class Recorder:
    def __init__(self, path: Path, n_engines: int, live: bool = False,
                 flush_frames: int = 600) -> None:
        self.path = path
        self.n = n_engines
        self.flush_frames = flush_frames
        self.ok = True
        self.rec = None
        self.times: list[float] = []
        self.engine = [[[] for _ in ENGINE_SERIES] for _ in range(n_engines)]
        self.aircraft = [[] for _ in AIRCRAFT_SERIES]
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
            for i in range(n_engines):
                for key in ENGINE_SERIES:
                    self.rec.log(f"engines/{i}/{key}", rr.SeriesLines(
                        colors=[ENGINE_COLOURS[i % 4]], names=[f"engine {i}"]), static=True)
        except OSError as exc:
            self._fail(exc)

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

    def frame(self, t: float, engine_values, aircraft_values) -> None:
        """The traces, at the recording rate."""
        if not self.ok:
            return
        self.times.append(t)
        for i, vals in enumerate(engine_values):
            for buf, v in zip(self.engine[i], vals):
                buf.append(v)
        for buf, v in zip(self.aircraft, aircraft_values):
            buf.append(v)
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
                for i in range(self.n):
                    for key, buf in zip(ENGINE_SERIES, self.engine[i]):
                        self.rec.send_columns(f"engines/{i}/{key}", indexes=idx,
                                              columns=rr.Scalars.columns(scalars=buf))
                for key, buf in zip(AIRCRAFT_SERIES, self.aircraft):
                    self.rec.send_columns(f"aircraft/{key}", indexes=idx,
                                          columns=rr.Scalars.columns(scalars=buf))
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
        self.engine = [[[] for _ in ENGINE_SERIES] for _ in range(self.n)]
        self.aircraft = [[] for _ in AIRCRAFT_SERIES]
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
    """A flight's sink that records it: the traces from the engines' outputs every `every`
    frames, the frame cost (the plug-in's own work) and the events every frame."""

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
        engine_values = [(o.n1_pct, o.n2_pct, o.thrust_lbf, o.fuel_flow_pph,
                          o.egt_degR / 1.8 - 273.15, float(o.phase_code), float(m))
                         for o, m in zip(prop.outs, prop.model_codes)]
        vg, vc, h, psi, r, _w, fuel = flight.aircraft()
        self.rec.frame(flight.t_s, engine_values, (h, vc, psi, r * 57.29577951308232, fuel))

    def close(self) -> None:
        if self.flight is not None:
            self._cost(self.flight)
        self.rec.close()
