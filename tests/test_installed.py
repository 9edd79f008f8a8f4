"""The installed engine (plugin/installed.py) through the engine command line: the model inside
its systems, as a user runs it. The sensor layer never touches the truth; the indications lag
it as the sensors do; the reverser obeys its interlocks; no start air, no rotation."""

from __future__ import annotations

import pytest

from conftest import cli, csv_rows


def run(tmp_path, *args) -> list[dict]:
    out = tmp_path / f"e{len(list(tmp_path.iterdir()))}.csv"
    cli("engine", "cf6-class", *args, "--csv", str(out))
    return csv_rows(out.read_text())


def col(rows, k):
    return [float(r[k]) for r in rows]


def lag_s(rows, true_k, ind_k, t0):
    """A sensor's time constant from the transient after t0 (plugin.metrics)."""
    from plugin.metrics import lag_time_constant_s
    sel = [r for r in rows if float(r["time_s"]) >= t0]
    return lag_time_constant_s(col(sel, "time_s"), col(sel, true_k), col(sel, ind_k))


@pytest.fixture(scope="module")
def slam(tmp_path_factory):
    return run(tmp_path_factory.mktemp("slam"), "--at", "0", "throttle=0", "--at", "2",
               "throttle=1", "--until", "25", "--every", "2")


def test_the_sensor_layer_leaves_the_truth_alone(slam):
    """The same slam on the bare model (no systems) gives the same true values."""
    from plugin.atmosphere import engine_face
    from plugin.engines import load_engine
    from plugin.interfaces import engine_inputs, with_lever
    m = load_engine("cf6-class")
    p2, t2 = engine_face(14.696, 518.67, 0.0, m.p.inlet_recovery)
    inp = engine_inputs(0.0, p2, t2, 14.696)
    s, d = m.initial_state(inp)
    dt = m.p.native_dt_s
    by_t = {round(float(r["time_s"]), 6): r for r in slam}
    checked = 0
    for k in range(1, int(round(25 / dt)) + 1):
        s, d = m.step(s, inp if (k - 1) * dt < 2.0 - dt / 2 else with_lever(inp, 1.0), dt)
        r = by_t.get(round(k * dt, 6))
        if r is not None:
            assert float(r["n1_pct"]) == pytest.approx(d.n1_pct, rel=1e-8)   # the CSV keeps 9 digits
            assert float(r["egt_degR"]) == pytest.approx(d.egt_degR, rel=1e-8)   # the CSV keeps 9 digits
            assert float(r["thrust_lbf"]) == pytest.approx(d.thrust_lbf, rel=1e-8)   # the CSV keeps 9 digits
            checked += 1
    assert checked > 1000


def test_indications_lag_the_truth_in_a_slam(slam):
    for r in slam:
        r["egt_degC"] = float(r["egt_degR"]) / 1.8 - 273.15
    tau_egt = lag_s(slam, "egt_degC", "ind_egt_degC", 2.0)
    tau_ff = lag_s(slam, "fuel_flow_pph", "ind_fuel_flow_pph", 2.0)
    assert 0.5 <= tau_egt <= 3.0, tau_egt          # thermocouples (issue 13: 0.5-3 s)
    assert 1.5 <= tau_ff <= 2.5, tau_ff            # fuel flow indication: about 2 s
    last = slam[-1]                                 # settled: indication = truth
    assert float(last["ind_n1"]) == pytest.approx(float(last["n1_pct"]), rel=1e-4)
    assert float(last["ind_egt_degC"]) == pytest.approx(last["egt_degC"], abs=0.5)


def test_the_reverser_will_not_deploy_in_the_air(tmp_path):
    rows = run(tmp_path, "--alt-ft", "1500", "--mach", "0.25", "--on-ground", "0", "--at", "0",
               "throttle=0", "--at", "1", "reverser=1", "--until", "5", "--every", "30")
    assert max(col(rows, "reverser_pos")) == 0.0
    assert min(col(rows, "thrust_lbf")) > 0.0


def test_the_reverser_deploys_on_the_ground_only_at_forward_idle(tmp_path):
    rows = run(tmp_path, "--mach", "0.18", "--on-ground", "1", "--at", "0", "throttle=0.5",
               "--at", "1", "reverser=1", "--at", "4", "throttle=0", "--until", "9",
               "--every", "12")
    t = col(rows, "time_s")
    pos = col(rows, "reverser_pos")
    assert max(p for x, p in zip(t, pos) if x < 4.0) == 0.0     # lever forward: locked
    assert pos[-1] == 1.0 and float(rows[-1]["alert_reverser_deployed"]) == 1.0
    assert float(rows[-1]["thrust_lbf"]) < 0.0


def test_no_start_air_no_rotation(tmp_path):
    rows = run(tmp_path, "--init", "off", "--at", "0", "apu_bleed=0", "starter=1",
               "--until", "20", "--every", "120")
    assert max(col(rows, "n2_pct")) < 0.05 and max(col(rows, "duct_pressure_psig")) == 0.0
    rows = run(tmp_path, "--init", "off", "--at", "0", "starter=1", "--until", "20",
               "--every", "120")
    assert 32.0 <= float(rows[0]["duct_pressure_psig"]) <= 47.0    # APU before the start
    assert max(col(rows, "n2_pct")) > 10.0


def test_a_reverser_command_outside_its_range_is_a_usage_error(tmp_path):
    res = cli("engine", "cf6-class", "--at", "0", "reverser=2", check=False)
    assert res.returncode == 2 and "reverser" in res.stderr and "Traceback" not in res.stderr


def _fl350(model: str, autostart: bool, tank_at):
    """One engine at FL350 M0.80 on `model`, its feed tank's contents tank_at(t); the events and
    the last systems' outputs after 30 s."""
    from plugin.interfaces import AircraftSide, Ambient, Controls
    from plugin.propulsion import Propulsion
    p = Propulsion(["cf6-class"], feed_tanks=[0], model=model, report=lambda *a: None)
    amb = Ambient(3.458, 394.1, 0.8, 0.8 * 973.1)
    side = AircraftSide(on_ground=False)
    c = Controls(0.8, ignition=True, autostart=autostart)
    p.start(amb, [c], [True], [10000.0], side=side)
    dt, t = 1 / 60, 0.0
    while t < 30.0:
        p.step(t, dt, amb, [c], [tank_at(t)], side=side)
        t += dt
    return p


def test_eng_fail_shows_when_the_tank_runs_dry_in_flight():
    """The EICAS inhibits ENG FAIL with the fuel control switch at CUTOFF, not when the tank is
    dry: fuel exhaustion is the classic case of the alert."""
    p = _fl350("tf", False, lambda t: 0.0 if t >= 2.0 else 10000.0)
    texts = [e for _, e in p.events]
    assert "engine 0: ENG FAIL" in texts and p.systems[0].alerts.eng_fail
    assert p.outs[0].phase == "windmill"


@pytest.mark.parametrize("autostart", [False, True])
def test_a_flameout_relights_with_fuel_back_autostart_armed_or_not(autostart):
    """Autostart armed (the 747-400's normal setting) holds the fuel of an unlit engine on the
    ground only: in flight the crew's fuel and ignition relight the windmilling engine."""
    p = _fl350("tf", autostart, lambda t: 0.0 if 2.0 <= t < 4.0 else 10000.0)
    assert p.outs[0].phase == "run" and not p.systems[0].alerts.eng_fail
    assert not any("autostart" in e for _, e in p.events)     # nothing said in a loop


def test_disarming_an_autostart_is_said_once():
    from plugin.interfaces import AircraftSide, Ambient, Controls
    from plugin.propulsion import Propulsion
    p = Propulsion(["cf6-class"], feed_tanks=None, model="tf", report=lambda *a: None)
    amb = Ambient(14.696, 518.67, 0.0, 0.0)
    side = AircraftSide(on_ground=True, at_rest=True)
    armed = Controls(0.0, starter=True, autostart=True)
    p.start(amb, [armed._replace(starter=False)], [False], side=side)
    dt, t = 1 / 60, 0.0
    while t < 15.0:
        p.step(t, dt, amb, [armed if t < 5.0 else armed._replace(autostart=False)], side=side)
        t += dt
    said = [e for _, e in p.events if "disarmed" in e]
    assert said == ["engine 0: autostart: autostart stopped: disarmed"]


def test_a_cross_bleed_donor_gives_the_starters_air_from_its_compressor():
    """APU off, engine 1 running at throttle 0.45, engine 0 started from its bleed: the donor
    runs hotter while the start draws on it (customer bleed), and not without the start."""
    from plugin.interfaces import AircraftSide, Ambient, Controls
    from plugin.propulsion import Propulsion

    def donor_egt(starting: bool) -> float:
        p = Propulsion(["cf6-class", "cf6-class"], feed_tanks=None, model="tf",
                       report=lambda *a: None)
        amb = Ambient(14.696, 518.67, 0.0, 0.0)
        side = AircraftSide(on_ground=True, at_rest=True, apu_bleed=False)
        cold = Controls(0.0, cutoff=True)
        donor = Controls(0.45)
        p.start(amb, [cold, Controls(0.0)], [False, True], side=side)
        dt, t = 1 / 60, 0.0
        while t < 40.0:
            p.step(t, dt, amb, [cold._replace(starter=starting and t >= 20.0), donor], side=side)
            t += dt
        assert (p.outs[0].n2_pct > 15.0) == starting        # the duct turned engine 0
        return p.outs[1].egt_degR

    assert donor_egt(True) > donor_egt(False) + 5.0
