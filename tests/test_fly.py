"""`python -m plugin fly`: four cf6-class engines in a real JSBSim B747P."""

from __future__ import annotations

import re

import jsbsim
import pytest

from conftest import ROOT, csv_rows, run_cli
from plugin import bridge


@pytest.fixture(scope="module")
def takeoff_roll():
    proc = run_cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_takeoff_roll.xml"), "--csv", "-")
    return csv_rows(proc.stdout), proc.stderr


def stock_b747_vg_at(t_s: float) -> float:
    fdm = jsbsim.FGFDMExec(None, None)
    fdm.set_debug_level(0)
    assert fdm.load_model("B747") and fdm.load_ic("reset00", True) and fdm.run_ic()
    fdm["propulsion/set-running"] = -1
    for i in range(4):
        fdm[f"fcs/throttle-cmd-norm[{i}]"] = 1.0
    while fdm.get_sim_time() < t_s - 1e-9:
        fdm.run()
    return fdm["velocities/vg-fps"]


def test_take_off_roll_against_the_stock_b747(takeoff_roll):
    rows, report = takeoff_roll
    last = rows[-1]
    assert float(last["time_s"]) == pytest.approx(30.0, abs=0.01)
    assert float(last["velocities/vg-fps"]) == pytest.approx(stock_b747_vg_at(30.0), rel=0.15)
    assert abs(float(last["velocities/r-rad_sec"])) < 1e-3      # symmetric thrust: no yaw
    for i in range(4):
        assert float(last[f"propulsion/engine[{i}]/n1"]) > 99.0
        assert float(last[f"propulsion/engine[{i}]/running"]) == 1.0
    assert "engine work median" in report


def test_fuel_drawn_equals_the_integral_of_fuel_flow(takeoff_roll):
    rows, _ = takeoff_roll
    dt = float(rows[1]["time_s"]) - float(rows[0]["time_s"])
    flow = sum(float(r[f"propulsion/engine[{i}]/fuel-flow-rate-pps"]) for r in rows[1:]
               for i in range(4)) * dt
    drawn = float(rows[0]["fuel_total_lbs"]) - float(rows[-1]["fuel_total_lbs"])
    assert drawn == pytest.approx(flow, rel=0.005)
    lost = float(rows[0]["inertia/weight-lbs"]) - float(rows[-1]["inertia/weight-lbs"])
    assert lost == pytest.approx(drawn, rel=1e-4)          # the mass follows (CSV precision)


def test_unknown_aircraft_is_refused(tmp_path):
    script = tmp_path / "s.xml"
    script.write_text('<runscript name="x"><use aircraft="C172" initialize="reset00"/>'
                      '<run start="0" end="1" dt="0.01"/></runscript>')
    proc = run_cli("fly", "--no-rerun", str(script), check=False)
    assert proc.returncode == 2 and "is not one of the plug-in's aircraft" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_icd_and_bridge_agree():
    text = (ROOT / "docs" / "ICD.md").read_text()
    rows = re.findall(r"^\| `([^`]+)` \| ([^|]+) \| ([^|]+) \| ([^|]+) \| ([^|]+) \|$", text, re.M)
    documented = {r[0]: tuple(c.strip() for c in r[1:]) for r in rows}
    tables = bridge.ENGINE_COMMANDS + bridge.ENGINE_OUTPUTS + (bridge.FORCE,) + bridge.SIMULATION \
        + bridge.AUTOPILOT \
        + bridge.FLIGHT_INPUTS + (bridge.TANK,)
    assert documented == {t[0]: tuple(t[1:]) for t in tables}


def test_a_property_outside_the_icd_is_refused(tmp_path):
    script = tmp_path / "s.xml"
    script.write_text('<runscript name="x"><use aircraft="B747P" initialize="reset00"/>'
                      '<run start="0" end="1" dt="0.0083333333333">'
                      '<event name="e"><condition>propulsion/engine[0]/n1 ge 50</condition>'
                      '<set name="propulsion/engine[1]/oil-pressure-psi" value="3"/></event>'
                      '</run></runscript>')
    proc = run_cli("fly", "--no-rerun", str(script), check=False)
    assert proc.returncode == 2, proc.stderr
    assert "propulsion/engine[1]/oil-pressure-psi is not in the interface" in proc.stderr


def test_accel_decel_scenario_prints_part60_times():
    proc = run_cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_accel_decel.xml"))
    out = proc.stdout
    for i in range(4):
        acc = re.search(rf"engine {i} acceleration at 5.00 s: thrust Ti ([\d.]+) s Tt ([\d.]+) s",
                        out)
        dec = re.search(rf"engine {i} deceleration at 25.0\d s: thrust Ti ([\d.]+) s Tt ([\d.]+) s",
                        out)
        assert acc and dec, out
        ti, tt = float(acc.group(1)), float(acc.group(2))
        assert 0.0 < ti < tt <= 5.0          # 14 CFR 33.73-class acceleration
        assert 0.0 < float(dec.group(1)) < float(dec.group(2))


@pytest.mark.parametrize("ic", ["climb-10k", "cruise-fl350"])
def test_set_running_in_flight_starts_balanced(tmp_path, ic):
    sets = "".join(f'<set name="propulsion/engine[{i}]/set-running" value="1"/>'
                   f'<set name="fcs/throttle-cmd-norm[{i}]" value="0.8"/>' for i in range(4))
    script = tmp_path / "s.xml"
    script.write_text(f'<runscript name="x"><use aircraft="B747P" initialize="{ic}"/>'
                      '<run start="0" end="1.0" dt="0.008333333333333333"><event name="e">'
                      '<condition>simulation/sim-time-sec ge 0</condition>' + sets +
                      '</event></run></runscript>')
    rows = csv_rows(run_cli("fly", "--no-rerun", str(script), "--csv", "-", "--quiet").stdout)
    for i in range(4):
        f0 = float(rows[0][f"propulsion/engine[{i}]/thrust-lbs"])
        f1 = float(rows[-1][f"propulsion/engine[{i}]/thrust-lbs"])
        assert f0 > 1000.0
        assert abs(f1 / f0 - 1.0) < 0.01


@pytest.mark.parametrize("ic,how", [("climb-10k", "option"), ("climb-10k", "property")])
def test_trim_gives_hands_off_level_flight(tmp_path, ic, how):
    sets = "".join(f'<set name="propulsion/engine[{i}]/set-running" value="1"/>' for i in range(4))
    if how == "property":
        sets += '<set name="simulation/plugin-trim" value="1"/>'
    script = tmp_path / "s.xml"
    script.write_text(f'<runscript name="x"><use aircraft="B747P" initialize="{ic}"/>'
                      '<run start="0" end="30.0" dt="0.008333333333333333"><event name="e">'
                      '<condition>simulation/sim-time-sec ge 0</condition>' + sets +
                      '</event></run></runscript>')
    args = ["fly", "--no-rerun", str(script), "--csv", "-", "--quiet", "--every", "120"]
    rows = csv_rows(run_cli(*(args + (["--trim"] if how == "option" else []))).stdout)
    h = [float(r["position/h-sl-ft"]) for r in rows]
    vc = [float(r["velocities/vc-kts"]) for r in rows]
    assert max(h) - min(h) < 100.0
    assert max(vc) - min(vc) < 2.0
    thr = float(rows[-1]["propulsion/engine[0]/n1"])
    assert 40.0 < thr < 100.0                     # a cruise-like fan speed, not idle or maximum


def test_trim_on_the_ground_is_refused():
    proc = run_cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_takeoff_roll.xml"), "--trim", check=False)
    assert proc.returncode == 2 and "on the ground" in proc.stderr


def test_trim_refuses_a_level_flight_the_engines_cannot_hold(tmp_path):
    """At FL350 / M0.80 the JSBSim B747 airframe needs more thrust than four cf6-class engines
    give at maximum climb there: the trim says so rather than flying off level."""
    sets = "".join(f'<set name="propulsion/engine[{i}]/set-running" value="1"/>' for i in range(4))
    script = tmp_path / "s.xml"
    script.write_text('<runscript name="x"><use aircraft="B747P" initialize="cruise-fl350"/>'
                      '<run start="0" end="1.0" dt="0.008333333333333333"><event name="e">'
                      '<condition>simulation/sim-time-sec ge 0</condition>' + sets +
                      '</event></run></runscript>')
    proc = run_cli("fly", "--no-rerun", str(script), "--trim", check=False)
    assert proc.returncode == 2 and "outside the engines' idle-to-maximum range" in proc.stderr


def test_autopilot_holds_altitude_and_heading_with_an_engine_out():
    """The 5-minute hands-off hold at climb-10k with engine 0 shut down (windmilling): altitude
    within 300 ft, heading within 5 degrees of engagement."""
    rows = csv_rows(run_cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_engine_out_hold.xml"),
                            "--csv", "-", "--quiet", "--every", "120").stdout)
    assert float(rows[-1]["time_s"]) == pytest.approx(300.0, abs=0.05)
    assert float(rows[-1]["propulsion/engine[0]/phase"]) == 5.0       # engine 0 windmills
    assert float(rows[-1]["propulsion/engine[0]/thrust-lbs"]) < 0.0   # and drags
    engaged = [r for r in rows if float(r["time_s"]) >= 1.0]
    h0, psi0 = float(engaged[0]["position/h-sl-ft"]), float(engaged[0]["attitude/psi-deg"])
    assert max(abs(float(r["position/h-sl-ft"]) - h0) for r in engaged) < 300.0
    assert max(abs(float(r["attitude/psi-deg"]) - psi0) for r in engaged) < 5.0


def test_autopilot_follows_new_setpoints(tmp_path):
    text = (ROOT / "scripts" / "b747p_engine_out_hold.xml").read_text()
    old = '<set name="propulsion/engine[0]/cutoff-cmd" value="1"/>'
    assert old in text
    text = text.replace(old,
                        '<set name="ap/heading-setpoint-deg" value="170"/>'
                        '<set name="ap/altitude-setpoint-ft" value="10500"/>')
    text = text.replace('end="300.0"', 'end="120.0"')
    script = tmp_path / "s.xml"
    script.write_text(text)
    last = csv_rows(run_cli("fly", "--no-rerun", str(script), "--csv", "-", "--quiet", "--every", "120").stdout)[-1]
    assert float(last["attitude/psi-deg"]) == pytest.approx(170.0, abs=1.0)
    assert float(last["position/h-sl-ft"]) == pytest.approx(10500.0, abs=50.0)


def test_engine_cut_at_v1_yaws_toward_the_dead_engine_until_rudder():
    """Engine 0 (left outboard) cut at 140 kt: the heading falls (yaw to the left) until the
    rudder, 1.5 s later, stops and reverses the yaw; the take-off continues on three engines."""
    rows = csv_rows(run_cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_engine_cut_v1.xml"),
                            "--csv", "-", "--quiet", "--every", "12").stdout)
    t = [float(r["time_s"]) for r in rows]
    vc = [float(r["velocities/vc-kts"]) for r in rows]
    psi = [float(r["attitude/psi-deg"]) for r in rows]
    yaw = [float(r["velocities/r-rad_sec"]) for r in rows]
    i_cut = next(i for i, v in enumerate(vc) if v >= 140.0)
    before = psi[i_cut]
    window = [i for i in range(len(t)) if t[i_cut] < t[i] <= t[i_cut] + 1.5]
    assert min(yaw[i] for i in window) < -0.01                  # yawing toward engine 0
    assert psi[window[-1]] < before - 0.5
    i_min = min(range(i_cut, len(t)), key=lambda i: psi[i])
    assert t[i_min] - t[i_cut] < 10.0                         # the rudder stops the swing
    assert before - psi[i_min] < 10.0
    assert any(yaw[i] > 0.0 for i in range(i_min, len(t)))    # and brings the nose back
    last = rows[-1]
    assert float(last["position/h-sl-ft"]) > 800.0            # the take-off went on
    assert float(last["propulsion/engine[0]/phase"]) == 5.0   # engine 0 windmills
    assert all(float(last[f"propulsion/engine[{i}]/phase"]) == 4.0 for i in (1, 2, 3))
    assert abs(float(last["attitude/psi-deg"]) - 150.0) < 3.0


@pytest.mark.parametrize("model", ["aerothermo", "tf"])
def test_inflight_shutdown_windmill_and_relight(model):
    rows = csv_rows(run_cli("fly", "--no-rerun", "--model", model,
                            str(ROOT / "scripts" / "b747p_inflight_relight.xml"),
                            "--csv", "-", "--quiet", "--every", "60").stdout)
    ph = [float(r["propulsion/engine[2]/phase"]) for r in rows]
    t = [float(r["time_s"]) for r in rows]
    seq = [p for i, p in enumerate(ph) if i == 0 or p != ph[i - 1]]
    assert seq == [4.0, 5.0, 2.0, 3.0, 4.0], seq    # run, windmill, lightoff, start, run
    t_wm = next(ti for ti, p in zip(t, ph) if p == 5.0)
    t_back = next(ti for ti, p in zip(t, ph) if ti > 70.0 and p == 4.0)
    assert t_wm - 10.0 < 1.0 and t_back - 70.0 < 60.0
    wm = [r for r, ti in zip(rows, t) if 40.0 <= ti < 70.0]
    assert all(float(r["propulsion/engine[2]/thrust-lbs"]) < 0.0 for r in wm)
    assert 10.0 < float(wm[-1]["propulsion/engine[2]/n1"]) < 40.0
    h = [float(r["position/h-sl-ft"]) for r in rows if float(r["time_s"]) >= 1.0]
    assert max(abs(v - 10000.0) for v in h) < 300.0
    assert float(rows[-1]["propulsion/engine[2]/thrust-lbs"]) > 10000.0


def test_an_engine_whose_tank_runs_dry_flames_out(tmp_path):
    """Tank 0 (engine 0's feed) holds 60 lb at take-off thrust (about 11 s of fuel): engine 0
    flames out when it has burnt them and runs down; the others keep running."""
    script = tmp_path / "dry.xml"
    text = (ROOT / "scripts" / "b747p_takeoff_roll.xml").read_text().replace(
        '<set name="fcs/throttle-cmd-norm[0]" value="1"/>',
        '<set name="fcs/throttle-cmd-norm[0]" value="1"/>'
        '<set name="propulsion/tank[0]/contents-lbs" value="60"/>')
    script.write_text(text)
    rows = csv_rows(run_cli("fly", "--no-rerun", str(script), "--csv", "-", "--quiet",
                            "--every", "12").stdout)
    last = rows[-1]
    assert float(last["propulsion/engine[0]/phase"]) in (5.0, 6.0)      # windmill / rundown
    assert float(last["propulsion/engine[0]/fuel-flow-pph"]) == 0.0
    assert float(last["propulsion/engine[0]/n2"]) < 70.0
    assert all(float(last[f"propulsion/engine[{i}]/phase"]) == 4.0 for i in (1, 2, 3))
    i_out = next(i for i, r in enumerate(rows) if float(r["propulsion/engine[0]/phase"]) != 4)
    dt = float(rows[1]["time_s"]) - float(rows[0]["time_s"])
    burnt = sum(float(r["propulsion/engine[0]/fuel-flow-rate-pps"]) for r in rows[1:i_out]) * dt
    assert burnt == pytest.approx(60.0, rel=0.03)          # out of fuel when the tank is empty


def test_cold_start_take_off_with_tf_engines():
    """The README's main job with --model tf: below idle the TF engines integrate torques on
    their tables; all four start in sequence (run within 70 s of their starter), the aircraft
    takes off and climbs."""
    rows = csv_rows(run_cli("fly", "--no-rerun", "--model", "tf",
                            str(ROOT / "scripts" / "b747p_cold_start_takeoff.xml"), "--csv", "-",
                            "--quiet", "--every", "120").stdout)
    t = [float(r["time_s"]) for r in rows]
    t_starter = 2.0                  # engine 3's; each next one's when the previous one runs
    for i in (3, 2, 1, 0):
        ph = [float(r[f"propulsion/engine[{i}]/phase"]) for r in rows]
        t_run = next(ti for ti, p in zip(t, ph) if p == 4.0)
        assert t_run - t_starter < 70.0, (i, t_run)
        assert float(rows[-1][f"propulsion/engine[{i}]/model"]) == 1.0
        t_starter = t_run
    assert float(rows[-1]["position/h-sl-ft"]) > 1000.0
