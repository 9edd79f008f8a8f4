"""Oil system (plugin/systems/oil.py) against the bands of issue 13 and the public figures of
../shared/reference/systems.md, section 1: pressure at idle, take-off, during a start and while
windmilling; warm-up after a cold soak, take-off and climb, cruise; gulping; leaks and the pump's
pickup; filter clog and the bypass indication; step-size independence; bad data files.

Inputs are the cf6-class figures of the model (sea-level static standard day): ground idle N1
31.9 %, N2 58 %, 1,500 pph, 2,490 lbf; take-off 100 % / 100 %, 19,500 pph, 58,000 lbf (the rated
thrust); cruise FL350 M0.8 N1 90 %, N2 95 %, 5,500 pph, T2 -25 C."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import pytest

from plugin.config import ConfigError
from plugin.systems import oil
from plugin.units import degC_to_degR, degR_to_degC

ENGINES = Path(__file__).resolve().parent.parent / "engines"
CF6 = oil.load_oil(ENGINES / "cf6-class")
GEXX = oil.load_oil(ENGINES / "gexx")


def inputs(n1, n2, wf_pph, t_degC, thrust_norm, lit=True, fuel_degC=None, **faults):
    return oil.OilInputs(n1, n2, wf_pph, degC_to_degR(t_degC if fuel_degC is None else fuel_degC),
                         degC_to_degR(t_degC), thrust_norm, lit, **faults)


def idle(t_degC=15.0, **faults):
    return inputs(31.9, 58.0, 1500.0, t_degC, 2490.0 / 58000.0, **faults)


def takeoff(t_degC=15.0, **faults):
    return inputs(100.0, 100.0, 19500.0, t_degC, 1.0, **faults)


def cruise(**faults):
    return inputs(90.0, 95.0, 5500.0, -25.0, 0.22, **faults)


STOPPED = inputs(0.0, 0.0, 0.0, 15.0, 0.0, lit=False)


def run(p, s, inp, seconds, dt=1.0):
    """Step for `seconds` at constant inputs; returns the state and the last outputs."""
    o = None
    for _ in range(round(seconds / dt)):
        s, o = oil.step(p, s, inp, dt)
    return s, o


def settled(p, inp):
    s = oil.initial_state(p, inp, running=True)
    return oil.step(p, s, inp, 0.01)


def degC(o):
    return degR_to_degC(o.temperature_degR)


def start(p, s, t_degC, dt=1.0, seconds=60.0):
    """A start from rest: N2 and N1 ramp to ground idle over a minute, light-up at 20 % N2."""
    out = []
    for k in range(round(seconds / dt)):
        f = (k + 1) * dt / seconds
        n2 = 58.0 * f
        inp = inputs(31.9 * f, n2, 1500.0 if n2 > 20.0 else 0.0, t_degC, 0.04 * f, lit=n2 > 20.0)
        s, o = oil.step(p, s, inp, dt)
        out.append((n2, o))
    return s, out


# ------------------------------------------------------------------------------------ pressure
def test_idle_pressure_in_band_near_md11_figure():
    _, o = settled(CF6, idle())
    assert 15.0 <= o.pressure_psid <= 45.0          # systems.md 1.2 (md11#1447): ~30, 15-45
    assert abs(o.pressure_psid - 30.0) < 6.0
    assert not o.filter_bypass and not o.pump_air


def test_takeoff_pressure_in_band_and_full_flow_rises_with_n2():
    _, o_to = settled(CF6, takeoff())
    assert 55.0 <= o_to.pressure_psid <= 110.0      # "rarely > 80 psi", LEAP 100 % -> 82 psi
    # full flow, no regulating valve: pressure keeps rising with N2 at the same oil temperature
    s = settled(CF6, idle())[0]
    p = [oil.step(CF6, s, idle()._replace(n2_pct=n2), 0.01)[1].pressure_psid
         for n2 in (58.0, 70.0, 85.0, 100.0)]
    assert all(b > a + 5.0 for a, b in zip(p, p[1:]))


def test_pressure_comes_alive_with_n2_during_a_start():
    s = oil.initial_state(CF6, STOPPED, running=False)
    assert oil.step(CF6, s, STOPPED, 1.0)[1].pressure_psid == 0.0
    s, trace = start(CF6, s, 15.0)
    pressures = [o.pressure_psid for _, o in trace]
    assert all(b > a for a, b in zip(pressures, pressures[1:]))
    at = {round(n2): o.pressure_psid for n2, o in trace}
    # LEAP-1A start curve (systems.md 1.2, flybywiresim PR #7724): 24 % 6 psi, 43 % 24 psi
    assert 3.0 < at[24] < 15.0
    assert 15.0 < at[43] < 35.0


def test_cold_oil_reads_higher_pressure_than_warm_at_the_same_n2():
    warm = settled(CF6, idle())[0]
    cold = warm._replace(temperature_degR=degC_to_degR(-10.0))
    p_warm = oil.step(CF6, warm, idle(), 0.01)[1].pressure_psid
    p_cold = oil.step(CF6, cold, idle(), 0.01)[1].pressure_psid
    assert p_cold > 2.0 * p_warm


def test_very_cold_oil_is_held_by_the_pressure_limiting_valve():
    warm = settled(CF6, idle())[0]
    readings = [oil.step(CF6, warm._replace(temperature_degR=degC_to_degR(t)), idle(), 0.01)[1]
                for t in (-40.0, -25.0)]
    relief = CF6.relief_psid
    for o in readings:
        assert o.pressure_psid + o.filter_dp_psid <= relief + 1e-6
        assert o.pressure_psid > 100.0
        assert o.filter_bypass                       # cold oil: the filter bypass indication


def test_windmilling_at_fl350_keeps_pressure():
    s, _ = run(CF6, settled(CF6, cruise())[0], cruise(), 600.0)
    wm = inputs(25.0, 28.0, 0.0, -25.0, 0.0, lit=False)   # N2 about 20-30 % (plausibility.md)
    low = math.inf
    for _ in range(30):
        s, o = run(CF6, s, wm, 60.0)
        low = min(low, o.pressure_psid)
    assert low > 3.0                                # md11#204: ~14 psi at FL290 M0.80


def test_pump_health_zero_gives_no_pressure():
    s = settled(CF6, takeoff())[0]
    s, o = oil.step(CF6, s, takeoff(pump_health=0.0), 0.1)
    assert o.pressure_psid == 0.0 and o.filter_dp_psid == 0.0
    half = oil.step(CF6, settled(CF6, takeoff())[0], takeoff(pump_health=0.5), 0.1)[1]
    assert 0.0 < half.pressure_psid < settled(CF6, takeoff())[1].pressure_psid


# ------------------------------------------------------------------------------------ temperature
@pytest.mark.parametrize("soak_degC", [-10.0, 0.0, 15.0])
def test_cold_soaked_start_warms_over_minutes(soak_degC):
    s = oil.initial_state(CF6, inputs(0, 0, 0, soak_degC, 0, lit=False), running=False)
    assert s.temperature_degR == degC_to_degR(soak_degC)
    s, _ = start(CF6, s, soak_degC)
    s, o1 = run(CF6, s, idle(soak_degC), 60.0)
    s, o10 = run(CF6, s, idle(soak_degC), 540.0)
    assert degC(o10) >= 40.0                        # issue 13: >= 40 C after 10 min at idle
    # over minutes, not at once: a minute into idle, well short of the 10-minute temperature
    assert degC(o1) - soak_degC < 0.6 * (degC(o10) - soak_degC)
    assert degC(o10) < 100.0


def test_takeoff_and_climb_stay_below_the_continuous_limit():
    s = settled(CF6, idle())[0]
    t_idle = degR_to_degC(s.temperature_degR)
    hottest = -math.inf
    for _ in range(300):                             # take-off power 5 min
        s, o = oil.step(CF6, s, takeoff(), 1.0)
        hottest = max(hottest, degC(o))
    assert degC(o) > t_idle + 20.0                  # the oil heats with power
    for k in range(1200):                            # climb 20 min (notional climb schedule)
        f = k / 1200.0
        inp = inputs(97.0 - 4.0 * f, 98.0 - 3.0 * f, 14000.0 - 7000.0 * f, 15.0 - 40.0 * f,
                     0.8 - 0.45 * f)
        s, o = oil.step(CF6, s, inp, 1.0)
        hottest = max(hottest, degC(o))
    assert hottest < 160.0                          # systems.md 1.3: 160 C continuous


@pytest.mark.parametrize("fuel_degC", [-25.0, -40.0, 0.0])
def test_cruise_settles_between_70_and_130(fuel_degC):
    inp = cruise()._replace(fuel_temp_degR=degC_to_degR(fuel_degC))
    s, o = run(CF6, settled(CF6, takeoff())[0], inp, 3000.0)
    s, o2 = run(CF6, s, inp, 600.0)
    assert 70.0 <= degC(o2) <= 130.0
    assert abs(degC(o2) - degC(o)) < 2.0            # settled
    # the steady state initial_state solves is the one the steps reach
    assert abs(degR_to_degC(oil.initial_state(CF6, inp, running=True).temperature_degR)
               - degC(o2)) < 0.5


def test_heat_rises_with_speed_and_load():
    q_idle = settled(CF6, idle())[1].heat_btu_s
    q_cruise = settled(CF6, cruise())[1].heat_btu_s
    q_to = settled(CF6, takeoff())[1].heat_btu_s
    assert 0.0 < q_idle < q_cruise < q_to


# ------------------------------------------------------------------------------------ quantity
def test_gulping_after_start_and_return_after_shutdown():
    s = oil.initial_state(CF6, STOPPED, running=False)
    q0 = oil.step(CF6, s, STOPPED, 1.0)[1].quantity_qt
    assert 24.0 <= q0 <= 25.0                       # pre-flight, about 24-25 qt
    s, _ = start(CF6, s, 15.0)
    s, o = run(CF6, s, idle(), 240.0)
    assert 2.0 <= q0 - o.quantity_qt <= 6.0         # gulping 2-6 qt on a CF6 class
    assert 20.0 <= o.quantity_qt <= 22.5            # OMB ILF2-13: ~21 qt after start, 22 limit
    q_run = o.quantity_qt
    # shutdown: the spools run down over ~40 s, the oil drains back over a minute or two
    q = []
    for k in range(240):
        f = max(0.0, 1.0 - k / 40.0)
        s, o = oil.step(CF6, s, inputs(31.9 * f, 58.0 * f, 0.0, 15.0, 0.0, lit=False), 1.0)
        q.append(o.quantity_qt)
    assert q[-1] > q_run + 2.0
    assert q[-1] > q0 - 0.3                         # all back (warm oil: a little expanded)
    assert q[-1] - q[-30] < 0.1                     # and settled
    # over a minute or two, not at once: 10 s after the spools stop, less than 80 % is back
    assert q[50] - q_run < 0.8 * (q[-1] - q_run)


def test_more_oil_is_held_at_take_off_than_at_idle():
    held_idle = oil.initial_state(CF6, idle(), running=True).held_qt
    held_to = oil.initial_state(CF6, takeoff(), running=True).held_qt
    assert 2.0 <= held_idle < held_to <= 6.0


def test_slow_consumption():
    s = settled(CF6, cruise())[0]
    s2, _ = run(CF6, s, cruise(), 3600.0, dt=5.0)
    used = s.inventory_qt - s2.inventory_qt
    assert 0.05 <= used <= 0.3                      # systems.md 1.4: < 0.3 qt/h (PW4000 limit)


def test_leak_empties_the_tank_then_the_pressure_falls():
    s = settled(CF6, idle())[0]
    leak = idle(leak_qt_per_min=1.0)
    p_normal = oil.step(CF6, s, idle(), 0.01)[1].pressure_psid
    first_air = None
    trace = []
    for k in range(40 * 60):
        s, o = oil.step(CF6, s, leak, 1.0)
        trace.append(o)
        if o.pump_air and first_air is None:
            first_air = k
    assert first_air is not None
    # the quantity goes first, the pressure after (systems.md 1.4, ASRS 928961)
    before = trace[first_air - 60]
    assert before.quantity_qt < 6.0 and before.pressure_psid > 0.9 * p_normal
    assert trace[-1].quantity_qt == pytest.approx(0.0, abs=1e-6)
    assert trace[-1].pressure_psid < 1.0 and trace[-1].pump_air


# ------------------------------------------------------------------------------------ filter
def test_clogged_filter_raises_dp_and_the_bypass_indication_has_hysteresis():
    s = settled(CF6, cruise())[0]
    clean = oil.step(CF6, s, cruise(), 0.1)[1]
    assert clean.filter_dp_psid < 5.0 and not clean.filter_bypass
    clogged = oil.step(CF6, s, cruise(filter_clog=0.97), 0.1)
    assert clogged[1].filter_dp_psid > 26.0 and clogged[1].filter_bypass
    # dp back between the switch's off and on points: the indication holds, below off it clears
    s_on = clogged[0]
    mid = next(c for c in [x / 1000.0 for x in range(970, 0, -1)]
               if 22.5 < oil.step(CF6, s, cruise(filter_clog=c), 0.1)[1].filter_dp_psid < 25.5)
    assert oil.step(CF6, s_on, cruise(filter_clog=mid), 0.1)[1].filter_bypass
    assert not oil.step(CF6, s, cruise(filter_clog=mid), 0.1)[1].filter_bypass
    assert not oil.step(CF6, s_on, cruise(filter_clog=0.5), 0.1)[1].filter_bypass
    # the bypass valve holds the dp near its setting even with the element blocked
    blocked = oil.step(CF6, s, cruise(filter_clog=1.0), 0.1)[1]
    assert blocked.filter_dp_psid < 45.0 and blocked.pressure_psid > 0.9 * clean.pressure_psid


def test_a_minus_10_start_may_trip_the_bypass_indication_briefly():
    s = oil.initial_state(CF6, inputs(0, 0, 0, -10.0, 0, lit=False), running=False)
    s, trace = start(CF6, s, -10.0)
    assert any(o.filter_bypass for _, o in trace)
    s, o = run(CF6, s, idle(-10.0), 180.0)
    assert not o.filter_bypass


# ------------------------------------------------------------------------------------ step size
def _trace(dt):
    """Cold start, 5 min idle, 3 min take-off, shutdown: outputs every 10 s."""
    s = oil.initial_state(CF6, inputs(0, 0, 0, 0.0, 0, lit=False), running=False)
    out, t = [], 0.0
    n = round(10.0 / dt)
    for k in range(round(600.0 / dt)):
        t = k * dt
        if t < 60.0:
            f = t / 60.0
            inp = inputs(31.9 * f, 58.0 * f, 1500.0 if f > 0.35 else 0.0, 0.0, 0.04 * f)
        elif t < 360.0:
            inp = idle(0.0)
        elif t < 540.0:
            inp = takeoff(0.0)
        else:
            inp = inputs(0.0, 0.0, 0.0, 0.0, 0.0, lit=False)
        s, o = oil.step(CF6, s, inp, dt)
        if (k + 1) % n == 0:
            out.append(o)
    return out


def test_results_do_not_depend_on_the_step_size():
    fine, coarse = _trace(0.1), _trace(1.0)
    assert len(fine) == len(coarse) == 60
    for a, b in zip(fine, coarse):
        assert abs(a.temperature_degR - b.temperature_degR) < 0.5 * 1.8
        assert abs(a.quantity_qt - b.quantity_qt) < 0.1
    # pressure compared at steady speeds (in the ramps the inputs themselves differ per step)
    for a, b in zip(fine[7:35] + fine[37:54], coarse[7:35] + coarse[37:54]):
        assert abs(a.pressure_psid - b.pressure_psid) < 0.5


# ------------------------------------------------------------------------------------ states
def test_initial_states():
    cold = oil.initial_state(CF6, inputs(0, 0, 0, -10.0, 0, lit=False), running=False)
    assert cold.temperature_degR == degC_to_degR(-10.0)
    assert cold.held_qt == 0.0 and cold.inventory_qt == CF6.serviced_qt
    o = oil.step(CF6, cold, inputs(0, 0, 0, -10.0, 0, lit=False), 0.5)[1]
    assert o.pressure_psid == 0.0 and o.quantity_qt < CF6.serviced_qt   # a cold tank reads low
    warm = oil.initial_state(CF6, takeoff(), running=True)
    s, o = run(CF6, warm, takeoff(), 60.0)
    assert abs(s.temperature_degR - warm.temperature_degR) < 0.3        # already settled
    assert abs(s.held_qt - warm.held_qt) < 0.05


def test_step_is_pure():
    s = settled(CF6, idle())[0]
    inp = idle(leak_qt_per_min=0.5)
    a = oil.step(CF6, s, inp, 0.5)
    b = oil.step(CF6, s, inp, 0.5)
    assert a == b and s == settled(CF6, idle())[0]


# ------------------------------------------------------------------------------------ gexx
def test_gexx_oil_is_smaller_and_sane():
    assert GEXX is not None
    gi = inputs(70.0, 70.0, 590.0, 15.0, 540.0 / 2100.0)
    gm = inputs(100.0, 100.0, 1750.0, 15.0, 1.0)
    s_i, o_i = settled(GEXX, gi)
    s_m, o_m = settled(GEXX, gm)
    assert 15.25 < o_i.pressure_psid < o_m.pressure_psid < 60.0
    assert o_m.pressure_psid > 30.0
    assert 50.0 < degC(o_i) < degC(o_m) < 130.0
    assert o_m.quantity_qt < 0.25 * settled(CF6, takeoff())[1].quantity_qt
    assert o_m.heat_btu_s < 0.2 * settled(CF6, takeoff())[1].heat_btu_s
    # a cold start warms over minutes there too
    s = oil.initial_state(GEXX, inputs(0, 0, 0, -10.0, 0, lit=False), running=False)
    s, o = run(GEXX, s, inputs(70.0, 70.0, 590.0, -10.0, 0.26), 600.0)
    assert degC(o) >= 40.0


# ------------------------------------------------------------------------------------ data
def _copy(tmp_path, edit):
    d = tmp_path / "eng"
    d.mkdir()
    text = (ENGINES / "cf6-class" / "oil.toml").read_text()
    (d / "oil.toml").write_text(edit(text))
    return d


def _set(key, value):
    return lambda text: re.sub(rf"(?m)^{key} = [^#\n]*", f"{key} = {value} ", text, count=1)


@pytest.mark.parametrize("edit, match", [
    (_set("rated_flow_gpm", "-1.0"), r"key 'pump\.rated_flow_gpm'.*outside the allowed range"),
    (_set("switch_off_psid", "30.0"), r"key 'filter\.switch_off_psid'.*hysteresis"),
    (_set("nu_hot_cSt", "40.0"), r"key 'fluid\.nu_hot_cSt'"),
    (_set("pickup_dry_qt", "3.5"), r"key 'tank\.pickup_dry_qt'"),
    (_set("orifice_psid", '"high"'), r"key 'jets\.orifice_psid'.*expected a number"),
    (lambda t: t.replace("drain_tau_s", "drain_time_s"), r"key 'tank\.drain_t"),
    (lambda t: t + "\n[extra]\nx = 1\n", r"key 'extra': unknown key"),
])
def test_bad_oil_data_names_the_key(tmp_path, edit, match):
    d = _copy(tmp_path, edit)
    with pytest.raises(ConfigError, match=match) as exc:
        oil.load_oil(d)
    assert "oil.toml" in str(exc.value)


def test_no_oil_file_means_no_oil_system(tmp_path):
    assert oil.load_oil(tmp_path) is None
    shutil.copy(ENGINES / "gexx" / "oil.toml", tmp_path / "oil.toml")
    assert oil.load_oil(tmp_path) == GEXX


# ------------------------------------------------------------------------------------ issue 14
def test_a_distressed_bearings_heat_warms_the_oil():
    """extra_heat_btu_s (bearing-failure) adds to the bearings' heat: the oil settles hotter,
    by about the heat over the sinks' conductance; 0 is the healthy engine exactly."""
    s, o0 = settled(CF6, cruise())
    assert settled(CF6, cruise(extra_heat_btu_s=0.0)) == (s, o0)
    s1, o1 = run(CF6, s, cruise(extra_heat_btu_s=20.0), 1.0)
    assert o1.heat_btu_s == pytest.approx(o0.heat_btu_s + 20.0, rel=0.01)
    _, o2 = run(CF6, s1, cruise(extra_heat_btu_s=20.0), 3600.0, dt=5.0)
    assert degC(o2) > degC(o0) + 5.0
    assert o2.pressure_psid < o0.pressure_psid        # hotter, thinner oil reads lower
