"""The report's whole-aircraft tests (plugin/qtg/flight.py): 1.b.5 engine failure on take-off and
1.e.1 stopping, ours beside the stock JSBSim B747 flying the same runscript; and the bridge's
rewriting of a runscript for that peer."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest

from conftest import ROOT
from plugin import bridge
from plugin.qtg import KINDS, Context, flight

SCRIPTS = ROOT / "scripts"


# --------------------------------------------------------------- the peer's runscript (no flight)
def sets(path) -> list[tuple[str, str]]:
    return [(s.get("name"), s.get("value")) for s in ET.parse(path).getroot().iter("set")]


def test_the_stock_script_cuts_engine_0_with_jsbsims_own_properties(tmp_path):
    out = bridge.stock_b747_script(SCRIPTS / flight.ENGINE_CUT, tmp_path / "peer.xml")
    root = ET.parse(out).getroot()
    assert root.find("use").get("aircraft") == "B747"
    cut = [(s.get("name"), s.get("value")) for e in root.iter("event")
           if e.get("name") == flight.CUT_EVENT for s in e.iter("set")]
    assert cut == [("propulsion/active_engine", "0"), ("propulsion/cutoff_cmd", "1"),
                   ("propulsion/active_engine", "-1"), ("fcs/throttle-cmd-norm[0]", "0")]
    names = [n for n, _ in sets(out)]
    assert not [n for n in names if n.startswith("ap/") or n.endswith("cutoff-cmd")]
    assert names.count("propulsion/engine[3]/set-running") == 1        # JSBSim's own, kept
    assert ("fcs/rudder-cmd-norm", "-0.8") in sets(out)                # the pilot's input


def test_the_stock_script_refuses_what_the_stock_b747_cannot_do(tmp_path):
    script = tmp_path / "s.xml"
    script.write_text('<runscript name="x"><use aircraft="B747P" initialize="reset00"/>'
                      '<run start="0" end="1" dt="0.01"><event name="e"><condition>'
                      'simulation/sim-time-sec ge 0</condition>'
                      '<set name="propulsion/engine[1]/ignition-cmd" value="1"/>'
                      '</event></run></runscript>')
    with pytest.raises(bridge.ScriptError, match="ignition-cmd has no equivalent"):
        bridge.stock_b747_script(script, tmp_path / "peer.xml")


def test_a_runscript_variant_moves_the_abort_speed(tmp_path):
    src = SCRIPTS / flight.REJECTED_TAKEOFF
    assert bridge.event_trigger(src, flight.ABORT_EVENT) == flight.ABORT_KT[0]
    assert bridge.event_trigger(SCRIPTS / flight.ENGINE_CUT, flight.CUT_EVENT) == 140.0
    out = bridge.runscript_variant(src, tmp_path / "v.xml", triggers={flight.ABORT_EVENT: 60.0})
    assert bridge.event_trigger(out, flight.ABORT_EVENT) == 60.0
    assert sets(out) == sets(src)
    with pytest.raises(bridge.ScriptError, match="no event 'nope'"):
        bridge.runscript_variant(src, tmp_path / "w.xml", triggers={"nope": 1.0})


# --------------------------------------------------------------- flights
@pytest.mark.slow
def test_the_peer_cut_stops_the_stock_engine_and_only_with_the_cut(tmp_path):
    """The rewritten cut really stops the stock turbine (running 0, no thrust, N2 running down)
    and the same script without the cut keeps it at take-off thrust: the check discriminates."""
    src = SCRIPTS / flight.ENGINE_CUT
    stop = lambda m: m.t_s >= 25.0
    cut = bridge.fly_stock_b747(src, stop=stop)
    tree = ET.parse(src)
    for ev in tree.getroot().iter("event"):
        for s in list(ev):
            if s.tag == "set" and s.get("name") == "propulsion/engine[0]/cutoff-cmd":
                ev.remove(s)
    tree.write(tmp_path / "nocut.xml")
    uncut = bridge.fly_stock_b747(tmp_path / "nocut.xml", stop=stop)
    k = next(i for i, f in enumerate(cut) if f.motion.vc_kts >= 140.0)
    one_s = round(1.0 / 0.008333333333333333)
    assert all(cut[k - 1].running) and cut[k - 1].thrust_lbf[0] > 40000.0
    after = cut[k + one_s]
    assert after.running == (False, True, True, True)
    assert after.thrust_lbf[0] == 0.0 and min(after.thrust_lbf[1:]) > 40000.0
    assert cut[k + 2 * one_s].n2_pct[0] < 45.0 < 55.0 < uncut[k + 2 * one_s].n2_pct[0]  # runs down
    assert after.throttle_norm == (0.0, 1.0, 1.0, 1.0)
    idle = uncut[k + one_s]                  # without the cutoff only the throttle closes:
    assert all(idle.running) and idle.thrust_lbf[0] > 1000.0                 # and idles


@pytest.fixture(scope="module")
def quick_results():
    ctx = Context(quick=True)
    return {t.id: t.run(ctx) for t in flight.TESTS}


def by_model(results) -> dict:
    return {r.model: r for r in results}


@pytest.mark.slow
def test_every_result_is_a_peer_with_plots_of_both_aircraft(quick_results):
    for tid, results in quick_results.items():
        if tid == "part60-1e2-stopping-reverse":
            continue                          # no peer: its own test below
        assert sorted(r.model for r in results) == ["aerothermo", "tf"]
        for r in results:
            assert r.id == f"{tid}-{r.model}"
            assert r.kind == "peer" and r.kind in KINDS and r.passed is None
            assert set(r.measured) == set(r.reference)
            json.dumps(r.record(), allow_nan=False)
            assert r.plots
            for p in r.plots:
                assert " " in p.x_label and " " in p.y_label      # quantity and unit
                assert [s.name for s in p.series] == [f"B747P, cf6-class {r.model}",
                                                      flight.PEER]
                assert all(len(s.x) == len(s.y) > 20 for s in p.series)


@pytest.mark.slow
def test_engine_failure_yaws_both_aircraft_toward_the_dead_engine(quick_results):
    for model, r in by_model(quick_results["part60-1b5-engine-failure-takeoff"]).items():
        for fig in (r.measured, r.reference):
            assert fig["cut_at_kcas"] == pytest.approx(140.0, abs=1.0)
            assert -20.0 < fig["heading_change_deg"] < -2.0         # left, toward engine 0
            assert abs(fig["max_bank_deg"]) < 5.0
            assert 0.5 < abs(fig["max_sideslip_deg"]) < 10.0
        assert r.reference["engine0_thrust_1s_after_lbf"] == 0      # FGTurbine: gone at once
        assert r.measured["engine0_thrust_3s_after_lbf"] < r.measured["engine0_thrust_1s_after_lbf"]
        heading = r.plots[0]
        assert min(heading.series[0].x) == pytest.approx(-flight.BEFORE_CUT_S, abs=0.1)
        assert max(heading.series[0].x) == pytest.approx(flight.CUT_WINDOW_S[1], abs=0.1)


@pytest.mark.slow
def test_rejected_take_off_stops_both_aircraft(quick_results):
    for model, r in by_model(quick_results["part60-1e1-stopping-no-reverse"]).items():
        assert "1.e.2" in r.condition and "part60-1e2-stopping-reverse" in r.condition
        for fig in (r.measured, r.reference):
            assert fig["brakes_at_kcas"] == pytest.approx(flight.ABORT_KT[1], abs=1.0)
            assert 0.2 < fig["mean_deceleration_g"] < 0.7
            assert fig["stopping_distance_ft"] < fig["accelerate_stop_distance_ft"]
        assert r.measured["stopping_distance_ft"] == pytest.approx(
            r.reference["stopping_distance_ft"], rel=0.4)
        speed = r.plots[1].series[0]
        assert speed.y[0] == pytest.approx(flight.ABORT_KT[1], abs=2.0) and speed.y[-1] < 1.0


@pytest.mark.slow
def test_reverse_thrust_shortens_the_stop(quick_results):
    """1.e.2: the same abort with maximum reverse stops shorter than without (the plug-in's own
    aircraft beside itself: the stock B747 has no reverser a runscript can command)."""
    results = quick_results["part60-1e2-stopping-reverse"]
    assert sorted(r.model for r in results) == ["aerothermo", "tf"]
    for r in results:
        assert r.kind == "none" and r.passed is None
        assert set(r.measured) == set(r.reference)
        json.dumps(r.record(), allow_nan=False)
        assert r.measured["brakes_at_kcas"] == pytest.approx(flight.ABORT_KT[1], abs=1.0)
        assert r.measured["stopping_distance_ft"] < r.reference["stopping_distance_ft"]
        assert r.measured["shorter_than_without_pct"] > 0.0
        assert [s.name for s in r.plots[0].series] == [
            f"B747P, cf6-class {r.model}, maximum reverse",
            f"B747P, cf6-class {r.model}, no reverse"]
