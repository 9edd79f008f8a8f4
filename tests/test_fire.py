"""Nacelle fire, detection and extinguishing (issue 14; plugin/systems/fire.py, fire.toml): the
warning within 20 s of a fire's start, the dual-loop AND logic with single-loop operation, the
loop fault message against the false warning of both loops, one bottle for a severity-0.5 fire
and both for severity 1, the agent lost while fuel still feeds the fire, the zone cooling and the
warning clearing. Pure functions."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from plugin.config import ConfigError
from plugin.systems import fire as fi

ENGINES = Path(__file__).resolve().parent.parent / "engines"
DT = 0.05
COLD, STD, HOT = 390.0, 518.67, 690.0      # ventilating air: FL390 M0.85, SLS, M0.9 SL ISA+40


@pytest.fixture(scope="module", params=["cf6-class", "gexx"])
def p(request):
    return fi.load_fire(ENGINES / request.param)


def inputs(intensity=0.0, loops=0, handle=False, bottles=0, fuel=None, amb=STD):
    return fi.FireInputs(intensity, loops, handle, bottles, (not handle) if fuel is None else fuel,
                         amb)


def run(p, inp_of_t, t_end, s=None, t0=0.0, dt=DT):
    """The trace of (t, FireOutputs) and the last state, inputs inp_of_t(t)."""
    s = fi.initial_state(p) if s is None else s
    tr = []
    for i in range(1, round((t_end - t0) / dt) + 1):
        t = t0 + i * dt
        s, o = fi.step(p, s, inp_of_t(t), dt)
        tr.append((t, o))
    return tr, s


def first(tr, cond):
    return next((t for t, o in tr if cond(o)), None)


def test_missing_file_means_no_fire_system(tmp_path):
    assert fi.load_fire(tmp_path) is None


# ------------------------------------------------------------------ detection
@pytest.mark.parametrize("amb", [COLD, STD, HOT])
@pytest.mark.parametrize("intensity", [0.25, 0.5, 0.75, 1.0])
def test_warning_within_20_s_of_the_fire(p, amb, intensity):
    """Issue 14 acceptance (engine-fire): the fire alert within 20 s of insertion."""
    tr, _ = run(p, lambda t: inputs(intensity, amb=amb), 30.0)
    t_warn = first(tr, lambda o: o.warning)
    assert t_warn is not None and t_warn <= 20.0
    assert all(o.burning and not o.out and not o.loop_fault for _, o in tr)
    assert all(o.loop_a_alarm == o.loop_b_alarm == o.warning for _, o in tr)   # both loops


@pytest.mark.parametrize("amb", [COLD, STD, HOT, 700.0])
def test_no_fire_no_warning(p, amb):
    tr, s = run(p, lambda t: inputs(0.0, amb=amb), 60.0)
    assert not any(o.warning or o.loop_a_alarm or o.loop_b_alarm or o.burning for _, o in tr)
    assert s == fi.initial_state(p)


def test_hotter_fire_warns_sooner(p):
    times = [first(run(p, lambda t: inputs(i), 20.0)[0], lambda o: o.warning)
             for i in (0.25, 0.5, 1.0)]
    assert times[0] > times[1] > times[2]


def test_one_loop_faulted_gives_the_fault_message_and_single_loop_operation(p):
    tr, _ = run(p, lambda t: inputs(0.0, loops=1), 10.0)
    assert all(o.loop_fault and not o.warning for _, o in tr)        # FIRE LOOP FAULT only
    tr, _ = run(p, lambda t: inputs(0.5, loops=1), 20.0)
    o = tr[-1][1]
    assert o.warning and o.loop_fault and o.loop_b_alarm and not o.loop_a_alarm
    assert first(tr, lambda o: o.warning) == first(run(p, lambda t: inputs(0.5), 20.0)[0],
                                                   lambda o: o.warning)


def test_both_loops_failed_give_a_false_warning(p):
    tr, s = run(p, lambda t: inputs(0.0, loops=2), 10.0)
    assert all(o.warning and not o.loop_fault and not o.burning for _, o in tr)
    assert tr[0][1].warning                                          # at once: no fire to heat
    assert tr[-1][1].zone_temp_degR == STD and s == fi.initial_state(p)
    # and it stays when the crew fights the fire that is not there
    tr, _ = run(p, lambda t: inputs(0.0, loops=2, handle=True, bottles=2), 60.0)
    assert tr[-1][1].warning


# ------------------------------------------------------------------ extinguishing
def fight(p, intensity, bottle_times, handle_at=10.0, t_end=80.0, amb=STD, fuel_after=False):
    """A fire from t = 0; the handle pulled at handle_at (fuel off unless fuel_after); a bottle
    discharged at each of bottle_times."""
    def inp(t):
        pulled = t >= handle_at
        n = sum(1 for tb in bottle_times if t >= tb)
        return inputs(intensity, handle=pulled, bottles=n,
                      fuel=(not pulled) or fuel_after, amb=amb)
    return run(p, inp, t_end)


@pytest.mark.parametrize("amb", [COLD, STD, HOT])
def test_severity_half_goes_out_with_one_bottle_within_30_s(p, amb):
    """Issue 14 acceptance: handle pulled, one bottle, a severity-0.5 fire out within 30 s."""
    tr, s = fight(p, 0.5, [12.0], amb=amb)
    t_out = first(tr, lambda o: o.out)
    t_clear = first([(t, o) for t, o in tr if t > 12.0], lambda o: not o.warning)
    assert t_out is not None and t_out <= 12.0 + 2.0                 # the agent's discharge
    assert t_clear is not None and t_clear <= 12.0 + 30.0
    assert not tr[-1][1].burning and tr[-1][1].out
    assert not any(o.warning for t, o in tr if t > t_clear)


@pytest.mark.parametrize("intensity", [0.75, 1.0])
def test_severe_fire_needs_both_bottles(p, intensity):
    tr, _ = fight(p, intensity, [12.0], t_end=120.0)
    assert all(o.burning and not o.out for t, o in tr if t > 1.0)    # one is not enough
    assert tr[-1][1].warning
    tr, _ = fight(p, intensity, [12.0, 42.0], t_end=120.0)          # the second 30 s later
    t_out = first(tr, lambda o: o.out)
    assert 42.0 < t_out <= 44.0
    t_clear = first([(t, o) for t, o in tr if t > 42.0], lambda o: not o.warning)
    assert t_clear is not None and t_clear <= 42.0 + 30.0


def test_both_bottles_at_once_put_out_the_worst_fire(p):
    tr, _ = fight(p, 1.0, [12.0, 12.0], t_end=60.0)
    assert first(tr, lambda o: o.out) <= 12.0 + 2.0 * p.discharge_s + DT


def test_agent_is_lost_while_fuel_still_feeds_the_fire(p):
    """A bottle fired before the handle is pulled does nothing: the fire relights on the fuel
    (the agent is spent); after the pull the second bottle still puts a 0.5 fire out."""
    tr, _ = fight(p, 0.5, [5.0], handle_at=30.0, t_end=60.0)
    assert all(o.burning and o.warning for t, o in tr if t > 20.0)
    tr, _ = fight(p, 0.5, [5.0, 35.0], handle_at=30.0, t_end=80.0)
    assert 35.0 < first(tr, lambda o: o.out) <= 37.0
    # the handle pulled but the fuel reaching the nacelle anyway (a leak upstream of the valve)
    tr, _ = fight(p, 0.5, [12.0, 40.0], fuel_after=True, t_end=80.0)
    assert all(o.burning for t, o in tr if t > 1.0)


def test_a_fire_not_put_out_keeps_burning(p):
    tr, s = run(p, lambda t: inputs(0.5), 600.0, dt=1.0)
    assert all(o.burning and o.warning for _, o in tr[20:])
    target = STD + 0.5 * (p.flame_degR - STD)
    assert tr[-1][1].zone_temp_degR == pytest.approx(target, rel=1e-6)


def test_bottles_fired_before_the_fire_are_spent(p):
    def inp(t):
        return inputs(0.0 if t < 10.0 else 0.5, handle=True, bottles=1, fuel=False)
    tr, _ = run(p, inp, 40.0)
    assert all(o.burning for t, o in tr if t > 10.0)


def test_out_stays_out_until_the_malfunction_clears_then_resets(p):
    tr, s = fight(p, 0.5, [12.0], t_end=120.0)
    assert all(o.out and not o.burning for t, o in tr if t > 14.0)
    # the handle pushed back in, fuel on again: still out (the malfunction lasts)
    tr, s = run(p, lambda t: inputs(0.5, bottles=1), 180.0, s=s, t0=120.0)
    assert all(o.out and not o.burning and not o.warning for _, o in tr)
    # cleared (intensity 0): everything resets; the zone is at rest again
    tr, s = run(p, lambda t: inputs(0.0, bottles=1), 190.0, s=s, t0=180.0)
    assert not tr[-1][1].out and s.zone_rise_degR == 0.0 and not s.burning
    # a new fire burns again and the bottle already fired does not count
    tr, s = run(p, lambda t: inputs(0.5, handle=True, bottles=1), 230.0, s=s, t0=190.0)
    assert tr[-1][1].burning and tr[-1][1].warning


def test_zone_cools_and_returns_to_rest(p):
    tr, s = fight(p, 1.0, [12.0, 13.0], t_end=400.0)
    zones = [o.zone_temp_degR for t, o in tr if t > 14.0]
    assert all(b <= a for a, b in zip(zones, zones[1:]))             # cooling only
    assert s.zone_rise_degR == 0.0 and tr[-1][1].zone_temp_degR == STD


def test_step_size_barely_matters(p):
    def t_warn(dt):
        tr, _ = run(p, lambda t: inputs(0.25), 20.0, dt=dt)
        return first(tr, lambda o: o.warning)
    assert t_warn(0.01) == pytest.approx(t_warn(0.25), abs=0.25)


def test_robust_inputs(p):
    for inp in (inputs(float("nan")), inputs(-1.0), inputs(5.0, loops=7), inputs(1.0, loops=-3),
                inputs(1.0, bottles=-1)):
        tr, _ = run(p, lambda t: inp, 5.0)
        assert all(o.zone_temp_degR == o.zone_temp_degR for _, o in tr)   # no NaN


# ------------------------------------------------------------------ data
def _copy(tmp_path, edit):
    text = (ENGINES / "cf6-class" / "fire.toml").read_text()
    (tmp_path / "fire.toml").write_text(edit(text))
    return tmp_path


@pytest.mark.parametrize("key, bad", [("heat_tau_s", "0.0"), ("alarm_degR", "\"hot\""),
                                      ("bottles_for_full", "-2.0")])
def test_bad_value_names_the_key(tmp_path, key, bad):
    folder = _copy(tmp_path, lambda t: re.sub(rf"(?m)^{key}\s*=\s*[^#\n]*", f"{key} = {bad} ",
                                              t, count=1))
    with pytest.raises(ConfigError, match=key):
        fi.load_fire(folder)


def test_missing_unknown_and_inconsistent_keys(tmp_path):
    with pytest.raises(ConfigError, match="discharge_s"):
        fi.load_fire(_copy(tmp_path, lambda t: re.sub(r"(?m)^discharge_s.*$", "", t)))
    with pytest.raises(ConfigError, match="alarm_degF"):
        fi.load_fire(_copy(tmp_path, lambda t: t.replace("[loops]", "[loops]\nalarm_degF = 350")))
    with pytest.raises(ConfigError, match="flame_degR"):
        fi.load_fire(_copy(tmp_path, lambda t: re.sub(r"(?m)^flame_degR\s*=\s*[0-9.]+",
                                                      "flame_degR = 700.0", t)))
