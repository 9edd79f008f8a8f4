"""The cf6-class EEC as a FADEC (issue 16): thrust ratings on the lever, flat rating, ground,
flight and approach idles, and the quality of lever steps from any idle to climb and take-off
and back, at sea level, 10,000 ft / M0.45, FL200 / M0.7 and FL350 / M0.8."""

from __future__ import annotations

import math

import pytest

from plugin.atmosphere import flight_condition, pressure_altitude_ft
from plugin.engines import load_engine
from plugin.interfaces import Health, engine_inputs, with_lever
from plugin.units import T_SL_DEGR, degR_to_degC

RATED_LBF = 58000.0
EGT_RED_C = 960.0
CLIMB, TAKEOFF = 0.80, 1.0              # ratings.toml [lever]: climb; the forward stop
CONDITIONS = [(0.0, 0.0), (10000.0, 0.45), (20000.0, 0.7), (35000.0, 0.8)]
DT = 1.0 / 120.0


@pytest.fixture(scope="module")
def fan():
    return load_engine("cf6-class").running_model


def at(m, alt, mach, lever, disa=0.0, **kw):
    fc = flight_condition(alt, mach, disa, m.p.inlet_recovery)
    kw.setdefault("on_ground", mach == 0.0)      # ground idle at rest, flight idle aloft
    return engine_inputs(lever, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach, **kw)


def run(m, inp0, lever, until_s):
    """Steady at inp0, the lever stepped at 0 s: [(t, out)] and the new steady state."""
    s, _ = m.initial_state(inp0)
    inp = with_lever(inp0, lever)
    _, final = m.initial_state(inp)
    rows = []
    for k in range(1, int(round(until_s / DT)) + 1):
        s, o = m.step(s, inp, DT)
        rows.append((k * DT, o))
    return rows, final


def t95(rows, f0, f1):
    return next(t for t, o in rows if (o.thrust_lbf - f0) / (f1 - f0) >= 0.95)


def settled(rows, final):
    """The largest N1 departure (points of % N1, as the gauge reads) from 5 s after N1 first
    comes within 0.5 of its final value. (At a ground idle of N1 25 %, 0.5 % of the value would
    be 0.13 points: less than the drift of the metal's heat soak after a chop from take-off.)"""
    n1f = final.n1_pct
    first = next(t for t, o in rows if abs(o.n1_pct - n1f) <= 0.5)
    after = [abs(o.n1_pct - n1f) for t, o in rows if t >= first + 5.0]
    assert after, "N1 settles too late to be judged"
    return max(after)


# ---------------------------------------------------------------------------- ratings and lever
@pytest.mark.parametrize("alt,mach,disa", [(0.0, 0.0, 0.0), (0.0, 0.0, 72.0), (5000.0, 0.2, 0.0),
                                           (10000.0, 0.45, -30.0), (35000.0, 0.85, 0.0)])
def test_the_lever_asks_more_as_it_advances_and_full_forward_is_the_top_rating(fan, alt, mach,
                                                                               disa):
    c = fan.p.control
    r = c.ratings
    fc = flight_condition(alt, mach, disa, fan.p.inlet_recovery)
    h = pressure_altitude_ft(fc.pamb_psia)
    pts = r.lever_points(c.n1c_idle_pct, fc.t2_degR, h)
    assert [p[0] for p in pts] == [0.0, r.lever_climb, r.lever_continuous, r.lever_takeoff, 1.0]
    ys = [p[1] for p in pts]
    assert all(b >= a for a, b in zip(ys, ys[1:]))
    levers = [k / 50.0 for k in range(51)]
    demand = [c.n1c_demand_pct(v, fc.t2_degR, fc.pamb_psia) for v in levers]
    assert all(b >= a - 1e-12 for a, b in zip(demand, demand[1:]))
    assert demand[-1] == pytest.approx(min(r.n1c_pct("takeoff", fc.t2_degR, h),
                                           max(ys)))
    assert c.n1c_demand_pct(CLIMB, fc.t2_degR, fc.pamb_psia) == pytest.approx(ys[1])


def test_the_ratings_are_the_fcom_tables(fan):
    """Sea level, TAT 15 C: take-off 103.8 %N1 (FCOM) is the design point; climb 96.6."""
    r = fan.p.control.ratings
    t2 = T_SL_DEGR
    assert r.n1c_pct("takeoff", t2, 0.0) == pytest.approx(100.0, abs=0.01)
    assert r.n1c_pct("climb", t2, 0.0) / r.n1_scale == pytest.approx(96.6, abs=0.05)
    assert r.n1c_pct("cruise", t2, 0.0) / r.n1_scale == pytest.approx(96.6 - 4.5, abs=0.05)
    # above the corner (TAT 35 C at sea level) N1 falls: 57 C gives 103.2 %N1
    t57 = (57.0 + 273.15) * 1.8
    n1 = r.n1c_pct("takeoff", t57, 0.0) * math.sqrt(t57 / T_SL_DEGR) / r.n1_scale
    assert n1 == pytest.approx(103.2, abs=0.05)
    # above 18,000 ft full forward is maximum continuous
    assert r.n1c_pct("takeoff", 430.0, 25000.0) == pytest.approx(
        r.n1c_pct("continuous", 430.0, 25000.0))


@pytest.mark.parametrize("disa", [-54.0, 0.0])
def test_take_off_thrust_is_flat_rated_on_cold_and_standard_days(fan, disa):
    _, o = fan.initial_state(at(fan, 0.0, 0.0, TAKEOFF, disa))
    assert o.thrust_lbf == pytest.approx(RATED_LBF, rel=0.01)


def test_on_a_hot_day_take_off_keeps_its_egt_margin(fan):
    """ISA+40 C at sea level: less thrust, steady EGT at least 20 C under the red line, and a slam
    from ground idle never above it."""
    inp = at(fan, 0.0, 0.0, 0.0, 72.0)
    rows, final = run(fan, inp, TAKEOFF, 15.0)
    assert final.thrust_lbf < 0.9 * RATED_LBF
    assert degR_to_degC(final.t45_degR) <= EGT_RED_C - 20.0
    assert max(degR_to_degC(o.t45_degR) for _, o in rows) < EGT_RED_C


def test_the_egt_limiter_holds_the_red_line(fan):
    """A hot section in distress (HPT efficiency 12 % down) on a hot day: the EGT limiter, not
    the lever, governs the slam's top, at the red line."""
    inp = at(fan, 0.0, 0.0, 0.0, 72.0)._replace(health=Health(hpt_eff=0.88))
    rows, final = run(fan, inp, TAKEOFF, 20.0)
    peak = max(degR_to_degC(o.t45_degR) for _, o in rows)
    assert final.n1_pct < 99.0                        # short of the lever's demand
    assert degR_to_degC(final.t45_degR) == pytest.approx(EGT_RED_C, abs=3.0)
    assert peak < EGT_RED_C + 10.0


# ---------------------------------------------------------------------------- idles
def test_ground_flight_and_approach_idles(fan):
    c = fan.p.control
    assert c.idle_n2_pct(at(fan, 0.0, 0.0, 0.0)) == pytest.approx(63.0)
    for alt, mach in [(1500.0, 0.25)] + CONDITIONS[1:]:
        air = at(fan, alt, mach, 0.0, on_ground=False)
        app = at(fan, alt, mach, 0.0, on_ground=False, approach=True)
        fi, ai = c.idle_n2_pct(air), c.idle_n2_pct(app)
        assert fi >= 63.0 and fi <= ai <= max(fi, 73.0)
        _, o = fan.initial_state(air)
        assert o.n2_pct == pytest.approx(fi, abs=0.01)
        # an idle descent's modest thrust: 0 to about +4 kN (ratings.md section 2)
        assert -100.0 <= o.thrust_lbf <= 950.0, (alt, mach, o.thrust_lbf)
    held = at(fan, 0.0, 0.1, 0.0, on_ground=True, approach=True)   # after touchdown
    assert c.idle_n2_pct(held) > 65.0


def test_a_go_around_from_approach_idle_is_prompt(fan):
    """14 CFR 25.119: 95 % of the thrust change within 8 s of the slam from approach idle."""
    inp = at(fan, 1500.0, 0.25, 0.0, on_ground=False, approach=True)
    rows, final = run(fan, inp, TAKEOFF, 10.0)
    assert t95(rows, fan.initial_state(inp)[1].thrust_lbf, final.thrust_lbf) <= 8.0


# ---------------------------------------------------------------------------- steps
STEPS = [(alt, mach, a, b) for alt, mach in CONDITIONS
         for a, b in ((0.0, CLIMB), (0.0, TAKEOFF), (CLIMB, 0.0), (TAKEOFF, 0.0))]


@pytest.mark.parametrize("alt,mach,a,b", STEPS)
def test_lever_steps_are_clean(fan, alt, mach, a, b):
    """N2 beyond its new steady value by at most 2 points, EGT above it by at most 40 C, N1
    within 0.5 points of its final value from 5 s after it first gets there."""
    inp0 = at(fan, alt, mach, a)
    rows, final = run(fan, inp0, b, 20.0)
    n2 = [o.n2_pct for _, o in rows]
    egt = [degR_to_degC(o.t45_degR) for _, o in rows]
    egt_f = degR_to_degC(final.t45_degR)
    if b > a:
        assert max(n2) - final.n2_pct <= 2.0
        assert max(egt) - egt_f <= 40.0
    else:
        assert final.n2_pct - min(n2) <= 2.0
        k = egt.index(min(egt))                      # the rebound after the chop's dip
        assert max(egt[k:]) - egt_f <= 40.0
    assert settled(rows, final) <= 0.5


def test_a_slam_from_ground_idle_at_sea_level_is_near_33_73(fan):
    """33.73 is from flight idle (tests/test_turbofan.py: within 5 s); at sea level static
    ground idle is the same N2, 63 %, with weight on wheels (no boost from the air's flight
    idle table): within 5.5 s."""
    inp = at(fan, 0.0, 0.0, 0.0)
    rows, final = run(fan, inp, TAKEOFF, 8.0)
    assert t95(rows, fan.initial_state(inp)[1].thrust_lbf, final.thrust_lbf) <= 5.5


# ---------------------------------------------------------------------------- the N2 demand
@pytest.mark.parametrize("alt,mach,n1c", [(0.0, 0.3, 80.0), (35000.0, 0.8, 100.0)])
def test_the_operating_line_table_is_the_engine_s_own(fan, alt, mach, n1c):
    """control.toml's line (scripts/operating_line.py) against a steady state solved now."""
    import importlib.util
    from conftest import ROOT
    spec = importlib.util.spec_from_file_location("operating_line",
                                                  ROOT / "scripts" / "operating_line.py")
    ol = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ol)
    m = ol.line_model()
    inp = at(m, alt, mach, (n1c - ol.N1C_LO) / (ol.N1C_HI - ol.N1C_LO), on_ground=False)
    _, o = m.initial_state(inp)
    rt = math.sqrt(inp.flight.t2_degR / T_SL_DEGR)
    assert o.n1_pct / rt == pytest.approx(n1c, abs=0.05)
    table = fan.p.control.line_n2c_pct(n1c, mach)
    assert o.n2_pct / rt == pytest.approx(table, abs=0.3)


def test_a_deteriorated_engine_still_holds_its_n1(fan):
    """The line is the new engine's; the trim makes up the difference: a worn HPC (efficiency
    3 % down, flow 3 % down) settles on the lever's N1 after a step, with more N2."""
    inp0 = at(fan, 10000.0, 0.45, 0.3, on_ground=False)._replace(
        health=Health(hpc_eff=0.97, hpc_flow=0.97))
    rows, final = run(fan, inp0, CLIMB, 25.0)
    demand = fan.p.control.n1_demand_rpm(with_lever(inp0, CLIMB), inp0.flight.t2_degR,
                                         fan.p.n1_design_rpm)
    assert final.n1_rpm == pytest.approx(demand, rel=1e-6)
    assert rows[-1][1].n1_rpm == pytest.approx(demand, rel=2e-3)
