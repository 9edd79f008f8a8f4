"""Every flight leaves a Rerun recording: read back with rerun-sdk and checked against the CSV of
the same flight; events and blueprint stored; faults handled."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import ROOT, cli

pytestmark = pytest.mark.slow          # flies JSBSim (the integration part)
from plugin.telemetry import ENGINE_SERIES


def read_back(path, contents: str):
    import rerun as rr
    with rr.server.Server(host="127.0.0.1", datasets={"d": [str(path)]}) as srv:
        ds = rr.catalog.CatalogClient(srv.url()).get_dataset("d")
        return ds.filter_contents(contents).reader(index="sim_time").to_pandas()


def seconds(series) -> list[float]:
    return [t.total_seconds() if hasattr(t, "total_seconds") else t / 1e9 for t in series]


@pytest.fixture
def roll(flights):
    f = flights("b747p_takeoff_roll.xml", record=True)       # the flight test_fly uses too
    return f.rrd, f.rows, f


@pytest.mark.xdist_group("takeoff_roll")   # shares one flight
def test_recording_path_is_printed(roll):
    rrd, _, proc = roll
    assert f"recording: {rrd}" in proc.stdout and rrd.stat().st_size > 0


@pytest.mark.xdist_group("takeoff_roll")   # shares one flight
def test_every_engine_series_equals_the_csv(roll):
    rrd, rows, _ = roll
    csv_at = {round(float(r["time_s"]), 6): r for r in rows}
    names = {"n1": "n1", "n2": "n2", "thrust_lbf": "thrust-lbs", "fuel_flow_pph": "fuel-flow-pph",
             "egt_degC": "egt-degC", "phase": "phase", "model": "model"}
    assert set(names) <= set(ENGINE_SERIES)      # the systems' series: test_telemetry_layout
    for i in range(4):
        df = read_back(rrd, f"/engines/{i}/**")
        times = seconds(df["sim_time"])
        assert len(times) >= 890                         # 30 s at 30 Hz
        matched = 0
        for key, prop in names.items():
            col = df[f"/engines/{i}/{key}:Scalars:scalars"]
            for t, v in zip(times, col):
                r = csv_at.get(round(t, 6))
                if r is None or v is None:
                    continue
                assert float(v[0]) == pytest.approx(float(r[f"propulsion/engine[{i}]/{prop}"]),
                                                    rel=1e-7, abs=1e-6)
                matched += 1
        assert matched >= 7 * 890


@pytest.mark.xdist_group("takeoff_roll")   # shares one flight
def test_aircraft_and_frame_series_and_events(roll):
    rrd, _, _ = roll
    df = read_back(rrd, "/aircraft/**")
    for key in ("altitude_ft", "cas_kt", "heading_deg", "yaw_rate_dps", "fuel_lbs",
                "duct_pressure_psig"):
        assert f"/aircraft/{key}:Scalars:scalars" in df.columns
    assert "/frame/cost_us:Scalars:scalars" in read_back(rrd, "/frame/**").columns
    ev = read_back(rrd, "/events")
    texts = " ".join(str(v[0]) for v in ev["/events:TextLog:text"] if v is not None)
    for i in range(4):
        assert f"engine {i}: running at throttle 1.00" in texts


@pytest.mark.xdist_group("takeoff_roll")   # shares one flight
def test_blueprint_is_stored(roll):
    rrd, _, _ = roll
    out = subprocess.run([str(ROOT / ".venv" / "bin" / "rerun"), "rrd", "print", "-v", str(rrd)],
                         capture_output=True, text=True, timeout=60).stdout
    assert "Blueprint" in out
    # EICAS: 8 parameter rows x 4 engines; systems: 3 rows x 4 and the regime lanes; the alert
    # lanes of 4 engines and the events; the aircraft: 6 views, the frame cost and the events
    assert out.count("@ViewBlueprint:class_identifier") == 8 * 4 + 3 * 4 + 1 + 4 + 1 + 6 + 1 + 1


def test_unwritable_recording_path_warns_and_flies(tmp_path):
    script = tmp_path / "short.xml"
    script.write_text((ROOT / "scripts" / "b747p_takeoff_roll.xml").read_text()
                      .replace('end="30.0"', 'end="2.0"'))
    proc = cli("fly", str(script), "--rerun", "/proc/x.rrd")     # a folder nobody can write
    assert "warning: recording to /proc/x.rrd failed" in proc.stderr
    assert "2.0 s flown" in proc.stdout and "recording:" not in proc.stdout


def test_interrupted_flight_leaves_a_readable_recording(tmp_path):
    """Ctrl-C in the middle of a flight: exit status 130, and the recording holds every traced
    frame up to the interrupt (30 Hz over the time flown), none lost."""
    import re
    rrd = tmp_path / "cut.rrd"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", "plugin", "fly",
                             str(ROOT / "scripts" / "b747p_engine_out_hold.xml"), "--rerun",
                             str(rrd)], cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and (not rrd.exists() or rrd.stat().st_size < 20_000):
        time.sleep(0.2)
    time.sleep(2.0)                                  # a few seconds of flight, unflushed
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    flown = float(re.search(r"([\d.]+) s flown, \d+ frames \(interrupted\)", out).group(1))
    assert 1.0 < flown < 300.0
    df = read_back(rrd, "/engines/0/**")
    assert len(df) >= 30.0 * flown - 2


def test_view_refuses_a_missing_file():
    proc = cli("view", "/no/such/file.rrd", check=False)
    assert proc.returncode == 2 and "no such recording" in proc.stderr


@pytest.mark.xdist_group("takeoff_roll")   # shares one flight
def test_frame_cost_is_recorded_every_frame(roll):
    rrd, _, _ = roll
    df = read_back(rrd, "/frame/**")
    assert df["/frame/cost_us:Scalars:scalars"].notna().sum() >= 3590     # 30 s at 120 Hz
