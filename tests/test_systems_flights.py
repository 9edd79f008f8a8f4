"""The systems around the engines in real JSBSim flights (issue 13's scenarios): a rejected
take-off with and without reverse, a landing roll-out with reverse, a cross-bleed start, an
autostart of all four engines and a cold-soaked start with the oil warming before take-off
power. Each scenario is flown once per session (conftest `flights`)."""

from __future__ import annotations

import pytest

from conftest import ROOT, cli, csv_rows

pytestmark = pytest.mark.slow          # flies JSBSim (the integration part)

RATED_LBF = 57_900.0


def col(rows, name: str) -> list[float]:
    return [float(r[name]) for r in rows]


def eng(i: int, name: str) -> str:
    return f"propulsion/engine[{i}]/{name}"


def time_to(t: list[float], x: list[float], level: float) -> float:
    """The first time x reaches level (inf if never)."""
    return next((tk for tk, xk in zip(t, x) if xk >= level), float("inf"))


def stop_distance_ft(rows, v_abort_kt: float = 120.0) -> tuple[float, float]:
    """(distance ft, time s) from the first frame at or above v_abort_kt CAS to the stop."""
    t = col(rows, "time_s")
    vc = col(rows, "velocities/vc-kts")
    vg = col(rows, "velocities/vg-fps")
    k0 = next(k for k, v in enumerate(vc) if v >= v_abort_kt)
    dist = 0.0
    for k in range(k0 + 1, len(t)):
        dist += 0.5 * (vg[k] + vg[k - 1]) * (t[k] - t[k - 1])
        if vg[k] < 0.5:
            return dist, t[k] - t[k0]
    raise AssertionError(f"never stopped: {vg[-1]:.1f} ft/s at {t[-1]:.1f} s")


@pytest.mark.xdist_group("rto_reverse")
def test_rejected_takeoff_stops_shorter_with_reverse(flights):
    plain = flights("b747p_rejected_takeoff.xml")
    rev = flights("b747p_rejected_takeoff_reverse.xml")
    d0, t0 = stop_distance_ft(plain.rows)
    d1, t1 = stop_distance_ft(rev.rows)
    print(f"rejected take-off from 120 kt: {d0:.0f} ft / {t0:.1f} s without reverse, "
          f"{d1:.0f} ft / {t1:.1f} s with ({100 * (1 - d1 / d0):.1f} % shorter)")
    assert d1 < 0.97 * d0, (d0, d1)      # reverse helps, all else equal
    rows = rev.rows
    pos = col(rows, eng(0, "reverser-position-norm"))
    assert max(pos) > 0.95 and pos[-1] == 0.0          # deployed, then stowed
    thrust = col(rows, eng(0, "thrust-lbs"))
    assert min(thrust) < -0.15 * RATED_LBF             # a real reverse force at speed


@pytest.mark.xdist_group("rollout")
def test_landing_rollout_with_reverse(flights):
    f = flights("b747p_landing_rollout.xml")
    rows = f.rows
    t = col(rows, "time_s")
    vc = col(rows, "velocities/vc-kts")
    for i in range(4):
        pos = col(rows, eng(i, "reverser-position-norm"))
        amber = col(rows, eng(i, "alert/reverser-unlocked"))
        green = col(rows, eng(i, "alert/reverser-deployed"))
        k_cmd = next(k for k, x in enumerate(t) if x >= 1.0)
        k_dep = next(k for k, p in enumerate(pos) if p > 0.95)
        assert 1.5 <= t[k_dep] - t[k_cmd] <= 2.6, t[k_dep] - t[k_cmd]
        assert any(a == 1.0 for a in amber[k_cmd:k_dep]) and green[k_dep + 5] == 1.0
        thrust = col(rows, eng(i, "thrust-lbs"))
        # the peak reverse force, once the engine has spooled up to maximum reverse, between
        # 100 and 80 kt on this roll-out (at 100-130 kt steady: scripts/systems_report.py)
        peak = min(thrust)
        assert -0.50 * RATED_LBF <= peak <= -0.15 * RATED_LBF, peak
        assert vc[thrust.index(peak)] >= 75.0
        assert pos[-1] == 0.0 and amber[-1] == 0.0 and green[-1] == 0.0   # stowed and locked
    assert float(rows[-1]["velocities/vg-fps"]) < 1.0


@pytest.mark.xdist_group("crossbleed")
def test_crossbleed_start_and_a_weak_donor(flights, tmp_path):
    f = flights("b747p_crossbleed_start.xml")
    rows = f.rows
    t = col(rows, "time_s")
    assert float(rows[-1][eng(2, "phase")]) == 4.0
    duct = col(rows, "pneumatic/duct-pressure-psig")
    k8 = next(k for k, x in enumerate(t) if x >= 8.0)
    assert duct[k8] > 20.0                       # engine 3's bleed pressurises the duct
    for i in (0, 1):                             # the other cold engines stay cold
        assert col(rows, eng(i, "n2"))[-1] == 0.0
    strong_s = time_to(t, col(rows, eng(2, "n2")), 55.0) - 8.0
    # the same start with the donor left at idle: the duct is weaker, the crank slower and short
    # of the 20 % fuel-on speed, so the crew gives fuel at maximum motoring (16 %)
    text = (ROOT / "scripts" / "b747p_crossbleed_start.xml").read_text()
    weak = tmp_path / "weak.xml"
    weak.write_text(text.replace('name="fcs/throttle-cmd-norm[3]" value="0.45"',
                                 'name="fcs/throttle-cmd-norm[3]" value="0"')
                    .replace("propulsion/engine[2]/n2 ge 20", "propulsion/engine[2]/n2 ge 16"))
    out = tmp_path / "weak.csv"
    cli("fly", str(weak), "--no-rerun", "--csv", str(out))
    rows_w = csv_rows(out.read_text())
    t_w = col(rows_w, "time_s")
    duct_w = col(rows_w, "pneumatic/duct-pressure-psig")
    weak_s = time_to(t_w, col(rows_w, eng(2, "n2")), 55.0) - 8.0
    print(f"cross-bleed start to 55 % N2: {strong_s:.1f} s with the donor advanced (duct "
          f"{duct[k8 + 240]:.0f} psig), {weak_s:.1f} s with the donor at idle (duct "
          f"{duct_w[k8 + 240]:.0f} psig)")
    assert duct_w[k8 + 240] < duct[k8 + 240] - 10.0
    assert weak_s > 1.5 * strong_s


@pytest.mark.xdist_group("autostart")
def test_autostart_of_all_four_engines(flights):
    f = flights("b747p_autostart.xml")
    rows = f.rows
    for i in range(4):
        assert float(rows[-1][eng(i, "phase")]) == 4.0
        assert max(col(rows, eng(i, "alert/autostart-fault"))) == 0.0
        assert max(col(rows, eng(i, "alert/egt-exceedance"))) == 0.0
        n2 = col(rows, eng(i, "n2"))
        ff = col(rows, eng(i, "fuel-flow-pph"))
        k_fuel = next(k for k, w in enumerate(ff) if w > 0.0)
        assert 15.0 <= n2[k_fuel] <= 30.0, n2[k_fuel]       # fuel at the EEC's N2


@pytest.mark.xdist_group("cold_soak")
def test_cold_soaked_start_warms_the_oil_before_take_off_power(flights):
    f = flights("b747p_cold_soak_start.xml", "--model", "tf", every=12)   # 10 Hz rows
    rows = f.rows
    t = col(rows, "time_s")
    vg = col(rows, "velocities/vg-fps")
    k_roll = next(k for k, v in enumerate(vg) if v > 8.0)          # take-off power given
    for i in range(4):
        temp = col(rows, eng(i, "oil-temperature-degC"))
        ind = col(rows, eng(i, "indicated/oil-temperature-degC"))
        qty = col(rows, eng(i, "oil-quantity-qt"))
        ph = col(rows, eng(i, "phase"))
        assert temp[0] < -5.0                                       # soaked at the OAT
        k_idle = next(k for k, p in enumerate(ph) if p == 4.0)
        k60 = next(k for k, x in enumerate(t) if x >= t[k_idle] + 60.0)
        assert temp[k60] < 40.0                                     # minutes, not instantly
        assert ind[k_roll] >= 40.0 - 1.0                            # warm before take-off power
        assert t[k_roll] - t[k_idle] <= 600.0                       # 40 C within 10 min at idle
        assert max(temp) < 160.0                                    # through take-off and climb
        assert 2.0 <= qty[0] - qty[k_idle] <= 6.0, qty[0] - qty[k_idle]   # gulping
    assert float(rows[-1]["position/h-sl-ft"]) > 1000.0             # it took off and climbs
