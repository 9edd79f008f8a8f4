"""The cf6-class turbofan: design point and cruise against the public figures, steady states over
the envelope with mass/energy/power balance, real-time balance accuracy, slams, update rates."""

from __future__ import annotations

import itertools
import numpy as np
import pytest

from conftest import csv_rows, cli
from plugin.atmosphere import flight_condition
from plugin.engines import load_engine
from plugin.interfaces import engine_inputs, with_command, with_lever
from plugin.metrics import response_times
from plugin.units import S_PER_H

RATED_LBF = 58000.0


@pytest.fixture(scope="module")
def fan():
    return load_engine("cf6-class").running_model      # its balance internals


def at(model, alt, mach, thr, disa=0.0, bleed=0.0, offtake=0.0):
    fc = flight_condition(alt, mach, disa, model.p.inlet_recovery)
    # weight on wheels only when static (the EEC selects flight idle in the air: ground idle at
    # M0.9, N2 63 %, is no condition an airplane meets)
    inp, msgs = model.clamp_inputs(engine_inputs(thr, fc.p2_psia, fc.t2_degR, fc.pamb_psia,
                                                 fc.v0_ft_s, fc.mach, bleed_frac=bleed,
                                                 offtake_hp=offtake, on_ground=mach == 0.0))
    assert not msgs
    return inp


def test_sls_take_off_against_public_figures(fan):
    _, o = fan.initial_state(at(fan, 0.0, 0.0, 1.0))
    assert o.thrust_lbf == pytest.approx(RATED_LBF, rel=0.01)
    assert o.bpr == pytest.approx(5.15, abs=0.2)
    assert o.opr == pytest.approx(30.0, abs=1.0)
    assert o.w2_lbm_s == pytest.approx(1765.0, rel=0.03)
    assert 0.32 <= o.wf_pph / o.thrust_lbf <= 0.36
    assert o.thrust_lbf == pytest.approx(o.thrust_core_lbf + o.thrust_bypass_lbf)
    assert o.n1_pct == pytest.approx(100.0, abs=0.01) and o.n2_pct == pytest.approx(100.0, abs=0.01)


def cruise_throttle(model, inp, frac):
    """Throttle giving frac of the maximum-climb thrust (bisection on the lever)."""
    _, top = model.initial_state(inp)
    lo, hi = 0.3, 1.0
    for _ in range(25):
        mid = 0.5 * (lo + hi)
        _, o = model.initial_state(with_lever(inp, mid))
        lo, hi = (mid, hi) if o.thrust_lbf < frac * top.thrust_lbf else (lo, mid)
    return top, o


def test_cruise_fl350_m080(fan):
    top, cruise = cruise_throttle(fan, at(fan, 35000.0, 0.8, 1.0), 0.85)
    # maximum climb thrust of the class at 35,000 ft / M0.80: roughly a sixth to a fifth of take-off
    assert 8000.0 < top.thrust_lbf < 13000.0
    assert 0.55 <= cruise.wf_pph / cruise.thrust_lbf <= 0.62
    # maximum climb at the FCOM's N1 (ratings.toml; corrected N1 108 %, above the design speed
    # the fan is less efficient): a little above cruise's
    assert 0.55 <= top.wf_pph / top.thrust_lbf <= 0.65


GRID = list(itertools.product((0.0, 20000.0, 35000.0), (0.0, 0.5, 0.8), (0.0, 0.5, 1.0)))


@pytest.fixture(scope="module")
def grid(fan):
    out = {}
    for alt, mach, thr in GRID:
        out[(alt, mach, thr)] = fan.initial_state(at(fan, alt, mach, thr))[1]
    for disa in (-20.0, 20.0):
        out[("sls", disa)] = fan.initial_state(at(fan, 0.0, 0.0, 1.0, disa))[1]
    return out


def test_grid_balances_close(grid):
    for key, o in grid.items():
        w_in = o.w2_lbm_s - o.bleed_lbm_s + o.wf_pph / S_PER_H
        assert (o.w_core_exit_lbm_s + o.w_bypass_exit_lbm_s) == pytest.approx(w_in, rel=1e-3), key
        assert abs(o.energy_error) < 1e-3, key
        assert o.pw_hpt_btu_s == pytest.approx(
            o.pw_hpc_btu_s + o.pw_offtake_btu_s + o.pw_parasitic_hp_btu_s, rel=1e-3), key
        assert o.pw_lpt_btu_s == pytest.approx(
            o.pw_fan_btu_s + o.pw_booster_btu_s + o.pw_parasitic_lp_btu_s, rel=1e-3), key


def test_grid_lapse_like_a_high_bypass_engine(grid):
    for mach, thr in itertools.product((0.0, 0.5, 0.8), (1.0,)):
        f = [grid[(alt, mach, thr)].thrust_lbf for alt in (0.0, 20000.0, 35000.0)]
        assert f[0] > f[1] > f[2], (mach, f)
    for alt in (0.0, 20000.0, 35000.0):
        o = [grid[(alt, mach, 1.0)] for mach in (0.0, 0.5, 0.8)]
        # ram raises the airflow and the gross thrust; ram drag grows faster at first, so net
        # thrust lapses from static to M0.5, and ram pressure recovers some of it by M0.8
        assert o[0].w2_lbm_s < o[1].w2_lbm_s < o[2].w2_lbm_s
        gross = [x.thrust_lbf + x.ram_drag_lbf for x in o]
        assert gross[0] < gross[1] < gross[2]
        assert o[0].thrust_lbf > o[1].thrust_lbf
        assert o[2].thrust_lbf > 0.6 * o[1].thrust_lbf
    # hot day: less take-off thrust, hotter EGT (no flat rating at this lever)
    assert grid[("sls", 20.0)].thrust_lbf < grid[(0.0, 0.0, 1.0)].thrust_lbf
    assert grid[("sls", 20.0)].egt_degR > grid[(0.0, 0.0, 1.0)].egt_degR


def test_idle_is_plausible(grid):
    o = grid[(0.0, 0.0, 0.0)]
    assert 0.02 * RATED_LBF < o.thrust_lbf < 0.06 * RATED_LBF
    assert 900.0 < o.wf_pph < 2000.0
    assert 55.0 <= o.n2_pct <= 66.0 and 20.0 < o.n1_pct < 40.0
    assert 250.0 < (o.egt_degR / 1.8 - 273.15) < 600.0


ENVELOPE = list(itertools.product((0.0, 15000.0, 30000.0, 41000.0), (0.0, 0.45, 0.9),
                                  (-30.0, 0.0, 30.0), (0.0, 0.5, 1.0)))


@pytest.mark.slow
def test_steady_state_anywhere(fan):
    worst = 0.0
    for alt, mach, disa, thr in ENVELOPE:
        inp = at(fan, alt, mach, thr, disa)
        s, _ = fan.initial_state(inp)
        s1, o1 = fan.step(s, inp, fan.p.native_dt_s)
        worst = max(worst, abs(o1.n1dot_rpm_s), abs(o1.n2dot_rpm_s))
        assert o1.residual_max < 1e-6
    assert worst < 1e-3


def slam(model, dt, t_end=24.0, check_converged=False):
    """14 CFR 33.73(b): from the minimum flight idle lever position, static, sea level (flight
    idle: N2 63 % at sea level, never below ground idle; the CF6's minimum idle is 61.6 %)."""
    inp0 = with_command(at(model, 0.0, 0.0, 0.0), on_ground=False)
    s, _ = model.initial_state(inp0)
    rows, worst = [], 0.0
    for k in range(1, int(round(t_end / dt)) + 1):
        t_start = (k - 1) * dt
        lever = 1.0 if 1.0 - dt / 2 <= t_start < 12.0 - dt / 2 else 0.0
        inp = with_lever(inp0, lever)
        s, o = model.step(s, inp, dt)
        if check_converged and k % 3 == 0:
            c = model.converged(s, inp)
            worst = max(worst, abs(c.thrust_lbf - o.thrust_lbf) / RATED_LBF)
        rows.append((k * dt, o.thrust_lbf, o.n1_pct, o.n2_pct, o.residual_max))
    return np.array(rows), worst


@pytest.fixture(scope="module")
def reference_slam(fan):
    return slam(fan, 1.0 / 120.0, check_converged=True)


def test_fixed_pass_balance_through_slams(reference_slam):
    _, worst = reference_slam
    assert worst < 0.01                       # through the slams: 1 % of rated thrust


@pytest.mark.parametrize("alt,mach,thr", [(0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.3, 0.6),
                                          (20000.0, 0.5, 0.8), (35000.0, 0.8, 0.7),
                                          (41000.0, 0.85, 1.0)])
def test_fixed_pass_balance_at_steady_states(fan, alt, mach, thr):
    """Start off balance (the steady state of another lever), run to steady running, compare."""
    inp = at(fan, alt, mach, thr)
    s, _ = fan.initial_state(with_lever(inp, max(0.0, thr - 0.1)))
    for _ in range(int(25.0 / fan.p.native_dt_s)):
        s, o = fan.step(s, inp, fan.p.native_dt_s)
    c = fan.converged(s, inp)
    for name in ("thrust_lbf", "w2_lbm_s", "p3_psia", "t45_degR", "bpr"):
        assert getattr(o, name) == pytest.approx(getattr(c, name), rel=1e-3), name


def test_bleed_and_offtake(fan):
    clean = fan.initial_state(at(fan, 0.0, 0.0, 1.0))[1]
    loaded = fan.initial_state(at(fan, 0.0, 0.0, 1.0, bleed=0.05, offtake=300.0))[1]
    assert loaded.bleed_lbm_s == pytest.approx(0.05 * (loaded.w2_lbm_s / (1 + loaded.bpr)))
    assert loaded.pw_offtake_btu_s == pytest.approx(300.0 * 0.7068)
    w_in = loaded.w2_lbm_s - loaded.bleed_lbm_s + loaded.wf_pph / S_PER_H
    assert loaded.w_core_exit_lbm_s + loaded.w_bypass_exit_lbm_s == pytest.approx(w_in, rel=1e-3)
    assert loaded.pw_hpt_btu_s == pytest.approx(
        loaded.pw_hpc_btu_s + loaded.pw_offtake_btu_s + loaded.pw_parasitic_hp_btu_s, rel=1e-3)
    # at the same fan speed the core works harder: more fuel, hotter, less thrust
    assert loaded.n1_pct == pytest.approx(clean.n1_pct, abs=1e-6)
    assert loaded.wf_pph > clean.wf_pph and loaded.egt_degR > clean.egt_degR
    assert loaded.thrust_lbf < clean.thrust_lbf


def test_slam_acceleration_meets_33_73(reference_slam):
    rows, _ = reference_slam
    t, f = rows[:, 0], rows[:, 1]
    idle = f[0]
    t95 = t[np.argmax(f >= 0.95 * RATED_LBF)] - 1.0
    assert 3.0 <= t95 <= 5.0
    assert f[(t > 8) & (t < 12)].max() < 1.02 * RATED_LBF       # no large thrust overshoot
    assert rows[:, 3].max() < 112.5                              # N2 stays under its red line
    # from flight idle (6 % of rated thrust: 33.73(b) allows up to 15 %) and back towards it
    assert f[-1] < 0.1 * RATED_LBF and idle < 0.08 * RATED_LBF


@pytest.mark.parametrize("dt", [1.0 / 240.0, 1.0 / 60.0, 1.0 / 30.0])
def test_update_rate_consistency(fan, reference_slam, dt):
    ref, _ = reference_slam
    rows, _ = slam(fan, dt)
    for tc in np.arange(1.0 / 30.0, 24.0 - 1e-9, 1.0 / 30.0):
        i, j = int(round(tc * 120)) - 1, int(round(tc / dt)) - 1
        # within 1 % of the reference trajectory's own thrust and speeds at every common time
        assert abs(rows[j, 1] - ref[i, 1]) < 0.01 * ref[i, 1], (dt, tc)
        assert abs(rows[j, 2] / ref[i, 2] - 1.0) < 0.01, (dt, tc)
        assert abs(rows[j, 3] / ref[i, 3] - 1.0) < 0.01, (dt, tc)


def part60_times(t, y, t0):
    """Ti, Tt: from the lever movement to 10 % and 90 % of the response, against the change from
    the last sample before t0 (plugin.metrics.response_times)."""
    before = int(np.count_nonzero(t < t0)) - 1
    return response_times(t0, list(zip(t[before:], y[before:])), 1)


def test_part60_times_reported(reference_slam):
    rows, _ = reference_slam
    acc = rows[rows[:, 0] < 12.0]
    dec = rows[rows[:, 0] >= 11.0]
    for series in (1, 2):                   # thrust, N1
        ti, tt = part60_times(acc[:, 0], acc[:, series], 1.0)
        assert 0.0 < ti < tt < 6.0
        ti, tt = part60_times(dec[:, 0], dec[:, series], 12.0)
        assert 0.0 < ti < tt < 12.0


def test_engine_cli_runs_the_turbofan():
    proc = cli("engine", "cf6-class", "--alt-ft", "35000", "--mach", "0.8", "--at", "0",
                   "throttle=0.8", "--until", "0.5", "--every", "10", "--csv", "-")
    rows = csv_rows(proc.stdout)
    for col in ("bpr", "opr", "thrust_core_lbf", "thrust_bypass_lbf", "n1_pct", "n2_pct",
                "thrust_lbf"):
        assert col in rows[0]
    r = rows[-1]
    assert float(r["thrust_lbf"]) == pytest.approx(
        float(r["thrust_core_lbf"]) + float(r["thrust_bypass_lbf"]), rel=1e-6)
    assert float(r["n1_pct"]) != float(r["n2_pct"])
    assert abs(float(rows[0]["thrust_lbf"]) - float(r["thrust_lbf"])) < 1.0   # stays balanced
