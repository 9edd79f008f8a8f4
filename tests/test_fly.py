"""`python -m plugin fly`: four cf6-class engines in a real JSBSim B747P."""

from __future__ import annotations

import re

import jsbsim
import pytest

from conftest import ROOT, cli, csv_rows

pytestmark = pytest.mark.slow          # flies JSBSim (the integration part)
from plugin import bridge


@pytest.fixture
def takeoff_roll(flights):
    f = flights("b747p_takeoff_roll.xml", record=True)
    return f.rows, f.stdout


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


@pytest.mark.xdist_group("takeoff_roll")   # shares one flight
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


@pytest.mark.xdist_group("takeoff_roll")   # shares one flight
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
    proc = cli("fly", "--no-rerun", str(script), check=False)
    assert proc.returncode == 2 and "is not one of the plug-in's aircraft" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_icd_and_bridge_agree():
    text = (ROOT / "docs" / "ICD.md").read_text()
    rows = re.findall(r"^\| `([^`]+)` \| ([^|]+) \| ([^|]+) \| ([^|]+) \| ([^|]+) \|$", text, re.M)
    documented = {r[0]: tuple(c.strip() for c in r[1:]) for r in rows}
    tables = bridge.ENGINE_COMMANDS + bridge.ENGINE_OUTPUTS + (bridge.FORCE,) + bridge.SIMULATION \
        + bridge.AUTOPILOT + bridge.SYSTEM_OUTPUTS + bridge.PNEUMATIC_INPUTS \
        + (bridge.DUCT, bridge.GROUND) + bridge.APPROACH + bridge.FLIGHT_INPUTS + (bridge.TANK,) \
        + (bridge.MALFUNCTION, bridge.MALFUNCTION_MASK) + bridge.INITIAL_LOADING
    assert documented == {t[0]: tuple(t[1:]) for t in tables}
    from plugin.interfaces import outputs
    from plugin.engines import load_engine
    from plugin.interfaces import engine_inputs
    d = load_engine("gexx").initial_state(engine_inputs(100.0, 14.696, 518.67, 14.696))[1]
    assert len(bridge.engine_output_values(outputs(d), 0)) == len(bridge.ENGINE_OUTPUTS)


def test_a_property_outside_the_icd_is_refused(tmp_path):
    script = tmp_path / "s.xml"
    script.write_text('<runscript name="x"><use aircraft="B747P" initialize="reset00"/>'
                      '<run start="0" end="1" dt="0.0083333333333">'
                      '<event name="e"><condition>propulsion/engine[0]/n1 ge 50</condition>'
                      '<set name="propulsion/engine[1]/oil-chip-detector" value="3"/></event>'
                      '</run></runscript>')
    proc = cli("fly", "--no-rerun", str(script), check=False)
    assert proc.returncode == 2, proc.stderr
    assert "propulsion/engine[1]/oil-chip-detector is not in the interface" in proc.stderr


def test_accel_decel_scenario_prints_part60_times():
    proc = cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_accel_decel.xml"))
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
    rows = csv_rows(cli("fly", "--no-rerun", str(script), "--csv", "-", "--quiet").stdout)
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
    rows = csv_rows(cli(*(args + (["--trim"] if how == "option" else []))).stdout)
    h = [float(r["position/h-sl-ft"]) for r in rows]
    vc = [float(r["velocities/vc-kts"]) for r in rows]
    assert max(h) - min(h) < 100.0
    assert max(vc) - min(vc) < 2.0
    thr = float(rows[-1]["propulsion/engine[0]/n1"])
    assert 40.0 < thr < 100.0                     # a cruise-like fan speed, not idle or maximum


def test_trim_on_the_ground_is_refused():
    proc = cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_takeoff_roll.xml"), "--trim", check=False)
    assert proc.returncode == 2 and "on the ground" in proc.stderr


def test_trim_refuses_a_level_flight_the_engines_cannot_hold(tmp_path):
    """cruise-fl350 at 760,000 lb (the script's own point-mass weight over the initial
    condition's loading): heavier than a 747-400 is flown at FL350 (optimum altitude 32,400 ft,
    FL350 at the edge of its 1.3 g buffet margin: ../shared/reference/ratings.md 3.2), and, on
    this airframe, some 15,200 lbf of drag per engine where the cf6-class gives at most 12,800:
    the trim says so rather than flying off level."""
    sets = "".join(f'<set name="propulsion/engine[{i}]/set-running" value="1"/>' for i in range(4))
    sets += '<set name="inertia/pointmass-weight-lbs[0]" value="181620"/>'   # 760,000 lb
    script = tmp_path / "s.xml"
    script.write_text('<runscript name="x"><use aircraft="B747P" initialize="cruise-fl350"/>'
                      '<run start="0" end="1.0" dt="0.008333333333333333"><event name="e">'
                      '<condition>simulation/sim-time-sec ge 0</condition>' + sets +
                      '</event></run></runscript>')
    proc = cli("fly", "--no-rerun", str(script), "--trim", check=False)
    assert proc.returncode == 2 and "outside the engines' idle-to-maximum range" in proc.stderr


def climb_n1_pct(alt_ft: float, mach: float) -> float:
    """The cf6-class maximum climb N1 at a flight condition (python -m plugin ratings)."""
    out = cli("ratings", "cf6-class", "--alt-ft", alt_ft, "--mach", mach, "--no-steady").stdout
    return float(re.search(r"^\s+climb\s+([0-9.]+)", out, re.M).group(1))


def test_cruise_fl350_trims_and_holds_level_below_climb_thrust(tmp_path):
    """cruise-fl350 as any script that uses it gets it (installation.toml [initial_condition]:
    gear up, 600,000 lb), trimmed and flown 2 minutes hands-off on the autopilot's altitude and
    heading hold: altitude within 200 ft, speed steady, the engines below maximum climb N1."""
    ev = ('<event name="e"><condition>simulation/sim-time-sec ge 0</condition>' + RUNNING
          + '<set name="simulation/plugin-trim" value="1"/><set name="ap/altitude-hold" value="1"/>'
          '<set name="ap/heading-hold" value="1"/></event>')
    rows = csv_rows(cli("fly", "--no-rerun", flight_script(tmp_path, "cruise-fl350", ev, end=120.0),
                        "--csv", "-", "--quiet", "--every", "120").stdout)
    assert float(rows[-1]["time_s"]) == pytest.approx(120.0, abs=0.05)
    assert float(rows[0]["inertia/weight-lbs"]) == pytest.approx(600000.0, abs=50.0)  # t = 1 s
    h = [float(r["position/h-sl-ft"]) for r in rows]
    vc = [float(r["velocities/vc-kts"]) for r in rows]
    assert max(abs(v - 35000.0) for v in h) < 200.0
    assert max(vc) - min(vc) < 2.0
    climb = climb_n1_pct(35000.0, 0.8)
    for r in rows:
        for i in range(4):
            assert 80.0 < float(r[f"propulsion/engine[{i}]/n1"]) < climb


def test_autopilot_holds_altitude_and_heading_with_an_engine_out():
    """The 5-minute hands-off hold at climb-10k with engine 0 shut down (windmilling): altitude
    within 300 ft, heading within 5 degrees of engagement."""
    rows = csv_rows(cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_engine_out_hold.xml"),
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
    last = csv_rows(cli("fly", "--no-rerun", str(script), "--csv", "-", "--quiet", "--every", "120").stdout)[-1]
    assert float(last["attitude/psi-deg"]) == pytest.approx(170.0, abs=1.0)
    assert float(last["position/h-sl-ft"]) == pytest.approx(10500.0, abs=50.0)


def test_engine_cut_at_v1_yaws_toward_the_dead_engine_until_rudder():
    """Engine 0 (left outboard) cut at 140 kt: the heading falls (yaw to the left) until the
    rudder, 1.5 s later, stops and reverses the yaw; the take-off continues on three engines."""
    rows = csv_rows(cli("fly", "--no-rerun", str(ROOT / "scripts" / "b747p_engine_cut_v1.xml"),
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
    rows = csv_rows(cli("fly", "--no-rerun", "--model", model,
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
    rows = csv_rows(cli("fly", "--no-rerun", str(script), "--csv", "-", "--quiet",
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
    rows = csv_rows(cli("fly", "--no-rerun", "--model", "tf",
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


# ---------------------------------------------------------------------- the frame's fixes

def flight_script(tmp_path, ic: str, events: str, end: float = 1.0, name: str = "s.xml") -> str:
    script = tmp_path / name
    script.write_text(f'<runscript name="x"><use aircraft="B747P" initialize="{ic}"/>'
                      f'<run start="0" end="{end}" dt="0.008333333333333333">{events}'
                      '</run></runscript>')
    return str(script)


RUNNING = "".join(f'<set name="propulsion/engine[{i}]/set-running" value="1"/>' for i in range(4))


def test_fuel_starvation_refuel_and_relight(flights):
    """scripts/b747p_fuel_starvation_relight.xml: engine 2's feed tank is left with 30 lb at 10 s;
    the engine flames out when they are burnt (fuel lever still open) and windmills; no fuel is
    drawn from the empty tank; refilled at 60 s, the engine relights with ignition and starter at
    70 s and goes back to the thrust of its lever."""
    f = flights("b747p_fuel_starvation_relight.xml", every=12)
    rows = f.rows
    t = [float(r["time_s"]) for r in rows]
    ph = [float(r["propulsion/engine[2]/phase"]) for r in rows]
    seq = [p for i, p in enumerate(ph) if i == 0 or p != ph[i - 1]]
    assert seq == [4.0, 5.0, 2.0, 3.0, 4.0], seq    # run, windmill, lightoff, start, run
    t_out = next(ti for ti, p in zip(t, ph) if p == 5.0)
    assert 10.0 < t_out < 60.0
    dt = t[1] - t[0]
    i10 = next(i for i, ti in enumerate(t) if ti >= 10.0 + 1e-6)
    i_out = t.index(t_out)
    burnt = sum(float(r["propulsion/engine[2]/fuel-flow-rate-pps"]) for r in rows[i10:i_out]) * dt
    assert burnt == pytest.approx(30.0, rel=0.05)
    starved = [r for r, ti in zip(rows, t) if t_out + 1.0 <= ti < 60.0]
    assert all(float(r["propulsion/engine[2]/fuel-flow-pph"]) == 0.0 for r in starved)
    assert "feed tank 2 empty" in f.stderr and "feed tank 2 has fuel again" in f.stderr
    t_back = next(ti for ti, p in zip(t, ph) if ti > 70.0 and p == 4.0)
    assert t_back - 70.0 < 60.0
    assert float(rows[-1]["propulsion/engine[2]/thrust-lbs"]) == pytest.approx(
        float(rows[-1]["propulsion/engine[1]/thrust-lbs"]), rel=0.05)
    h = [float(r["position/h-sl-ft"]) for r in rows if float(r["time_s"]) >= 1.0]
    assert max(abs(v - 10000.0) for v in h) < 300.0


def test_trim_and_autopilot_engaged_in_the_same_event(tmp_path):
    """simulation/plugin-trim and both autopilot modes in one event at t = 0: the trim is done
    with the autopilot held off, then the autopilot flies level from there."""
    ev = ('<event name="e"><condition>simulation/sim-time-sec ge 0</condition>' + RUNNING
          + '<set name="simulation/plugin-trim" value="1"/><set name="ap/altitude-hold" value="1"/>'
          '<set name="ap/heading-hold" value="1"/></event>')
    res = cli("fly", "--no-rerun", flight_script(tmp_path, "climb-10k", ev, end=30.0), "--csv",
              "-", "--quiet", "--every", "120")
    rows = csv_rows(res.stdout)
    h = [float(r["position/h-sl-ft"]) for r in rows]
    psi = [float(r["attitude/psi-deg"]) for r in rows]
    assert max(abs(v - h[0]) for v in h) < 50.0
    assert max(psi) - min(psi) < 1.0
    assert 40.0 < float(rows[-1]["propulsion/engine[0]/n1"]) < 100.0


@pytest.mark.parametrize("events,expect", [
    ('<event name="e"><condition>simulation/sim-time-sec ge 0</condition>'
     '<set name="fcs/throtle-cmd-norm[1]" value="1"/></event>', "fcs/throtle-cmd-norm[1]"),
    ('<event name="e"><condition>simulation/sim-time-secs ge 0</condition>'
     '<set name="fcs/throttle-cmd-norm[1]" value="1"/></event>', "simulation/sim-time-secs"),
])
def test_a_script_naming_an_undefined_property_is_one_line(tmp_path, events, expect):
    res = cli("fly", "--no-rerun", flight_script(tmp_path, "reset00", events), check=False)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert expect in res.stderr


def test_an_initial_condition_that_does_not_exist_is_one_line(tmp_path):
    res = cli("fly", "--no-rerun", flight_script(tmp_path, "no-such-ic", ""), check=False)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert "JSBSim" in res.stderr and "no-such-ic" in res.stderr


@pytest.mark.parametrize("opt", ["--every", "--record-every"])
def test_zero_frame_divisors_are_refused(opt):
    res = cli("fly", str(ROOT / "scripts" / "b747p_takeoff_roll.xml"), opt, "0", check=False)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1
    assert f"{opt} 0: must be 1 or more" in res.stderr


def test_out_of_range_script_values_are_warned_once_naming_the_property(tmp_path):
    ev = ('<event name="e"><condition>simulation/sim-time-sec ge 0</condition>'
          '<set name="propulsion/engine[0]/set-running" value="7"/>'
          '<set name="propulsion/engine[1]/set-running" value="1"/>'
          '<set name="propulsion/engine[2]/set-running" value="1"/>'
          '<set name="propulsion/engine[3]/set-running" value="1"/>'
          '<set name="fcs/throttle-cmd-norm[1]" value="5"/>'
          '<set name="fcs/throttle-cmd-norm[2]" value="-1"/></event>')
    res = cli("fly", "--no-rerun", flight_script(tmp_path, "reset00", ev), "--csv", "-", "--quiet")
    err = res.stderr
    assert err.count("fcs/throttle-cmd-norm[1] = 5 is outside 0..1; used as 1") == 1, err
    assert err.count("fcs/throttle-cmd-norm[2] = -1 is outside 0..1; used as 0") == 1, err
    assert err.count("propulsion/engine[0]/set-running = 7 is outside 0 or 1") == 1, err
    last = csv_rows(res.stdout)[-1]
    assert float(last["propulsion/engine[1]/n1"]) > float(last["propulsion/engine[2]/n1"]) + 30.0


def test_a_recording_path_in_a_missing_folder_is_refused(tmp_path):
    target = tmp_path / "no" / "such" / "x.rrd"
    res = cli("fly", str(ROOT / "scripts" / "b747p_takeoff_roll.xml"), "--rerun", str(target),
              check=False)
    assert res.returncode == 2 and "does not exist" in res.stderr
    assert not (tmp_path / "no").exists()
