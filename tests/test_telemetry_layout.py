"""The recording's content and layout without JSBSim: a few hundred frames of engine and system
records of the contract (plugin/interfaces.py, plugin/installed.py, plugin/systems/*) fed to the
recorder, read back with rerun's own reader: every series with the values fed, the regimes and
alerts as named state lanes, the blueprint stored as an EICAS page."""

from __future__ import annotations

import math
import re
import subprocess
from types import SimpleNamespace

import pytest

from conftest import ROOT
from plugin.installed import InstalledOutputs
from plugin.interfaces import PHASE_CODES, PHASES, EngineOutputs
from plugin.systems.autostart import AutostartOutputs
from plugin.systems.indications import Alerts, Indicated
from plugin.systems.oil import OilOutputs
from plugin.systems.reverser import ReverserOutputs
from plugin.systems.start_air import ValveOutputs
from plugin.telemetry import (AIRCRAFT_SERIES, ALERTS, ENGINE_SERIES, ENGINE_STATES, Recorder,
                              RecordingSink, alert_label, blueprint, engine_row, engine_states)

N = 4
FRAMES = 300                     # 10 s at the 30 Hz recording rate
DT_S = 1.0 / 30.0


def degR(c: float) -> float:
    return (c + 273.15) * 1.8


def engine_out(**kw) -> EngineOutputs:
    """An EngineOutputs with the given fields (any others the record grows: 0)."""
    return EngineOutputs(**{**dict.fromkeys(EngineOutputs._fields, 0.0), **kw})


def phase_at(i: int, t: float) -> str:
    s = t - 0.5 * i                              # each engine starts half a second later
    return ("off" if s < 1.0 else "crank" if s < 3.0 else "lightoff" if s < 3.5
            else "start" if s < 6.0 else "run")


def alerts_at(i: int, t: float, phase: str) -> Alerts:
    fitted = i < 3                               # engine 3 has no reverser
    return Alerts(eng_fail=False, oil_pressure_low=phase in ("off", "crank", "lightoff"),
                  oil_temperature=False, oil_filter_bypass=False,
                  reverser_unlocked=fitted and 7.0 <= t < 8.5,
                  reverser_deployed=fitted and t >= 8.5,
                  starter_cutout=i == 0 and 6.5 <= t < 7.0,
                  egt_exceedance=i == 1 and 4.0 <= t < 5.0, autostart_fault=False)


def engine_at(i: int, k: int):
    """Engine i's outputs and systems in frame k: a start, then the reverser deployed."""
    t = k * DT_S
    ph = phase_at(i, t)
    n2 = min(62.0, 12.0 * max(0.0, t - 1.0 - 0.5 * i)) + 0.1 * i
    n1 = 0.5 * n2 + math.sin(t + i)
    egt_c = 20.0 + 45.0 * t + 7.0 * i
    o = engine_out(n1_pct=n1, n2_pct=n2, thrust_lbf=90.0 * n1 + i, fuel_flow_pph=24.0 * n2 + i,
                   egt_degR=degR(egt_c), p3_psia=14.7 + 0.7 * n2, phase=ph,
                   phase_code=PHASE_CODES[ph], lit=ph in ("start", "run"),
                   starter_engaged=ph in ("crank", "lightoff", "start"), off_map=False,
                   detail=None)
    oil = OilOutputs(pressure_psid=0.7 * n2 + 0.01 * i, temperature_degR=degR(15.0 + 2.0 * t + i),
                     quantity_qt=21.0 - 0.05 * n2 - 0.1 * i, filter_dp_psid=1.0 + 0.02 * n2,
                     filter_bypass=False, pump_air=False, heat_btu_s=0.3 * n2)
    rev = None if i == 3 else ReverserOutputs(
        position_norm=min(1.0, max(0.0, (t - 7.0) / 1.5)), locked=t < 7.0, deployed=t >= 8.5,
        in_transit=7.0 <= t < 8.5, reverse_power_norm=0.0, reverse_mode=t >= 7.0,
        forward_idle_hold=t >= 7.0, bypass_area_factor=1.0, effectiveness=0.0)
    opening = 1.0 if ph in ("crank", "lightoff", "start") else 0.0
    valve = ValveOutputs(valve_open_norm=opening, supply_psia=14.7 + 30.0 * opening,
                         starter_temp_degR=degR(15.0 + 4.0 * t + 0.5 * i), duty_exceeded=False,
                         torque_factor=1.0)
    auto = None if i >= 2 else AutostartOutputs(
        starter=opening > 0, ignition=opening > 0, cutoff=False,
        state="off" if ph == "off" else "motoring" if ph == "crank" else
        "fuel" if ph in ("lightoff", "start") else "done", attempt=1, fault=False, event="")
    ind = Indicated(n1_pct=n1 - 0.3, n2_pct=n2 - 0.2, egt_degR=degR(egt_c - 9.0),
                    fuel_flow_pph=24.0 * n2 - 11.0, oil_pressure_psid=0.7 * n2 - 0.4,
                    oil_temperature_degR=degR(14.0 + 2.0 * t + i),
                    oil_quantity_qt=21.1 - 0.05 * n2 - 0.1 * i, vibration_n1=0.02 * n1 + 0.1 * i,
                    vibration_n2=0.01 * n2 + 0.05, egt_max_degR=degR(egt_c - 9.0 + 0.5))
    return o, InstalledOutputs(oil, rev, valve, auto, ind, alerts_at(i, t, ph))


def model_code(i: int) -> int:
    return i % 2


def key(t) -> float:
    return round(t.total_seconds() if hasattr(t, "total_seconds") else t / 1e9, 6)


def present(v) -> bool:
    return v is not None and not (isinstance(v, float) and math.isnan(v))


def read_back(path, contents: str, index="sim_time"):
    import rerun as rr
    with rr.server.Server(host="127.0.0.1", datasets={"d": [str(path)]}) as srv:
        ds = rr.catalog.CatalogClient(srv.url()).get_dataset("d")
        return ds.filter_contents(contents).reader(index=index).to_pandas()


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    """A recording of FRAMES frames (flushed in batches of 128 and a remainder), what was fed,
    and its frames read back."""
    path = tmp_path_factory.mktemp("rec") / "layout.rrd"
    rec = Recorder(path, N, flush_frames=128)
    fed = {}
    for k in range(FRAMES):
        t = k * DT_S
        eng = [engine_at(i, k) for i in range(N)]
        rows = [engine_row(o, model_code(i), s) for i, (o, s) in enumerate(eng)]
        states = [engine_states(o, s) for o, s in eng]
        aircraft = (1000.0 + 2.0 * t, 140.0 + t, 90.0 + 0.1 * t, 0.2 * math.sin(t),
                    25000.0 - 3.0 * t, 40.0 - 0.5 * t)
        rec.frame(t, rows, aircraft, states)
        fed[round(t, 6)] = (rows, states, aircraft)
        if k % 60 == 0:
            rec.event(t, f"tick {k}")
    rec.close()
    assert rec.ok
    df = read_back(path, "/**")
    return SimpleNamespace(path=path, fed=fed, df=df)


def test_engine_row_takes_each_series_from_its_record():
    o = engine_out(n1_pct=1.0, n2_pct=2.0, thrust_lbf=3.0, fuel_flow_pph=4.0, egt_degR=degR(5.0),
                   phase="windmill", phase_code=PHASE_CODES["windmill"])
    s = InstalledOutputs(
        oil=OilOutputs(6.0, degR(7.0), 8.0, 0.5, False, False, 0.1),
        reverser=ReverserOutputs(0.25, False, False, True, 0.0, True, True, 1.0, 0.0),
        valve=ValveOutputs(0.75, 30.0, degR(9.0), False, 1.0), autostart=None,
        indicated=Indicated(10.0, 11.0, degR(12.0), 13.0, 14.0, degR(15.0), 16.0, 1.7, 1.8,
                            degR(19.0)),
        alerts=Alerts(*(False,) * len(Alerts._fields)))
    row = engine_row(o, 1, s)
    assert row._fields == ENGINE_SERIES
    expect = {"n1": 1.0, "n2": 2.0, "thrust_lbf": 3.0, "fuel_flow_pph": 4.0, "egt_degC": 5.0,
              "phase": 5.0, "model": 1.0, "oil_pressure_psi": 6.0, "oil_temperature_degC": 7.0,
              "oil_quantity_qt": 8.0, "reverser_pos": 0.25, "start_valve_open": 0.75,
              "starter_temp_degC": 9.0, "ind_n1": 10.0, "ind_n2": 11.0, "ind_egt_degC": 12.0,
              "ind_fuel_flow_pph": 13.0, "ind_oil_pressure_psi": 14.0,
              "ind_oil_temperature_degC": 15.0, "ind_oil_quantity_qt": 16.0, "vib_n1": 1.7,
              "vib_n2": 1.8, "ind_egt_max_degC": 19.0}
    assert set(expect) == set(ENGINE_SERIES)
    for name, v in expect.items():
        assert getattr(row, name) == pytest.approx(v, abs=1e-9), name
    assert engine_row(o, 0, s._replace(reverser=None)).reverser_pos == 0.0   # none fitted
    on = s._replace(alerts=s.alerts._replace(oil_pressure_low=True))
    states = dict(zip(ENGINE_STATES, engine_states(o, on)))
    assert states["regime"] == "windmill" and states["autostart"] == ""
    assert states["alert/oil_pressure_low"] == "oil_pressure_low"
    assert states["alert/eng_fail"] == ""


def test_every_series_reads_back_with_the_values_fed(flight):
    df = flight.df
    times = [key(t) for t in df["sim_time"]]
    assert sorted(set(times)) == sorted(flight.fed)              # every frame, none lost
    for i in range(N):
        for j, name in enumerate(ENGINE_SERIES):
            col = df[f"/engines/{i}/{name}:Scalars:scalars"]
            got = [(t, v) for t, v in zip(times, col) if present(v)]
            assert len(got) == FRAMES, (i, name)
            for t, v in got:
                assert float(v[0]) == pytest.approx(flight.fed[t][0][i][j], rel=1e-9,
                                                    abs=1e-9), (i, name, t)
    for j, name in enumerate(AIRCRAFT_SERIES):
        col = df[f"/aircraft/{name}:Scalars:scalars"]
        got = [(t, v) for t, v in zip(times, col) if present(v)]
        assert len(got) == FRAMES, name
        for t, v in got:
            assert float(v[0]) == pytest.approx(flight.fed[t][2][j], rel=1e-9), (name, t)
    assert "duct_pressure_psig" in AIRCRAFT_SERIES


def changes(df, column):
    """The (time, state) entries of a state column, in time order."""
    return sorted((key(t), str(v[0])) for t, v in zip(df["sim_time"], df[column]) if present(v))


def fed_changes(flight, i, k):
    """The changes of engine i's state k in what was fed (the first frame included)."""
    out, last = [], None
    for t in sorted(flight.fed):
        s = flight.fed[t][1][i][k]
        if s != last:
            out.append((t, s))
            last = s
    return out


def test_regimes_are_named_states_recorded_where_they_change(flight):
    k = ENGINE_STATES.index("regime")
    for i in range(N):
        got = changes(flight.df, f"/engines/{i}/regime:StateChange:state")
        assert got == fed_changes(flight, i, k)
        assert [s for _, s in got] == ["off", "crank", "lightoff", "start", "run"]
    got = changes(flight.df, "/engines/0/autostart:StateChange:state")
    assert [s for _, s in got] == ["off", "motoring", "fuel", "done"]
    assert changes(flight.df, "/engines/3/autostart:StateChange:state") == [(0.0, "")]  # none
    conf = read_back(flight.path, "/engines/1/regime", index=None)
    assert list(conf["/engines/1/regime:StateConfiguration:values"][0]) == list(PHASES)
    assert list(conf["/engines/1/regime:StateConfiguration:labels"][0]) == list(PHASES)


def test_alerts_are_lanes_named_by_their_message(flight):
    for i in range(N):
        for k, name in enumerate(ENGINE_STATES):
            if not name.startswith("alert/"):
                continue
            got = changes(flight.df, f"/engines/{i}/{name}:StateChange:state")
            assert got == fed_changes(flight, i, k), (i, name)
            assert {s for _, s in got} <= {"", name.removeprefix("alert/")}
    lane = changes(flight.df, "/engines/1/alert/egt_exceedance:StateChange:state")
    assert lane == [(0.0, ""), (pytest.approx(4.0), "egt_exceedance"), (pytest.approx(5.0), "")]
    never = changes(flight.df, "/engines/2/alert/eng_fail:StateChange:state")
    assert never == [(0.0, "")]                                  # a lane, always off
    assert changes(flight.df, "/engines/3/alert/reverser_deployed:StateChange:state") == \
        [(0.0, "")]                                              # no reverser fitted
    conf = read_back(flight.path, "/engines/0/alert/**", index=None)
    for a in ALERTS:
        assert list(conf[f"/engines/0/alert/{a}:StateConfiguration:values"][0]) == [a]
        assert list(conf[f"/engines/0/alert/{a}:StateConfiguration:labels"][0]) == \
            [alert_label(a)]
    assert alert_label("oil_pressure_low") == "OIL PRESSURE LOW"    # the events' spelling


EICAS_ROWS = ["N1 %", "EGT C", "N2 %", "fuel flow pph", "oil pressure psi", "oil temperature C",
              "oil quantity qt", "vibration"]
SYSTEM_ROWS = ["thrust lbf", "reverser and start valve", "starter temperature C"]
AIRCRAFT_VIEWS = ["altitude ft", "airspeed kt", "heading deg", "yaw rate deg/s", "fuel lb",
                  "duct pressure psig"]


def test_blueprint_is_stored_as_an_eicas_page(flight):
    out = subprocess.run([str(ROOT / ".venv" / "bin" / "rerun"), "rrd", "print", "-vvv",
                          str(flight.path)], capture_output=True, text=True, timeout=60).stdout
    views = re.findall(r"┆ \[(\w+)\]\s*┆ \[([^\]]+)\]\s*┆ \[(/[^\]]*)\]", out)
    expect = [("TimeSeries", f"{title} eng {i}", f"/engines/{i}")
              for title in EICAS_ROWS + SYSTEM_ROWS for i in range(N)]
    expect += [("StateTimeline", "regime, autostart, malfunctions", "/engines")]
    expect += [("StateTimeline", f"alerts eng {i}", f"/engines/{i}/alert") for i in range(N)]
    expect += [("TimeSeries", title, "/aircraft") for title in AIRCRAFT_VIEWS]
    expect += [("TimeSeries", "frame cost us", "/frame")] + [("TextLog", "events", "/events")] * 2
    assert sorted(views) == sorted(expect)
    for tab in ("EICAS", "engine systems", "alerts and events", "aircraft"):
        assert f"[{tab}]" in out


def test_blueprint_order_primary_then_secondary_engines_side_by_side():
    root = blueprint(N).root_container
    assert [t.name for t in root.contents] == ["EICAS", "engine systems", "alerts and events",
                                               "aircraft"]
    eicas, systems, alerts, aircraft = root.contents
    primary, secondary = eicas.contents
    rows = primary.contents + secondary.contents
    assert [r.name for r in primary.contents] == ["N1 %", "EGT C"]
    assert [r.name for r in rows] == EICAS_ROWS
    for r in rows + systems.contents[:3] + alerts.contents[:1]:
        assert r.kind.name == "Horizontal" and len(r.contents) == N        # side by side
        assert [str(v.origin) for v in r.contents][0].startswith("/engines/0")
        assert [str(v.origin) for v in r.contents][-1].startswith(f"/engines/{N - 1}")
    n1 = [str(c) for c in rows[0].contents[2].contents]
    assert n1 == ["/engines/2/ind_n1", "/engines/2/n1"]          # indicated, and the truth
    egt = [str(c) for c in rows[1].contents[0].contents]
    assert egt == ["/engines/0/ind_egt_degC", "/engines/0/egt_degC", "/engines/0/ind_egt_max_degC"]
    grid = aircraft.contents[0]
    assert [v.name for v in grid.contents] == AIRCRAFT_VIEWS
    assert all(len(v.contents) == 1 for v in grid.contents)      # one unit per view


class FakeFlight:
    """What RecordingSink reads from a flight (app.Flight's attributes), nothing more."""

    def __init__(self):
        self.t_s = 0.0
        self.frames = 0
        self.events = []
        self.last_cost = None
        self.last_t_s = 0.0
        self.running_at_start = [False] * N
        self.controls = [SimpleNamespace(throttle_norm=0.0)] * N
        self.trimmed = False
        from plugin.malfunctions import load_bus
        bus = load_bus(["cf6-class"] * N, {"cf6-class": ROOT / "engines" / "cf6-class"})
        self.prop = SimpleNamespace(outs=[], model_codes=[model_code(i) for i in range(N)],
                                    systems=[], duct_psig=0.0, bus=bus)
        self.set(0)

    def set(self, k):
        eng = [engine_at(i, k) for i in range(N)]
        self.prop.outs = [o for o, _ in eng]
        self.prop.systems = [s for _, s in eng]
        self.prop.duct_psig = 45.0 - 0.25 * k
        self.t_s = k / 120.0
        self.frames = k
        self.events = [(self.t_s, "engine 0: OIL PRESSURE LOW cleared")] if k == 8 else []
        if k == 12:                                   # a malfunction on engine 1 from frame 12
            from plugin.malfunctions import FrameContext, insert
            self.prop.bus.submit(insert(1, "oil-filter-clog", 0.5))
            self.prop.bus.update(self.t_s, 1 / 120.0,
                                 [FrameContext(20, 60, True, "run", 900, 0, 30)] * N)

    def aircraft(self):
        return (0.0, 120.0, 15.0, 270.0, 0.01, 0.0, 30000.0)     # vg, vc, h, psi, r, w, fuel


def test_recording_sink_records_the_systems_and_the_duct_of_a_flight(tmp_path):
    path = tmp_path / "sink.rrd"
    sink, fl = RecordingSink(path, N, every=4), FakeFlight()
    sink.begin(fl)
    for k in range(1, 41):
        fl.set(k)
        sink.frame(fl)
    sink.close()
    assert sink.ok
    df = read_back(path, "/**")
    times = [key(t) for t in df["sim_time"]]
    duct = [(t, float(v[0])) for t, v in
            zip(times, df["/aircraft/duct_pressure_psig:Scalars:scalars"]) if present(v)]
    expect = [(round(k / 120.0, 6), 45.0 - 0.25 * k) for k in range(4, 41, 4)]   # every 4th
    assert sorted(duct) == expect                  # exact: 45 - k/4 is a binary fraction
    oil = [float(v[0]) for v in df["/engines/2/oil_pressure_psi:Scalars:scalars"] if present(v)]
    assert oil == pytest.approx([engine_at(2, k)[1].oil.pressure_psid for k in range(4, 41, 4)])
    texts = " ".join(str(v[0]) for v in df["/events:TextLog:text"] if present(v))
    assert "OIL PRESSURE LOW cleared" in texts and "engine 3: at rest (off)" in texts
    lane = [(t, str(v[0])) for t, v in zip(times, df["/engines/1/malfunctions:StateChange:state"])
            if present(v)]
    assert ("oil-filter-clog=0.5" in [v for _, v in lane]
            and min(t for t, v in lane if v == "oil-filter-clog=0.5") == round(12 / 120.0, 6))
