"""Issue 14's scenarios in real JSBSim flights (scripts/b747p_*.xml): malfunctions inserted by the
runscripts' own properties, the crew's actions in the scripts, the symptoms in the CSV. Flown on
the TF model (the engine carrying a malfunction that acts on the model is moved to its aerothermo
model by the propulsion, and back: said as events), once per session."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.slow

RATED_LBF = 57_900.0


def col(rows, name: str) -> list[float]:
    return [float(r[name]) for r in rows]


def eng(i: int, name: str) -> str:
    return f"propulsion/engine[{i}]/{name}"


def first(t, x, pred, after=0.0):
    return next((tk for tk, xk in zip(t, x) if tk >= after and pred(xk)), float("inf"))


def fly(flights, script):
    return flights(script, "--model", "tf", every=6)


@pytest.mark.xdist_group("mf_v1")
def test_engine_failure_at_v1_by_severe_damage(flights):
    f = fly(flights, "b747p_engine_failure_v1.xml")
    rows = f.rows
    t = col(rows, "time_s")
    vc = col(rows, "velocities/vc-kts")
    t_v1 = first(t, vc, lambda v: v >= 140.0)
    vib = col(rows, eng(0, "indicated/vibration-n1"))
    thrust = col(rows, eng(0, "thrust-lbs"))
    k = t.index(t_v1)
    assert max(vib[k:k + 60]) >= 4.0                      # the fan out of balance: gauge high
    assert min(thrust[k:k + 40]) < 0.85 * thrust[k - 1]    # the damaged engine gives less
    assert "switched to its aerothermo model" in f.stderr
    h = col(rows, "position/h-sl-ft")
    assert max(h) - h[0] > 500.0                            # the take-off continued and climbed
    assert rows[-1][eng(0, "malfunctions")] == "severe-damage=1"
    assert float(rows[-1][eng(0, "n2")]) < 40.0             # shut down at 400 ft


@pytest.mark.xdist_group("mf_reject")
def test_engine_failure_before_v1_and_a_reject(flights):
    rows = fly(flights, "b747p_engine_failure_reject.xml").rows
    vg = col(rows, "velocities/vg-fps")
    vc = col(rows, "velocities/vc-kts")
    assert max(vc) < 125.0 and vg[-1] < 1.0                 # stopped on the runway
    assert min(col(rows, eng(1, "thrust-lbs"))) < -0.1 * RATED_LBF   # reverse on the good ones
    assert max(col(rows, eng(3, "indicated/vibration-n1"))) >= 4.0


@pytest.mark.xdist_group("mf_fire")
def test_an_engine_fire_in_flight_put_out_with_handle_and_two_bottles(flights):
    rows = fly(flights, "b747p_engine_fire_cruise.xml").rows
    t = col(rows, "time_s")
    fire = col(rows, eng(1, "alert/fire"))
    t_warn = first(t, fire, lambda a: a == 1.0)
    assert t_warn - 10.0 <= 20.0
    n1 = col(rows, eng(1, "n1"))
    k10, kw = t.index(first(t, t, lambda x: x >= 10.0)), t.index(t_warn)
    assert abs(n1[kw] / n1[k10] - 1.0) < 0.02                  # normal indications at the warning
    assert fire[-1] == 0.0                                   # out after the second bottle
    t_second = t_warn + 3.0 + 2.0 + 30.0
    assert any(a == 1.0 for tk, a in zip(t, fire) if t_warn + 6.0 < tk < t_second - 1.0)
    assert float(rows[-1][eng(1, "n2")]) < 40.0              # the handle shut its fuel off
    for i in (0, 2, 3):
        assert col(rows, eng(i, "alert/fire")) == [0.0] * len(rows)


@pytest.mark.xdist_group("mf_oil")
def test_an_oil_leak_in_climb_ends_in_a_precautionary_shutdown(flights):
    f = fly(flights, "b747p_oil_leak_climb.xml")
    rows = f.rows
    t = col(rows, "time_s")
    q = col(rows, eng(2, "oil-quantity-qt"))
    low = col(rows, eng(2, "alert/oil-pressure-low"))
    t_low = first(t, low, lambda a: a == 1.0)
    t_empty = first(t, q, lambda x: x < 1.5)
    assert t_empty - 10.0 <= 300.0 and t_low < 330.0
    assert t_empty <= t_low + 30.0
    assert float(rows[-1][eng(2, "n2")]) < 40.0               # shut down
    assert "seizing" not in f.stderr                          # in time: no seizure
    assert float(rows[-1][eng(0, "oil-quantity-qt")]) > 15.0


@pytest.mark.xdist_group("mf_hot")
def test_a_hot_start_on_the_ground_is_aborted_past_the_limit(flights):
    rows = fly(flights, "b747p_hot_start.xml").rows
    egt = col(rows, eng(3, "egt-degC"))
    assert max(egt) > 750.0
    assert max(col(rows, eng(3, "alert/egt-exceedance"))) == 1.0
    assert float(rows[-1][eng(3, "running")]) == 0.0
    assert max(col(rows, eng(0, "egt-degC"))) < 750.0


@pytest.mark.xdist_group("mf_stall")
def test_a_compressor_stall_in_climb_recovers_at_idle(flights):
    f = fly(flights, "b747p_stall_climb.xml")
    rows = f.rows
    t = col(rows, "time_s")
    egt = col(rows, eng(1, "egt-degC"))
    thrust = col(rows, eng(1, "thrust-lbs"))
    k20 = t.index(first(t, t, lambda x: x >= 19.9))
    k22 = t.index(first(t, t, lambda x: x >= 22.0))
    k24 = t.index(first(t, t, lambda x: x >= 24.0))
    assert max(egt[k20:k22 + 1]) - egt[k20] >= 50.0
    assert min(thrust[k20:k24 + 1]) <= 0.8 * thrust[k20]     # stalled until the lever comes back
    assert "recovered with the thrust lever at idle" in f.stderr
    assert rows[-1][eng(1, "malfunctions")] == ""
    assert thrust[-1] > 0.9 * thrust[k20]                     # accelerates normally again


@pytest.mark.xdist_group("mf_bird")
def test_a_bird_strike_on_take_off(flights):
    f = fly(flights, "b747p_bird_strike.xml")
    rows = f.rows
    vib = col(rows, eng(1, "indicated/vibration-n1"))
    assert max(vib) >= 2.0
    assert "recovered by itself" in f.stderr
    assert rows[-1][eng(1, "malfunctions")] == "fan-damage=0.6"
    assert float(rows[-1][eng(1, "running")]) == 1.0
    h = col(rows, "position/h-sl-ft")
    assert max(h) - h[0] > 500.0


@pytest.mark.xdist_group("mf_rev")
def test_a_reverser_unlocked_in_flight_yaws_the_aircraft_toward_its_engine(flights):
    f = fly(flights, "b747p_reverser_unlock.xml")
    rows = f.rows
    t = col(rows, "time_s")
    unl = col(rows, eng(3, "alert/reverser-unlocked"))
    pos = col(rows, eng(3, "reverser-position-norm"))
    assert first(t, unl, lambda a: a == 1.0) - 10.0 < 2.0
    assert max(pos) > 0.1
    n1 = col(rows, eng(3, "n1"))
    k9 = t.index(first(t, t, lambda x: x >= 9.9))
    assert n1[-1] < n1[k9] - 10.0                             # held at idle
    psi = col(rows, "attitude/psi-deg")
    r = col(rows, "velocities/r-rad_sec")
    assert psi[-1] - psi[k9] > 1.0                            # yawed right, toward engine 3
    assert max(r[k9:]) > 0.0
