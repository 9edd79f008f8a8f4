"""Issue 13 point 3, start air: the duct's sources (APU bleed with altitude, ground cart,
cross-bleed from a donor's compressor), each under the starters' demand; the start valve's travel; the
starter's duty cycle (747-400 CF6-80C2 company manual: 1 min on / 1 min off, up to 5 min
extended) and its torque after a trip. Bands from ../shared/reference/systems.md section 3."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from conftest import ROOT
from plugin.atmosphere import engine_face, isa
from plugin.config import ConfigError
from plugin.systems.start_air import (DuctInputs, ValveInputs, duct_pressure_psig, initial_valve,
                                      load_start_air, step_valve)

CF6 = ROOT / "engines" / "cf6-class"
GEXX = ROOT / "engines" / "gexx"
PAMB, TAMB = 14.696, 518.67
P3_IDLE, P3_HIGH = 58.0, 250.0          # cf6-class ground idle; high power (~85 % N2)


@pytest.fixture(scope="module")
def p():
    return load_start_air(CF6)


def duct(p, pamb=PAMB, apu=False, cart=False, rest=True, donors=(), demand=0.0):
    """donors: (bleed_cmd, p3_psia, running) per engine."""
    return duct_pressure_psig(p, DuctInputs(pamb, apu, cart, rest,
                                            tuple(d[0] for d in donors),
                                            tuple(d[1] for d in donors),
                                            tuple(d[2] for d in donors), demand))


def crank(p, schedule, duct_psig=35.0, dt=0.1, state=None):
    """schedule: (valve commanded, seconds) pairs. Returns the last state, the outputs of every
    step and the time of the first duty-cycle trip (None)."""
    s = state or initial_valve(p, running=False, t_degR=TAMB)
    t, trip, outs = 0.0, None, []
    for cmd, dur in schedule:
        for _ in range(int(round(dur / dt))):
            s, o = step_valve(p, s, ValveInputs(cmd, duct_psig, PAMB, 20.0, TAMB), dt)
            t += dt
            outs.append(o)
            if o.duty_exceeded and trip is None:
                trip = t
    return s, outs, trip


# ------------------------------------------------------------------------------- the duct
@pytest.mark.parametrize("folder", [CF6, GEXX], ids=["cf6-class", "gexx"])
def test_apu_at_sea_level_is_inside_the_747_band(folder):
    q = load_start_air(folder)
    assert 32.0 <= duct(q, apu=True) <= 47.0         # PW-AMM: 32-47 psig before start
    assert 32.0 <= duct(q, apu=True, demand=1.0) <= 47.0   # and through one normal start


def test_no_source_no_pressure(p):
    assert duct(p) == 0.0
    assert duct(p, demand=1.0) == 0.0
    # a donor's bleed needs the donor running, and the bleed commanded
    assert duct(p, donors=[(True, P3_HIGH, False)], demand=1.0) == 0.0
    assert duct(p, donors=[(False, P3_HIGH, True)], demand=1.0) == 0.0


def test_apu_pressure_falls_with_altitude_and_stops_above_its_limit(p):
    prev = duct(p, apu=True, demand=1.0)
    for alt in (5000.0, 10000.0, 15000.0):
        pamb = isa(alt)[0]
        now = duct(p, pamb=pamb, apu=True, demand=1.0)
        assert now < prev
        prev = now
        # 737: min 30 psi at MSL minus 1/2 psi per 1000 ft, max 48
        assert 30.0 - 0.5 * alt / 1000.0 - 1.0 <= duct(p, pamb=pamb, apu=True) <= 48.0
    assert duct(p, pamb=isa(18000.0)[0], apu=True) == 0.0     # no APU bleed above 17,000 ft


def test_ground_cart_only_at_rest_on_the_ground(p):
    assert duct(p, cart=True, rest=False, demand=1.0) == 0.0
    assert 30.0 <= duct(p, cart=True, rest=True, demand=1.0) <= 50.0   # generic ATS 30-50 psi
    assert duct(p, cart=True, rest=True) == pytest.approx(45.0)       # CL-604 cart 45 psi


def test_donor_at_idle_is_weaker_than_a_donor_at_high_power(p):
    idle_dry = duct(p, donors=[(True, P3_IDLE, True)])
    idle = duct(p, donors=[(True, P3_IDLE, True)], demand=1.0)
    high = duct(p, donors=[(True, P3_HIGH, True)], demand=1.0)
    assert idle < 32.0 < 50.0 <= high <= 60.0 + 1e-9     # regulated at most 60 psig (CL-604)
    assert idle < 0.75 * idle_dry        # the idle donor's small flow capacity: it sags
    # with several sources the strongest sets the duct (check valves)
    both = duct(p, apu=True, donors=[(True, P3_IDLE, True), (True, P3_HIGH, True)], demand=1.0)
    assert both == pytest.approx(high)


def test_two_starters_on_one_source_lower_the_pressure(p):
    none, one, two = (duct(p, apu=True, demand=d) for d in (0.0, 1.0, 2.0))
    assert none > one > two
    assert two < 32.0 <= one             # two starters pull the APU below the normal duct
    assert duct(p, donors=[(True, P3_IDLE, True)], demand=2.0) < \
        duct(p, donors=[(True, P3_IDLE, True)], demand=1.0)


# ------------------------------------------------------------------------------- the valve
def test_valve_opens_and_closes_over_its_travel_time(p):
    dt = 0.02
    s = initial_valve(p, running=False, t_degR=TAMB)
    opened, t = None, 0.0
    for _ in range(200):
        s, o = step_valve(p, s, ValveInputs(True, 35.0, PAMB, 10.0, TAMB), dt)
        t += dt
        if abs(t - 0.6) < dt / 2:
            assert 0.2 < o.valve_open_norm < 0.8
            assert PAMB < o.supply_psia < PAMB + 35.0
        if opened is None and o.valve_open_norm >= 1.0:
            opened = t
    assert 1.0 <= opened <= 1.5                       # FBW: 1.2-1.7 s after ENG MASTER
    assert o.supply_psia == pytest.approx(PAMB + 35.0)
    closed, t = None, 0.0
    for _ in range(200):
        s, o = step_valve(p, s, ValveInputs(False, 35.0, PAMB, 10.0, TAMB), dt)
        t += dt
        if closed is None and o.valve_open_norm <= 0.0:
            closed = t
    assert 1.0 <= closed <= 1.5
    assert o.supply_psia == PAMB


def test_closed_valve_gives_ambient_and_the_malfunction_hooks(p):
    s = initial_valve(p, running=False, t_degR=TAMB)
    s, o = step_valve(p, s, ValveInputs(False, 45.0, 10.5, 0.0, TAMB), 0.1)
    assert o.supply_psia == 10.5 and o.valve_open_norm == 0.0
    s, outs, _ = crank(p, [(True, 3.0)])
    s2, o = step_valve(p, s, ValveInputs(True, 35.0, PAMB, 20.0, TAMB, starter_failed=True), 0.1)
    assert o.supply_psia == PAMB and o.torque_factor == 0.0   # a failed starter: no torque
    for _ in range(50):                                       # stuck open: it will not close
        s, o = step_valve(p, s, ValveInputs(False, 35.0, PAMB, 60.0, TAMB, stuck_open=True), 0.1)
    assert o.valve_open_norm == 1.0 and o.supply_psia == pytest.approx(PAMB + 35.0)


def test_no_duct_pressure_no_rotation():
    """The real engine's starter fed through the valve: an empty duct turns nothing."""
    from plugin.engines import load_engine
    from plugin.interfaces import engine_inputs
    m = load_engine("cf6-class")
    q = load_start_air(CF6)
    p2, t2 = engine_face(PAMB, TAMB, 0.0, m.p.inlet_recovery)
    es, d = m.initial_state(engine_inputs(0.0, p2, t2, PAMB, cutoff=True), running=False)
    vs = initial_valve(q, running=False, t_degR=TAMB)
    for apu, n2_min in ((False, None), (True, 2.0)):
        for _ in range(300):                                  # 10 s at 30 Hz
            dp = duct(q, apu=apu, demand=vs.open_norm)
            vs, vo = step_valve(q, vs, ValveInputs(True, dp, PAMB, d.n2_pct, TAMB), 1 / 30)
            es, d = m.step(es, engine_inputs(0.0, p2, t2, PAMB, starter=True, cutoff=True,
                                             start_air_psia=vo.supply_psia), 1 / 30)
        if n2_min is None:
            assert d.n2_pct < 0.1 and vo.supply_psia == PAMB
        else:
            assert d.n2_pct > n2_min                          # the APU turns it


def test_cross_bleed_from_an_idle_donor_cranks_slower():
    """Dry crank of the real engine fed by the duct (the valve's opening is the demand): the time
    to 15 % N2 (the EEC's lowest fuel-on speed) from a donor at idle and at high power."""
    from plugin.engines import load_engine
    from plugin.interfaces import engine_inputs
    m = load_engine("cf6-class")
    q = load_start_air(CF6)
    p2, t2 = engine_face(PAMB, TAMB, 0.0, m.p.inlet_recovery)
    times = {}
    for p3 in (P3_IDLE, P3_HIGH):
        es, d = m.initial_state(engine_inputs(0.0, p2, t2, PAMB, cutoff=True), running=False)
        vs = initial_valve(q, running=False, t_degR=TAMB)
        t = 0.0
        while d.n2_pct < 15.0 and t < 60.0:
            dp = duct(q, donors=[(True, p3, True)], demand=vs.open_norm)
            vs, vo = step_valve(q, vs, ValveInputs(True, dp, PAMB, d.n2_pct, TAMB), 1 / 30)
            es, d = m.step(es, engine_inputs(0.0, p2, t2, PAMB, starter=True, cutoff=True,
                                             start_air_psia=vo.supply_psia), 1 / 30)
            t += 1 / 30
        times[p3] = t
    assert times[P3_HIGH] < 0.6 * times[P3_IDLE], times


# ------------------------------------------------------------------------- the duty cycle
def test_continuous_cranking_trips_after_about_five_minutes(p):
    _, outs, trip = crank(p, [(True, 360.0)])
    assert trip is not None and 270.0 <= trip <= 330.0, trip     # extended limit: 5 min
    assert outs[-1].duty_exceeded


def test_normal_starts_never_trip(p):
    _, outs, trip = crank(p, [(True, 55.0), (False, 60.0)] * 3)  # three 55 s starts, 60 s off
    assert trip is None
    _, outs, trip = crank(p, [(True, 60.0), (False, 60.0)] * 3)  # 1 min on / 1 min off x3
    assert trip is None
    assert all(o.torque_factor == 1.0 for o in outs)


def test_long_cycles_need_their_cooling(p):
    _, _, trip = crank(p, [(True, 240.0), (False, 60.0), (True, 240.0)])
    assert trip is not None                      # two long cycles one minute apart trip
    # after 10 min of cranking (past the limit) 5 min off is not enough; after the manual's
    # 20 min off a normal start goes through without a trip
    s, _, _ = crank(p, [(True, 600.0)])
    s5, outs, _ = crank(p, [(False, 300.0)], state=s)
    assert outs[-1].duty_exceeded
    s20, outs, _ = crank(p, [(False, 1200.0)], state=s)
    assert not outs[-1].duty_exceeded
    _, outs, trip = crank(p, [(True, 55.0)], state=s20)
    assert trip is None and outs[-1].torque_factor == 1.0


def test_torque_suffers_after_a_trip_and_recovers_on_cooling(p):
    s, outs, trip = crank(p, [(True, 330.0)])
    tripped = [o for o in outs if o.duty_exceeded]
    assert tripped[0].torque_factor < 1.0
    assert tripped[-1].torque_factor < tripped[0].torque_factor   # worse while it keeps going
    assert tripped[-1].supply_psia < PAMB + 35.0 * tripped[-1].torque_factor + 1e-9
    s, outs, _ = crank(p, [(False, 1800.0)], state=s)
    below = next(i for i, o in enumerate(outs) if o.starter_temp_degR < p.thermal.limit_degR)
    assert outs[below].duty_exceeded                               # hysteresis
    assert not outs[-1].duty_exceeded
    _, o2, _ = crank(p, [(True, 5.0)], state=s)
    assert o2[-1].torque_factor == 1.0
    assert o2[-1].supply_psia == pytest.approx(PAMB + 35.0)


def test_step_size_does_not_matter(p):
    sched = [(True, 200.0), (False, 100.0), (True, 150.0)]
    fine, _, trip_f = crank(p, sched, dt=1 / 120)
    coarse, _, trip_c = crank(p, sched, dt=1.0)
    assert coarse.temp_degR == pytest.approx(fine.temp_degR, abs=1.0)
    assert coarse.open_norm == fine.open_norm
    assert (trip_f is None) == (trip_c is None)


# ------------------------------------------------------------------------------- bad data
@pytest.mark.parametrize("old,new,key", [
    ("open_s = 1.2", "open_s = -1.0", "valve.open_s"),
    ("pressure_sl_psig = 40.0", "", "apu.pressure_sl_psig"),
    ("port_frac = 0.85", "port_frac = 0.85\nport_fraction = 0.8", "cross_bleed.port_fraction"),
    ("reset_degR = 785.0", "reset_degR = 900.0", "thermal.reset_degR"),
    ("flow_ref_lbm_s = 2.6", 'flow_ref_lbm_s = "lots"', "starter.flow_ref_lbm_s"),
])
def test_bad_data_names_the_key(tmp_path, old, new, key):
    text = (CF6 / "start_air.toml").read_text()
    assert old in text
    (tmp_path / "start_air.toml").write_text(text.replace(old, new, 1))
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        load_start_air(tmp_path)


def test_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="start_air.toml"):
        load_start_air(tmp_path)
    shutil.copy(CF6 / "start_air.toml", tmp_path / "start_air.toml")
    assert load_start_air(Path(tmp_path)) == load_start_air(CF6)
