"""Issue 14's acceptance figures, on the cf6-class engine's rig (plugin/rig.py: the installed
engine, its systems and the malfunction bus, as the aircraft flies them): each malfunction changes
the physics and the symptoms follow."""

from __future__ import annotations

import math

import pytest

from plugin.engines import load_engine
from plugin.rig import CONDITIONS, Event, condition_inputs, run_at

pytestmark = pytest.mark.slow          # minutes of simulated engine time on the aerothermo model
ENGINE = "cf6-class"
DT = 0.05


@pytest.fixture(scope="module")
def model():
    return load_engine(ENGINE)


@pytest.fixture(scope="module")
def initial(model):
    """Each condition's solved initial state, once (states are immutable)."""
    cache = {}

    def get(name):
        if name not in cache:
            c = CONDITIONS[name]
            inp = model.clamp_inputs(condition_inputs(model, c))[0]
            cache[name] = model.initial_state(inp, running=c.running)
        return cache[name]
    return get


def fly(model, initial, cond, events, until, dt=DT):
    evs = [Event(t, k, v) for t, k, v in events]
    return run_at(ENGINE, model, CONDITIONS[cond], evs, until, dt, initial=initial(cond))


def at(samples, t):
    return min(samples, key=lambda s: abs(s.t_s - t))


def egt_c(s):
    return s.out.egt_degR / 1.8 - 273.15


def first(samples, pred, after=0.0):
    return next((s.t_s for s in samples if s.t_s >= after and pred(s)), math.inf)


def test_hpc_deterioration_runs_hotter_at_the_same_n1_and_clears_back(model, initial):
    s, _ = fly(model, initial, "take-off", [(2.0, "mf.hpc-deterioration", 1.0),
                                            (30.0, "mf.hpc-deterioration", 0.0)], 70.0)
    new, worn, back = at(s, 1.5), at(s, 29.5), at(s, 69.5)
    assert worn.out.n1_pct == pytest.approx(new.out.n1_pct, abs=0.1)      # the EEC holds N1
    d_egt = egt_c(worn) - egt_c(new)
    d_ff = worn.out.fuel_flow_pph / new.out.fuel_flow_pph - 1.0
    print(f"hpc-deterioration 1 at take-off: EGT {d_egt:+.1f} C, fuel flow {100 * d_ff:+.2f} %")
    assert 15.0 <= d_egt <= 80.0 and 0.01 <= d_ff <= 0.06
    for f in ("n1_pct", "n2_pct", "egt_degR", "fuel_flow_pph", "thrust_lbf"):
        assert getattr(back.out, f) == pytest.approx(getattr(new.out, f), rel=1e-3), f


def test_n2_seizure_in_cruise_stops_the_core(model, initial):
    s, ev = fly(model, initial, "cruise", [(2.0, "mf.n2-seizure", 1.0)], 24.0)
    t_stop = first(s, lambda x: x.out.n2_pct < 5.0, 2.0)
    vib = max(x.systems.indicated.vibration_n2 for x in s if 2.0 < x.t_s < t_stop)
    print(f"n2-seizure: N2 below 5 % {t_stop - 2.0:.1f} s after, vibration N2 peak {vib:.1f}, "
          f"thrust {s[-1].out.thrust_lbf:.0f} lbf")
    assert t_stop - 2.0 <= 20.0
    assert s[-1].out.thrust_lbf <= 0.0
    assert vib >= 3.0
    assert all(math.isfinite(x.out.n1_pct) and x.out.n2_pct >= 0.0 for x in s)


def test_flameout_in_cruise_windmills(model, initial):
    s, _ = fly(model, initial, "cruise", [(2.0, "mf.flameout", 1.0)], 20.0)
    t_wm = first(s, lambda x: x.out.phase == "windmill", 2.0)
    print(f"flameout at FL350 M0.80: windmilling {t_wm - 2.0:.1f} s after")
    assert t_wm - 2.0 <= 15.0 and not s[-1].out.lit


def test_a_flameout_cleared_relights_inside_the_envelope(model, initial):
    s, _ = fly(model, initial, "climb", [(2.0, "mf.flameout", 1.0), (20.0, "mf.flameout", 0.0),
                                         (22.0, "ignition", 1.0), (22.0, "starter", 1.0)], 90.0)
    assert at(s, 19.0).out.phase in ("windmill", "rundown")
    t_run = first(s, lambda x: x.out.phase == "run", 22.0)
    print(f"relight at 10,000 ft M0.45 after a flameout: run {t_run - 22.0:.1f} s after ignition")
    assert t_run < 90.0


@pytest.fixture(scope="module")
def fires(model, initial):
    """Fires in cruise: severity 0.5 and 1 with the handle and one bottle; 1 with two."""
    out = {}
    for name, sev, bottles in (("half-one", 0.5, ((40.0, "fire_bottles", 1.0),)),
                               ("full-one", 1.0, ((40.0, "fire_bottles", 1.0),)),
                               ("full-two", 1.0, ((40.0, "fire_bottles", 1.0),
                                                  (55.0, "fire_bottles", 2.0)))):
        ev = [(2.0, "mf.engine-fire", sev), (38.0, "fire_handle", 1.0)] + list(bottles)
        out[name] = fly(model, initial, "cruise", ev, 100.0)[0]
    return out


def test_engine_fire_warns_while_the_engine_indications_stay_normal(fires):
    s = fires["full-one"]
    t_warn = first(s, lambda x: x.systems.alerts.fire, 2.0)
    print(f"engine-fire 1: FIRE ENG {t_warn - 2.0:.1f} s after insertion")
    assert t_warn - 2.0 <= 20.0
    ref = at(s, 1.5)
    for x in s:
        if 2.0 <= x.t_s <= t_warn:
            assert x.out.n1_pct == pytest.approx(ref.out.n1_pct, rel=0.02)
            assert x.out.egt_degR == pytest.approx(ref.out.egt_degR, rel=0.02)


def test_one_bottle_puts_out_a_half_fire_and_a_full_one_needs_two(fires):
    half, one, two = fires["half-one"], fires["full-one"], fires["full-two"]
    t_out = first(half, lambda x: not x.systems.fire.burning, 40.0)
    print(f"engine-fire 0.5, handle and one bottle: out {t_out - 40.0:.1f} s after discharge")
    assert t_out - 40.0 <= 30.0
    assert one[-1].systems.fire.burning and one[-1].systems.alerts.fire
    t_out2 = first(two, lambda x: not x.systems.fire.burning, 55.0)
    assert t_out2 - 55.0 <= 30.0
    assert not two[-1].systems.alerts.fire


def test_an_oil_leak_empties_the_tank_then_the_pressure_goes_then_the_bearing(model, initial):
    s, ev = fly(model, initial, "climb", [(2.0, "mf.oil-leak", 1.0)], 480.0, dt=0.1)
    t_empty = first(s, lambda x: x.systems.oil.quantity_qt < 1.0, 2.0)
    t_low = first(s, lambda x: x.systems.alerts.oil_pressure_low, 2.0)
    t_seized = first(s, lambda x: x.out.n2_pct < 5.0, 2.0)
    texts = [t for _, t in ev]
    print(f"oil-leak 1 in climb: tank below 1 qt at {t_empty - 2.0:.0f} s, OIL PRESSURE LOW at "
          f"{t_low - 2.0:.0f} s, seized at {t_seized - 2.0:.0f} s")
    assert t_empty - 2.0 <= 300.0
    assert t_empty <= t_low + 30.0 and t_low < t_seized
    assert any("bearing distress begins" in t for t in texts)
    assert t_seized < 480.0
    # shut down 20 s after the alert: the bearing's distress stops where it is (flown on to
    # past the time the running engine seized)
    shut, ev2 = fly(model, initial, "climb", [(2.0, "mf.oil-leak", 1.0),
                                              (t_low + 20.0, "cutoff", 1.0)],
                    t_seized + 60.0, dt=0.1)
    assert not any("seizing" in t for _, t in ev2)


def test_compressor_stall_at_take_off(model, initial):
    locked, ev_locked = fly(model, initial, "take-off", [(2.0, "mf.compressor-stall", 0.8),
                                                          (20.0, "throttle", 0.0)], 40.0)
    ref = at(locked, 1.9)
    k2 = at(locked, 4.0)
    d_egt = max(egt_c(x) for x in locked if 2.0 < x.t_s <= 4.0) - egt_c(ref)
    thrust = min(x.out.thrust_lbf for x in locked if 2.0 < x.t_s <= 4.0)
    print(f"compressor-stall 0.8 at take-off: EGT {d_egt:+.0f} C within 2 s, thrust "
          f"{100 * (thrust / ref.out.thrust_lbf - 1):+.0f} %")
    assert d_egt >= 50.0 and thrust <= 0.8 * ref.out.thrust_lbf
    assert k2.systems.indicated.vibration_n2 > ref.systems.indicated.vibration_n2
    held = at(locked, 19.5)
    assert held.out.thrust_lbf < 0.85 * ref.out.thrust_lbf        # held until the lever is idle
    t_idle_clear = [t for t, x in ev_locked if "recovered with the thrust lever at idle" in x]
    assert len(t_idle_clear) == 1 and 20.0 < t_idle_clear[0] <= 25.0     # only once at idle
    rec, ev_rec = fly(model, initial, "take-off", [(2.0, "mf.compressor-stall", 0.3)], 20.0)
    t_clear = [t for t, x in ev_rec if "recovered by itself" in x]
    assert len(t_clear) == 1 and t_clear[0] - 2.0 <= 5.0               # the stall clears in 5 s
    t_back = first(rec, lambda x: x.out.thrust_lbf >= 0.97 * ref.out.thrust_lbf, 2.5)
    print(f"compressor-stall 0.3: thrust back within 3 % {t_back - 2.0:.1f} s after")
    assert t_back - 2.0 <= 5.0 + 5.0      # the stall clears within 5 s, the spool-up follows


def test_a_stuck_egt_sensor_holds_while_the_truth_moves(model, initial):
    s, _ = fly(model, initial, "ground-idle", [(2.0, "mf.sensor-egt", 2.0), (4.0, "throttle", 1.0)],
               30.0)
    held = [x.systems.indicated.egt_degR for x in s if x.t_s > 2.2]
    true = [x.out.egt_degR for x in s if x.t_s > 2.2]
    print(f"sensor-egt stuck: indicated moves {max(held) - min(held):.1f} R, true "
          f"{max(true) - min(true):.0f} R")
    assert max(true) - min(true) > 90.0 and max(held) - min(held) < 1.0


def test_a_lost_n1_signal_reverts_the_eec_with_little_thrust_change(model, initial):
    s, ev = fly(model, initial, "cruise", [(2.0, "mf.sensor-n1", 1.0)], 40.0)
    assert any(x.systems.eec_alternate for x in s)
    change = s[-1].out.thrust_lbf / at(s, 1.9).out.thrust_lbf - 1.0
    print(f"sensor-n1 off in cruise: thrust {100 * change:+.1f} %")
    assert abs(change) < 0.10


def limits(model):
    return model.data.start_egt_limit_degR, model.data.starter.cutout_pct


def test_a_hot_start_exceeds_the_limit_by_hand_and_the_autostart_aborts_it(model, initial):
    lim, _ = limits(model)
    s, _ = fly(model, initial, "start", [(0.0, "mf.hot-start", 1.0)], 80.0)
    peak = max(x.out.egt_degR for x in s)
    print(f"hot start by hand: EGT peak {peak / 1.8 - 273.15:.0f} C (limit {lim / 1.8 - 273.15:.0f})")
    assert peak > lim
    auto = fly(model, initial, "start", [(0.0, "mf.hot-start", 1.0), (0.0, "autostart", 1.0)],
               80.0)[0]
    peak_a = max(x.systems.indicated.egt_degR for x in auto)
    assert peak_a < lim
    assert any(x.systems.autostart is not None and x.systems.autostart.state in ("purge", "failed")
               for x in auto)


def test_a_hung_start_stagnates_below_50_percent(model, initial):
    s, _ = fly(model, initial, "start", [(0.0, "mf.hung-start", 1.0)], 100.0)
    lit = first(s, lambda x: x.out.lit, 0.0)
    n2 = [x.out.n2_pct for x in s if x.t_s >= lit + 20.0]
    print(f"hung start: lit at {lit:.1f} s, N2 {min(n2):.1f}-{max(n2):.1f} % from 20 s after")
    assert lit < 40.0 and max(n2) < 50.0 and s[-1].t_s - (lit + 20.0) >= 30.0
    assert max(n2) - min(n2) < 3.0


def test_no_light_off_no_egt_rise(model, initial):
    s, _ = fly(model, initial, "start", [(0.0, "mf.no-light-off", 1.0)], 31.0)
    fuel_on = first(s, lambda x: x.out.fuel_flow_pph > 0.0)
    egt0 = at(s, fuel_on).out.egt_degR
    # a light-off raises the EGT by about 190 C within 2 s; unlit, only the motoring's
    # compression heating moves it (a few degrees as the starter turns the core faster)
    assert all(x.out.egt_degR < egt0 + 1.8 * 15.0 for x in s
               if fuel_on <= x.t_s <= fuel_on + 20.0)
    assert not any(x.out.lit for x in s)


def test_a_start_valve_stuck_open_shows_the_cutout_alert(model, initial):
    _, cut = limits(model)
    s, _ = fly(model, initial, "start", [(0.0, "mf.start-valve-stuck-open", 1.0)], 90.0)
    t_alert = first(s, lambda x: x.systems.alerts.starter_cutout)
    assert t_alert < 90.0 and at(s, t_alert).out.n2_pct > cut
    assert any(x.systems.valve.starter_failed for x in s)


def test_an_uncommanded_deploy_in_flight_unlocks_moves_the_sleeve_and_holds_idle(model, initial):
    s, _ = fly(model, initial, "climb", [(2.0, "mf.reverser-uncommanded-deploy", 1.0)], 20.0)
    t_unl = first(s, lambda x: x.systems.alerts.reverser_unlocked, 2.0)
    assert t_unl - 2.0 < 2.0
    assert max(x.systems.reverser.position_norm for x in s) > 0.1
    idle = model.lever_from_throttle(0.0)
    assert at(s, 10.0).inputs.command.lever == pytest.approx(idle)
    assert s[-1].out.thrust_lbf < 0.5 * at(s, 1.9).out.thrust_lbf
