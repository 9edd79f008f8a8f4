"""Thrust reverser (plugin/systems/reverser.py, engines/cf6-class/reverser.toml): transit times,
the amber/green indications, the interlocks, the pneumatic supply, step-size independence, and the
reverse force of the real cf6-class engine against issue 13's band (15-50 % of rated take-off
thrust at 100-130 kt)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from plugin.config import ConfigError
from plugin.systems import reverser as rv

ENGINES = Path(__file__).resolve().parent.parent / "engines"
RATED_TO_LBF = 57_900.0            # CF6-80C2B1F rated take-off thrust (OM-425)
IDLE_SUPPLY_PSID = 24.3            # cf6-class ground idle P3 39 psia less ambient
MAX_REV_SUPPLY_PSID = 300.0        # P3 at maximum reverse (~312 psia) less ambient
FT_S_PER_KT = 1.6878098571


@pytest.fixture(scope="module")
def p():
    return rv.load_reverser(ENGINES / "cf6-class")


def inputs(cmd=1.0, ground=True, idle=True, supply=IDLE_SUPPLY_PSID, kt=100.0):
    return rv.ReverserInputs(cmd, ground, idle, supply, kt * FT_S_PER_KT)


def run(p, inp, t_end_s, dt_s, s=None):
    """Step with inp (a ReverserInputs, or a function of time giving one); the trace of
    (t, outputs) after each step, and the final state."""
    s = rv.initial_state(p) if s is None else s
    trace = []
    n = round(t_end_s / dt_s)
    for k in range(n):
        t = k * dt_s
        s, o = rv.step(p, s, inp(t) if callable(inp) else inp, dt_s)
        trace.append((t + dt_s, o))
    return trace, s


def first(trace, cond):
    return next((t for t, o in trace if cond(o)), None)


def deploy_then_stow(p, dt_s, supply_stow=IDLE_SUPPLY_PSID, t_cmd0=4.0):
    """Deploy (cmd 1) at t=0, stow (cmd 0) at t_cmd0: (deploy time to green, stow time to
    locked, trace)."""
    seq = lambda t: inputs(1.0) if t < t_cmd0 - 1e-9 else inputs(0.0, supply=supply_stow)
    trace, _ = run(p, seq, t_cmd0 + 4.0, dt_s)
    t_dep = first(trace, lambda o: o.deployed)
    t_lock = first([(t, o) for t, o in trace if t > t_cmd0 + 1e-9], lambda o: o.locked)
    return t_dep, t_lock - t_cmd0, trace


# ------------------------------------------------------------------ data
def test_gexx_has_no_reverser():
    assert rv.load_reverser(ENGINES / "gexx") is None


def test_params_the_integrator_uses(p):
    # the engine lever the EEC runs in reverse: idle = forward idle, max below take-off (1.0)
    assert p.reverse_idle_lever == 0.0
    assert p.reverse_idle_lever < p.max_reverse_lever < 1.0


# ------------------------------------------------------------------ timing and indications
def test_deploy_and_stow_each_take_1p5_to_2p5_s(p):
    t_dep, t_stow, _ = deploy_then_stow(p, 1 / 120)
    assert 1.5 <= t_dep <= 2.5
    assert 1.5 <= t_stow <= 2.5


def test_stow_from_maximum_reverse_is_also_in_band(p):
    # the bleed is much higher at maximum reverse: the regulator keeps the travel in band
    _, t_stow, _ = deploy_then_stow(p, 1 / 120, supply_stow=MAX_REV_SUPPLY_PSID)
    assert 1.5 <= t_stow <= 2.5


def test_amber_in_transit_green_when_deployed(p):
    _, _, trace = deploy_then_stow(p, 1 / 120)
    for _, o in trace:
        assert not (o.in_transit and o.deployed)
        assert o.in_transit == (not o.locked and not o.deployed)
        assert o.deployed == (o.position_norm > 0.95)
    # locks release first (locked, still at 0), then amber through the travel, then green
    assert trace[0][1].locked and trace[0][1].position_norm == 0.0
    t_amber = first(trace, lambda o: o.in_transit)
    t_green = first(trace, lambda o: o.deployed)
    assert 0.2 <= t_amber <= 0.3                       # the unlock time
    assert all(o.in_transit for t, o in trace if t_amber <= t < t_green)
    # on the way back: green off at 0.95, then amber until stowed and locked
    back = [(t, o) for t, o in trace if t > 4.0]
    assert not back[0][1].locked
    t_off = first(back, lambda o: not o.deployed)
    assert t_off - 4.0 < 0.1
    t_locked = first(back, lambda o: o.locked)
    assert all(o.in_transit for t, o in back if t_off <= t < t_locked)
    assert back[-1][1].locked and back[-1][1].position_norm == 0.0


# ------------------------------------------------------------------ interlocks
def test_will_not_deploy_in_the_air(p):
    trace, s = run(p, inputs(1.0, ground=False), 5.0, 1 / 120)
    assert all(o.locked and o.position_norm == 0.0 and not o.reverse_mode
               and not o.forward_idle_hold and o.reverse_power_norm == 0.0 for _, o in trace)


def test_will_not_deploy_with_the_forward_lever_off_idle(p):
    trace, _ = run(p, inputs(1.0, idle=False), 5.0, 1 / 120)
    assert all(o.locked and o.position_norm == 0.0 for _, o in trace)


def test_deployed_reverser_stows_when_airborne(p):
    # autostow-like: in the air the deploy command is refused; reverse power goes to idle at once
    _, s = run(p, inputs(1.0), 3.0, 1 / 120)
    assert s.position_norm == 1.0
    trace, _ = run(p, inputs(1.0, ground=False), 4.0, 1 / 120, s)
    assert all(o.reverse_power_norm == 0.0 for _, o in trace)
    t_lock = first(trace, lambda o: o.locked)
    assert t_lock is not None and 1.5 <= t_lock <= 2.5


def test_reverse_power_held_at_idle_until_nearly_deployed(p):
    trace, _ = run(p, inputs(1.0), 3.0, 1 / 120)
    for _, o in trace:
        if o.position_norm < 0.9:
            assert o.reverse_power_norm == 0.0
        else:
            assert o.reverse_power_norm == 1.0
        assert o.reverse_mode == (not o.locked)       # the EEC runs reverse once unlocked
    assert trace[-1][1].reverse_power_norm == 1.0
    # once deployed the command sets the power: 0.3 of the way from reverse idle to maximum
    s = rv.ReverserState(1.0, False, 0.0)
    assert rv.step(p, s, inputs(0.3), 1 / 120)[1].reverse_power_norm == pytest.approx(0.3)


def test_forward_idle_held_until_stowed_and_locked(p):
    _, _, trace = deploy_then_stow(p, 1 / 120)
    unlocked = [o for _, o in trace if not o.locked]
    assert unlocked and all(o.forward_idle_hold for o in unlocked)
    assert all(not o.forward_idle_hold for _, o in trace if o.locked)
    # cmd 0 at once: no reverse power while stowing, forward still held until locked
    back = [o for t, o in trace if t > 4.0 and not o.locked]
    assert back and all(o.reverse_power_norm == 0.0 and o.forward_idle_hold for o in back)


# ------------------------------------------------------------------ pneumatic actuator
def test_no_actuator_supply_no_motion(p):
    for supply in (0.0, p.stall_supply_psid):
        trace, _ = run(p, inputs(1.0, supply=supply), 5.0, 1 / 120)
        assert all(o.locked and o.position_norm == 0.0 for _, o in trace)
    # supply lost in mid travel: the sleeve stops where it is (amber stays on)
    _, s = run(p, inputs(1.0), 1.0, 1 / 120)
    assert 0.2 < s.position_norm < 0.9
    trace, s2 = run(p, inputs(1.0, supply=0.0), 3.0, 1 / 120, s)
    assert s2.position_norm == s.position_norm and trace[-1][1].in_transit


def test_travel_speed_follows_the_supply(p):
    def t_deploy(supply):
        trace, _ = run(p, inputs(1.0, supply=supply), 10.0, 1 / 120)
        return first(trace, lambda o: o.deployed)
    weak, normal = t_deploy(17.0), t_deploy(IDLE_SUPPLY_PSID)
    assert weak > 1.5 * normal                          # (17-10)/(24.3-10) of the speed


@pytest.mark.parametrize("dt_s", [1 / 30, 0.25])
def test_timing_independent_of_step_size(p, dt_s):
    ref_dep, ref_stow, _ = deploy_then_stow(p, 1 / 120)
    dep, stow, trace = deploy_then_stow(p, dt_s)
    assert abs(dep - ref_dep) <= 2 * dt_s
    assert abs(stow - ref_stow) <= 2 * dt_s
    # the position itself at the same times agrees to the travel of a fine frame
    _, fine = run(p, inputs(1.0), 1.0, 1 / 120)
    _, coarse = run(p, inputs(1.0), 1.0, dt_s)
    assert coarse.position_norm == pytest.approx(fine.position_norm, abs=0.01)


# ------------------------------------------------------------------ thrust
def test_stowed_gives_exactly_the_clear_nozzle_thrust(p):
    _, o = rv.step(p, rv.initial_state(p), inputs(0.0), 1 / 120)
    assert o.bypass_area_factor == 1.0 and o.effectiveness == 0.0
    for core, byp, w, v0 in ((329.0, 2159.0, 323.0, 0.0), (5965.1, 28789.3, 1306.0, 219.4)):
        assert rv.net_thrust_lbf(p, o, core, byp, w, v0) == core + byp


def test_exit_area_in_transit_and_deployed(p):
    # the cascades open before the blocker doors close: the fan's exit grows in transit
    mid = rv.exit_area_factor(p, 0.5)
    assert mid > max(1.0, p.deployed_area_factor)
    assert rv.exit_area_factor(p, 1.0) == pytest.approx(p.deployed_area_factor)
    assert rv.cascade_flow_fraction(p, 1.0, rv.exit_area_factor(p, 1.0)) == pytest.approx(1.0)
    assert 0.0 < rv.cascade_flow_fraction(p, 0.5, mid) < 1.0


def test_effectiveness_falls_at_low_speed(p):
    at = lambda kt: rv.effectiveness(p, kt * FT_S_PER_KT)
    assert at(0.0) < at(30.0) < at(60.0)
    assert at(61.0) == pytest.approx(at(130.0))        # full effect from ~60 kt up
    assert 0.5 < at(130.0) < 0.71                      # cos 45-50 deg less a cascade loss


@pytest.fixture(scope="module")
def engine():
    from plugin.engines import load_engine
    return load_engine("cf6-class")


def reverse_force_lbf(p, engine, lever, kt):
    """The real cf6-class engine at sea level with the sleeve deployed (the cascades' exit
    area), settled ~3 s, and the reverser's net thrust."""
    from plugin.atmosphere import engine_face
    from plugin.interfaces import Health, engine_inputs
    v0 = {100.0: 168.8, 130.0: 219.4}.get(kt, kt * FT_S_PER_KT)
    mach = v0 / 1116.4
    p2, t2 = engine_face(14.696, 518.67, mach, engine.p.inlet_recovery)
    inp = engine_inputs(lever, p2, t2, 14.696, v0, mach,
                        health=Health(bypass_nozzle_area=p.deployed_area_factor))
    s, d = engine.initial_state(inp, running=True)
    for _ in range(360):
        s, d = engine.step(s, inp, 1 / 120)
    _, o = rv.step(p, rv.ReverserState(1.0, False, 0.0), inputs(1.0, kt=v0 / FT_S_PER_KT),
                   1 / 120)
    assert o.deployed and o.bypass_area_factor == pytest.approx(p.deployed_area_factor)
    w_byp = d.w2_lbm_s * d.bpr / (1.0 + d.bpr)
    return rv.net_thrust_lbf(p, o, d.thrust_core_lbf, d.thrust_bypass_lbf, w_byp, v0), d


@pytest.mark.parametrize("kt", [100.0, 120.0, 130.0])
def test_max_reverse_force_is_15_to_50_pct_of_rated(p, engine, kt):
    f, d = reverse_force_lbf(p, engine, p.max_reverse_lever, kt)
    assert -0.50 * RATED_TO_LBF <= f <= -0.15 * RATED_TO_LBF
    assert d.n1_pct < 95.0                              # the EEC's reverse limit below take-off


def test_reverse_idle_is_weaker_than_maximum_reverse(p, engine):
    # "Idle reverse is not as good as max reverse" (FAA Takeoff Safety Training Aid, Fig. 20),
    # yet still retarding: the fan stream's ram drag and a little reversed flow
    f_idle, _ = reverse_force_lbf(p, engine, p.reverse_idle_lever, 120.0)
    f_max, _ = reverse_force_lbf(p, engine, p.max_reverse_lever, 120.0)
    assert f_max < f_idle < 0.0


# ------------------------------------------------------------------ bad data
def _write(tmp_path, edit):
    text = (ENGINES / "cf6-class" / "reverser.toml").read_text()
    (tmp_path / "reverser.toml").write_text(edit(text))
    return tmp_path


@pytest.mark.parametrize("key, bad", [
    ("travel_time_at_ref_s", "-1.0"),
    ("deployed_area_factor", "7.0"),
    ("efflux_angle_deg", "\"fifty\""),
    ("max_reverse_lever", "1.5"),
])
def test_bad_value_names_the_key(tmp_path, key, bad):
    folder = _write(tmp_path, lambda t: re.sub(rf"(?m)^{key}\s*=\s*[^#\n]*", f"{key} = {bad} ",
                                               t, count=1))
    with pytest.raises(ConfigError, match=key):
        rv.load_reverser(folder)


def test_missing_unknown_and_inconsistent_keys(tmp_path):
    folder = _write(tmp_path, lambda t: re.sub(r"(?m)^unlock_time_s.*$", "", t))
    with pytest.raises(ConfigError, match="unlock_time_s"):
        rv.load_reverser(folder)
    folder = _write(tmp_path, lambda t: t.replace("[locks]", "[locks]\nunlock_tme_s = 0.2"))
    with pytest.raises(ConfigError, match="unlock_tme_s"):
        rv.load_reverser(folder)
    folder = _write(tmp_path, lambda t: re.sub(r"(?m)^max_reverse_lever\s*=\s*[0-9.]+",
                                               "max_reverse_lever = 0.0", t).replace(
        "reverse_idle_lever = 0.0", "reverse_idle_lever = 0.2"))
    with pytest.raises(ConfigError, match="max_reverse_lever"):
        rv.load_reverser(folder)
