"""Malfunctions at the engine models (interfaces.Faults, issue 14): each fault acts on the physics
of the aerothermo engines through every regime (plugin/cycle/fullrange.py, phases.py,
turbofan.py, turbojet.py, subidle.py, control/fadec.py) and the symptoms follow. Engine level, no
JSBSim: the full-range models stepped at 0.05 s.

Magnitudes (what the catalogue's severity 1 gives, engines/cf6-class/malfunctions.toml): shaft
drags at about the turbine's own take-off torque (cf6-class HPT 39,500 lbf ft, LPT 95,900 lbf ft;
GEXX 2,450 lbf ft), start schedules x2 (hot) and x0.6 (hung)."""

from __future__ import annotations

import math
import tomllib

import pytest

from conftest import ROOT
from plugin.atmosphere import flight_condition
from plugin.cycle.phases import LOW
from plugin.engines import load_engine
from plugin.interfaces import NO_FAULTS, Faults, Sensed, engine_inputs, with_command

DT = 0.05
CRUISE = (35000.0, 0.80, 0.95)          # FL350 M0.80, cruise throttle: about 8,800 lbf
HP_SEIZE_LBF_FT = 40000.0               # cf6-class: the HPT's take-off torque
LP_SEIZE_LBF_FT = 96000.0               # cf6-class: the LPT's take-off torque
GEXX_SEIZE_LBF_FT = 2500.0              # GEXX: its turbine's take-off torque


@pytest.fixture(scope="module")
def fan():
    return load_engine("cf6-class")


@pytest.fixture(scope="module")
def jet():
    return load_engine("gexx")


def at(eng, alt, mach, throttle, **kw):
    fc = flight_condition(alt, mach, 0.0, eng.p.inlet_recovery)
    return engine_inputs(eng.lever_from_throttle(throttle), fc.p2_psia, fc.t2_degR,
                         fc.pamb_psia, fc.v0_ft_s, fc.mach, **kw)


@pytest.fixture(scope="module")
def cruise(fan):
    inp = at(fan, *CRUISE)
    s, o = fan.initial_state(inp)
    return inp, s, o


def run(eng, s, inp, t_s, dt=DT):
    """Steps over t_s; the outputs of every step."""
    outs = []
    for _ in range(int(round(t_s / dt))):
        s, o = eng.step(s, inp, dt)
        outs.append(o)
    return s, outs


def finite(o) -> bool:
    return all(math.isfinite(v) for v in (o.n1_pct, o.n2_pct, o.thrust_lbf, o.fuel_flow_pph,
                                          o.egt_degR, o.p3_psia))


def ground_start(eng, faults, t_s, fuel_at_s=10.0):
    """Starter and ignition on at rest, fuel on at fuel_at_s (sea level, standard day)."""
    base = at(eng, 0.0, 0.0, 0.0, cutoff=True)
    s, _ = eng.initial_state(base, running=False)
    crank = with_command(base, starter=True, ignition=True)._replace(faults=faults)
    s, a = run(eng, s, crank, fuel_at_s)
    s, b = run(eng, s, with_command(crank, cutoff=False), t_s - fuel_at_s)
    return a + b


# ------------------------------------------------------------------------------ neutral
def test_a_neutral_faults_record_changes_nothing(fan, cruise):
    """The faulted code paths with neutral values (a Faults() that is not NO_FAULTS) give the
    neutral path's outputs exactly, running and through a start."""
    inp, s, _ = cruise
    assert Faults() is not NO_FAULTS
    _, a = run(fan, s, inp, 1.0)
    _, b = run(fan, s, inp._replace(faults=Faults()), 1.0)
    assert a == b
    assert ground_start(fan, NO_FAULTS, 14.0) == ground_start(fan, Faults(), 14.0)


# ------------------------------------------------------------------------------ fuel
def test_a_capped_pump_limits_fuel_and_thrust(fan, cruise):
    """fuel_max_pph below the fuel the EEC commands: the engine gets the cap, thrust falls with
    it, the EEC (which cannot see it) keeps asking more, the flame holds."""
    inp, s, o0 = cruise
    cap = 0.8 * o0.fuel_flow_pph
    s, outs = run(fan, s, inp._replace(faults=Faults(fuel_max_pph=cap)), 10.0)
    o = outs[-1]
    assert o.fuel_flow_pph == pytest.approx(cap, rel=1e-9)
    assert o.thrust_lbf < 0.9 * o0.thrust_lbf
    assert all(q.lit and q.phase == "run" for q in outs)
    assert s.full.ctrl_ru * s.full.p3_psia > 1.05 * cap         # the EEC's own command


def test_a_rollback_loses_fuel_and_thrust_without_flameout(fan, cruise):
    """The metering valve delivers half the command: fuel and thrust fall though the EEC
    integrates up against it (to its acceleration schedule), the engine stays lit."""
    inp, s, o0 = cruise
    s, outs = run(fan, s, inp._replace(faults=Faults(fuel_scale=0.5)), 10.0)
    o = outs[-1]
    assert o.fuel_flow_pph < 0.8 * o0.fuel_flow_pph
    assert o.thrust_lbf < 0.7 * o0.thrust_lbf
    assert all(q.lit for q in outs)
    assert s.full.wf_pph == pytest.approx(0.5 * s.full.ctrl_ru * s.full.p3_psia, rel=0.02)


# ------------------------------------------------------------------------------ flame
def test_a_blowout_in_cruise_windmills_within_15_s_with_fuel_flowing(fan, cruise):
    inp, s, _ = cruise
    s, outs = run(fan, s, inp._replace(faults=Faults(blowout=True)), 15.0)
    assert not outs[-1].lit and outs[-1].phase == "windmill"
    assert outs[-1].fuel_flow_pph > 0.0             # the fuel lever at RUN: still metered
    assert outs[-1].thrust_lbf < 0.0
    # with ignition on the burner still cannot hold a flame while the fault lasts
    s, outs = run(fan, s, with_command(inp, ignition=True)._replace(
        faults=Faults(blowout=True)), 5.0)
    assert not any(o.lit for o in outs)


@pytest.mark.slow
def test_a_relight_succeeds_once_the_blowout_clears(fan):
    """FL200 M0.75, inside the relight envelope: flamed out, the blowout cleared, ignition on:
    back to run."""
    inp = at(fan, 20000.0, 0.75, 0.6)
    s, _ = fan.initial_state(inp)
    s, outs = run(fan, s, inp._replace(faults=Faults(blowout=True)), 15.0)
    assert outs[-1].phase == "windmill"
    s, outs = run(fan, s, with_command(inp, ignition=True), 90.0)
    assert outs[-1].phase == "run" and outs[-1].lit


def test_failed_igniters_give_no_light_off(fan):
    """Fuel on with the ignition switch on and no spark: phase lightoff, no EGT rise within 20 s
    of fuel on."""
    outs = ground_start(fan, Faults(igniters_failed=True), 30.0)
    after = outs[int(10.0 / DT):]
    egt0 = after[0].egt_degR
    assert all(not o.lit and o.phase == "lightoff" and o.fuel_flow_pph > 0.0 for o in after[5:])
    assert max(o.egt_degR for o in after) - egt0 < 20.0


def test_failed_igniters_leave_a_lit_engine_lit(fan, cruise):
    inp, s, _ = cruise
    _, outs = run(fan, s, inp._replace(faults=Faults(igniters_failed=True)), 1.0)
    assert all(o.lit and o.phase == "run" for o in outs)


# ------------------------------------------------------------------------------ starts
@pytest.mark.parametrize("name,scale", [("cf6-class", 2.0), ("gexx", 1.5)])
def test_a_rich_start_schedule_is_a_hot_start(name, scale):
    """cf6-class x2: peak EGT about 900 C (limit 750 C, nominal start 384 C); GEXX x1.5: about
    885 C (limit 650 C, nominal 562 C)."""
    eng = load_engine(name)
    outs = ground_start(eng, Faults(start_fuel_scale=scale), 30.0)
    assert max(o.egt_degR for o in outs) > eng.data.start_egt_limit_degR
    assert all(finite(o) for o in outs)


@pytest.mark.parametrize("name", ["cf6-class", "gexx"])
def test_a_lean_start_schedule_is_a_hung_start(name):
    """The hung-start malfunction's scale (engines/<name>/malfunctions.toml: cf6-class x0.35,
    GEXX x0.6): the light-off (at the nominal light-off fuel) happens, then N2 stagnates below
    50 % with the starter engaged (cf6-class about 31 %, GEXX about 27.5 %)."""
    eng = load_engine(name)
    scale = tomllib.loads((ROOT / "engines" / name / "malfunctions.toml").read_text())[
        "hung-start"]["start_fuel_scale"]
    outs = ground_start(eng, Faults(start_fuel_scale=scale), 90.0)
    i_lit = next(i for i, o in enumerate(outs) if o.lit)
    after = outs[i_lit:]
    assert len(after) * DT >= 75.0
    assert all(o.lit and o.phase == "start" and o.n2_pct < 50.0 for o in after)
    late = after[-int(30.0 / DT):]                   # the last 30 s
    assert max(o.n2_pct for o in late) - min(o.n2_pct for o in late) < 1.5
    assert all(o.starter_engaged for o in late)


# ------------------------------------------------------------------------------ seizures
@pytest.mark.parametrize("shaft", ["hp", "lp"])
def test_a_seizure_in_cruise_stops_the_spool(fan, cruise, shaft):
    """Friction torque of the turbine's own take-off torque: the spool stops within 20 s
    though the EEC adds fuel, thrust goes to drag, nothing is NaN or negative, and the stopped
    spool stays locked (the other one windmills)."""
    inp, s, _ = cruise
    fa = Faults(hp_drag_lbf_ft=HP_SEIZE_LBF_FT) if shaft == "hp" else \
        Faults(lp_drag_lbf_ft=LP_SEIZE_LBF_FT)
    s, outs = run(fan, s, inp._replace(faults=fa), 20.0)
    speed = (lambda o: o.n2_pct) if shaft == "hp" else (lambda o: o.n1_pct)
    assert speed(outs[-1]) < 5.0
    assert outs[-1].thrust_lbf <= 0.0
    assert all(finite(o) and o.n1_pct >= 0.0 and o.n2_pct >= 0.0 for o in outs)
    assert s.regime == LOW                           # handed down to the low-speed regime
    s, outs = run(fan, s, inp._replace(faults=fa), 5.0)
    assert all(speed(o) < 1.0 and finite(o) for o in outs)


def test_a_seizure_stops_the_gexx_spool(jet):
    inp = at(jet, 35000.0, 0.8, 0.95)
    s, _ = jet.initial_state(inp)
    _, outs = run(jet, s, inp._replace(faults=Faults(hp_drag_lbf_ft=GEXX_SEIZE_LBF_FT)), 10.0)
    assert outs[-1].n2_pct < 5.0 and outs[-1].thrust_lbf <= 0.0
    assert all(finite(o) and o.n2_pct >= 0.0 for o in outs)


def test_a_light_drag_is_fought_by_the_eec(fan, cruise):
    """A tenth of the LP seizure's torque: the spool keeps turning, the EEC spends fuel and
    temperature on it."""
    inp, s, o0 = cruise
    _, outs = run(fan, s, inp._replace(faults=Faults(lp_drag_lbf_ft=0.05 * LP_SEIZE_LBF_FT)),
                  5.0)
    o = outs[-1]
    assert o.phase == "run" and o.n1_pct > 0.9 * o0.n1_pct
    assert o.fuel_flow_pph > 1.05 * o0.fuel_flow_pph and o.egt_degR > o0.egt_degR + 20.0


# ------------------------------------------------------------------------------ EEC
def test_alternate_mode_in_cruise_holds_thrust_within_10_pct(fan, cruise):
    """The N1 signal lost in cruise: the EEC governs N2 on the operating line; thrust stays
    within 10 % (it moves by well under 1 %)."""
    inp, s, o0 = cruise
    _, outs = run(fan, s, inp._replace(faults=Faults(n1_control_lost=True)), 10.0)
    assert abs(outs[-1].thrust_lbf / o0.thrust_lbf - 1.0) < 0.10
    assert all(o.phase == "run" for o in outs)


def test_alternate_mode_does_not_govern_on_n1(fan, cruise):
    """An N1 reading 10 % low: in normal mode the EEC speeds the fan up to match it (its N2
    demand's trim; at FL350 the acceleration schedule's top, corrected N2 about 111 %, stops it
    near N1 105 %); in alternate mode the N2 governor holds the engine where it was."""
    inp, s, o0 = cruise
    low = Sensed(n1_pct=0.9 * o0.n1_pct)
    _, normal = run(fan, s, inp._replace(sensed=low), 5.0)
    _, alt = run(fan, s, inp._replace(sensed=low, faults=Faults(n1_control_lost=True)), 5.0)
    assert normal[-1].n1_pct > 1.035 * o0.n1_pct
    assert abs(alt[-1].n1_pct / o0.n1_pct - 1.0) < 0.01


def test_gexx_ignores_the_n1_governor_fault(jet):
    """A single spool: CNTRL governs its one speed already (turbojet.py docstring)."""
    inp = at(jet, 0.0, 0.0, 0.5)
    s, _ = jet.initial_state(inp)
    _, a = run(jet, s, inp, 1.0)
    _, b = run(jet, s, inp._replace(faults=Faults(n1_control_lost=True)), 1.0)
    assert a == b
