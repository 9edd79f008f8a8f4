"""Reverser malfunctions (issue 14; plugin/systems/reverser.py, reverser.toml [uncommanded]):
fails to deploy (locked on command), fails to stow (stays out, reverse idle), uncommanded unlock
(in flight the sleeve moves out under air loads against the autostow, the engine held at idle,
reversed thrust from the real cf6-class engine), and clearing: the autostow stows and locks."""

from __future__ import annotations

from pathlib import Path

import pytest

from plugin.systems import reverser as rv

ENGINES = Path(__file__).resolve().parent.parent / "engines"
IDLE_SUPPLY_PSID = 43.0            # cf6-class ground idle P3 58 psia less ambient
FLIGHT_SUPPLY_PSID = 30.0          # flight idle in cruise: P3 well above ambient
FT_S_PER_KT = 1.6878098571
DT = 1.0 / 120.0


@pytest.fixture(scope="module")
def p():
    return rv.load_reverser(ENGINES / "cf6-class")


def inputs(cmd=0.0, ground=True, idle=True, supply=IDLE_SUPPLY_PSID, kt=100.0, **faults):
    return rv.ReverserInputs(cmd, ground, idle, supply, kt * FT_S_PER_KT, **faults)


def run(p, inp, t_end_s, s=None, dt_s=DT):
    s = rv.initial_state(p) if s is None else s
    tr = []
    for k in range(round(t_end_s / dt_s)):
        s, o = rv.step(p, s, inp((k + 1) * dt_s) if callable(inp) else inp, dt_s)
        tr.append(((k + 1) * dt_s, o))
    return tr, s


def first(tr, cond):
    return next((t for t, o in tr if cond(o)), None)


def test_neutral_inputs_are_the_healthy_reverser(p):
    seq = lambda t: inputs(1.0 if t < 4.0 else 0.0)
    tr1, s1 = run(p, seq, 8.0)
    tr2, s2 = run(p, lambda t: seq(t)._replace(fails_deploy=False, fails_stow=False,
                                               unlock=False), 8.0)
    assert tr1 == tr2 and s1 == s2
    assert not any(o.autostow for _, o in tr1)          # a crew stow on the ground is no autostow


def test_fails_to_deploy_stays_locked_on_command(p):
    tr, s = run(p, inputs(1.0, fails_deploy=True), 5.0)
    assert all(o.locked and o.position_norm == 0.0 and not o.in_transit and not o.reverse_mode
               and not o.forward_idle_hold and o.reverse_power_norm == 0.0 for _, o in tr)
    assert s == rv.initial_state(p)
    # cleared with the command held: it deploys normally
    tr, _ = run(p, inputs(1.0), 3.0, s=s)
    assert tr[-1][1].deployed


def test_fails_to_stow_stays_out_at_reverse_idle(p):
    tr, s = run(p, inputs(1.0), 3.0)
    assert tr[-1][1].deployed
    tr, s = run(p, inputs(0.0, fails_stow=True), 10.0, s=s)
    o = tr[-1][1]
    assert o.position_norm == 1.0 and o.deployed and not o.locked
    assert o.reverse_mode and o.reverse_power_norm == 0.0 and o.forward_idle_hold  # idle hold
    # stopped part way: it stays there, unlocked, amber
    tr, s2 = run(p, lambda t: inputs(0.0, fails_stow=t > 0.5), 3.0, s=s)
    x = tr[-1][1].position_norm
    assert 0.2 < x < 0.9 and tr[-1][1].in_transit
    assert all(o.position_norm == x for t, o in tr if t > 0.6)
    # cleared: it stows and locks
    tr, s = run(p, inputs(0.0), 3.0, s=s)
    assert tr[-1][1].locked and s == rv.initial_state(p)


def test_uncommanded_unlock_in_flight_moves_the_sleeve_and_holds_idle(p):
    """Issue 14 acceptance (reverser-uncommanded-deploy): the unlocked alert's condition, the
    sleeve moves, that engine held at idle; the autostow tries and cannot re-lock."""
    air = dict(ground=False, kt=480.0, supply=FLIGHT_SUPPLY_PSID)
    tr, s = run(p, inputs(0.0, unlock=True, **air), 30.0)
    o0 = tr[0][1]
    assert not o0.locked and o0.forward_idle_hold and o0.autostow     # the locks let go at once
    t_out = first(tr, lambda o: o.position_norm >= p.unlock_position_norm - 1e-9)
    assert t_out == pytest.approx(p.unlock_position_norm / p.unlock_rate_per_s, abs=0.02)
    assert 1.0 <= t_out <= 5.0                                   # a few seconds
    assert all(o.in_transit and o.forward_idle_hold and o.reverse_mode and o.autostow
               and o.reverse_power_norm == 0.0 and not o.locked for _, o in tr)
    assert all(o.position_norm == p.unlock_position_norm for t, o in tr if t > t_out)  # held
    assert 0.3 <= p.unlock_position_norm <= 1.0
    # a crew reverse command in flight changes nothing (interlock: ground only)
    tr, s = run(p, inputs(1.0, unlock=True, **air), 5.0, s=s)
    assert tr[-1][1].position_norm == p.unlock_position_norm and tr[-1][1].reverse_power_norm == 0
    # cleared: the autostow stows and locks it, then lets go
    tr, s = run(p, inputs(0.0, **air), 5.0, s=s)
    t_lock = first(tr, lambda o: o.locked)
    assert t_lock is not None and t_lock <= 2.5
    assert all(o.autostow for t, o in tr if t < t_lock)
    assert not tr[-1][1].autostow and not tr[-1][1].forward_idle_hold
    assert s == rv.initial_state(p)


def test_a_deployed_sleeve_unlocked_in_the_air_is_driven_back_to_the_held_position(p):
    tr, s = run(p, inputs(1.0), 3.0)                             # deployed on the ground
    tr, s = run(p, inputs(0.0, ground=False, kt=150.0, unlock=True), 5.0, s=s)
    assert tr[-1][1].position_norm == pytest.approx(p.unlock_position_norm)
    assert tr[-1][1].autostow and not tr[-1][1].locked


def test_uncommanded_unlock_on_the_ground(p):
    """No air load: the sleeve stays home but cannot lock; cleared, it locks at once. Deployed
    and stowed with the fault, it comes home unlocked."""
    tr, s = run(p, inputs(0.0, unlock=True), 5.0)
    assert all(o.position_norm == 0.0 and not o.locked and o.in_transit and o.forward_idle_hold
               and o.autostow for _, o in tr)
    tr, s = run(p, inputs(0.0), DT, s=s)
    assert tr[-1][1].locked and s == rv.initial_state(p)
    tr, s = run(p, inputs(1.0, unlock=True), 3.0)
    assert tr[-1][1].deployed and not tr[-1][1].autostow        # the crew's deploy still works
    tr, s = run(p, inputs(0.0, unlock=True), 3.0, s=s)
    assert tr[-1][1].position_norm == 0.0 and not tr[-1][1].locked


@pytest.fixture(scope="module")
def engine():
    from plugin.engines import load_engine
    return load_engine("cf6-class")


@pytest.mark.parametrize("alt_ft, mach", [(35000.0, 0.8), (1500.0, 0.3)])
def test_an_unlocked_sleeve_in_flight_reverses_thrust(p, engine, alt_ft, mach):
    """The real cf6-class engine at flight idle (the EEC's hold), the sleeve where the air loads
    hold it: net thrust well below the stowed engine's (reverse thrust: yaw toward it)."""
    from plugin.atmosphere import engine_face, isa
    from plugin.interfaces import Health, engine_inputs
    pa, ta = isa(alt_ft)
    v0 = mach * (1.4 * 1716.49 * ta) ** 0.5
    p2, t2 = engine_face(pa, ta, mach, engine.p.inlet_recovery)

    def thrust(o):
        inp = engine_inputs(0.0, p2, t2, pa, v0, mach,
                            health=Health(bypass_nozzle_area=o.bypass_area_factor))
        _, d = engine.initial_state(inp, running=True)
        if o.locked:
            return d.thrust_lbf
        w13 = d.w2_lbm_s * d.bpr / (1.0 + d.bpr)
        return rv.net_thrust_lbf(p, o, d.thrust_core_lbf, d.thrust_bypass_lbf, w13, v0)
    stowed = run(p, inputs(0.0, ground=False, kt=v0 / FT_S_PER_KT), DT)[0][-1][1]
    out = run(p, inputs(0.0, ground=False, kt=v0 / FT_S_PER_KT, unlock=True), 5.0)[0][-1][1]
    f0, f1 = thrust(stowed), thrust(out)
    assert f1 < f0 - 3000.0 and f1 < 0.0
