"""Model choice by frame budget and bumpless switching between the aerothermo and the
transfer-function models (issue 5, parts 3 and 4), flown in JSBSim and in process."""

from __future__ import annotations

import pytest

from conftest import ROOT, cli, csv_rows
from plugin.engines import load_engine

pytestmark = pytest.mark.slow          # flies JSBSim (the integration part)

RATED_LBF = 58000.0


def short_roll(tmp_path, end: float = 8.0):
    script = tmp_path / "roll.xml"
    script.write_text((ROOT / "scripts" / "b747p_takeoff_roll.xml").read_text()
                      .replace('end="30.0"', f'end="{end}"'))
    return str(script)


def models_at_end(rows):
    return [float(rows[-1][f"propulsion/engine[{i}]/model"]) for i in range(4)]


def test_a_budget_too_small_for_one_aerothermo_engine_gives_all_tf(tmp_path):
    proc = cli("fly", "--no-rerun", short_roll(tmp_path, 2.0), "--model", "auto",
                   "--budget-ms", "0.05", "--csv", "-", "--quiet", "--every", "12")
    assert models_at_end(csv_rows(proc.stdout)) == [1.0] * 4
    assert "0 aerothermo, 4 TF" in proc.stderr


def test_a_generous_budget_gives_all_aerothermo(tmp_path):
    proc = cli("fly", "--no-rerun", short_roll(tmp_path, 2.0), "--model", "auto",
                   "--budget-ms", "50", "--csv", "-", "--quiet", "--every", "12")
    assert models_at_end(csv_rows(proc.stdout)) == [0.0] * 4
    assert "4 aerothermo, 0 TF" in proc.stderr


def test_a_slowed_host_demotes_engines_one_at_a_time_without_a_thrust_jump(tmp_path):
    """From 2 s every aerothermo step takes 12 ms longer (the test hook): with a 20 ms budget the
    engines are demoted one per second of overrun until the frame fits (three of them), never
    promoted back (the promotion would not fit with margin), and no engine's thrust moves by more
    than 1 % of rated thrust in the frame it is switched."""
    proc = cli("fly", "--no-rerun", short_roll(tmp_path, 6.5), "--model", "auto", "--budget-ms",
                   "20", "--test-slow-after", "2", "--test-slow-us", "12000", "--csv", "-",
                   "--quiet")
    rows = csv_rows(proc.stdout)
    assert proc.stderr.count("demoted to tf") == 3 and "promoted" not in proc.stderr
    code = lambda r, i: float(r[f"propulsion/engine[{i}]/model"])           # noqa: E731
    switches = []
    for i in range(4):
        k = [j for j in range(1, len(rows)) if code(rows[j], i) != code(rows[j - 1], i)]
        switches += [(float(rows[j]["time_s"]), i) for j in k]
        for j in k:
            f0 = float(rows[j - 1][f"propulsion/engine[{i}]/thrust-lbs"])
            f1 = float(rows[j][f"propulsion/engine[{i}]/thrust-lbs"])
            assert abs(f1 - f0) <= 0.01 * RATED_LBF
    switches.sort()
    assert [i for _, i in switches] == [3, 2, 1]
    assert all(b[0] - a[0] >= 0.9 for a, b in zip(switches, switches[1:]))   # one at a time
    assert models_at_end(rows) == [0.0, 1.0, 1.0, 1.0]


def sea_level():
    from plugin.interfaces import Ambient
    return Ambient(14.696, 518.67, 0.0, 0.0)


@pytest.mark.parametrize("start,to", [("aerothermo", "tf"), ("tf", "aerothermo")])
@pytest.mark.parametrize("t_switch", [2.5, 4.0, 22.0])
def test_switch_mid_slam_is_bumpless(start, to, t_switch):
    """Sea level, idle -> maximum at 1 s -> idle at 20 s; the model is switched mid-transient:
    in the frame of the switch net thrust changes by at most 1 % of rated thrust (against the
    change the frames before show) and the speeds by at most 0.5 %."""
    from plugin.interfaces import Controls
    from plugin.propulsion import Propulsion
    p = Propulsion(["cf6-class"], None, start)
    amb = sea_level()
    dt = 1 / 120
    o = p.start(amb, [Controls(0.0)], [True])[0]
    t, prev = 0.0, o
    while t < t_switch - 1e-9:
        c = Controls(1.0 if 1.0 <= t < 20.0 else 0.0)
        prev = o
        p.step(t, dt, amb, [c])
        o = p.outs[0]
        t += dt
    natural = abs(o.thrust_lbf - prev.thrust_lbf)
    p.switch(0, to)
    p.step(t, dt, amb, [c])
    o2 = p.outs[0]
    assert p.active[0] == to
    assert abs(o2.thrust_lbf - o.thrust_lbf) <= natural + 0.01 * RATED_LBF
    assert abs(o2.n1_pct - o.n1_pct) <= 0.5 and abs(o2.n2_pct - o.n2_pct) <= 0.5


@pytest.mark.parametrize("start,to", [("aerothermo", "tf"), ("tf", "aerothermo")])
@pytest.mark.parametrize("t_switch", [5.0, 25.0])
def test_switch_below_idle_is_bumpless_and_the_start_goes_on(start, to, t_switch):
    """A ground start (starter and ignition at 0 s, fuel at 10 s) switched between the models
    while cranking (5 s) or accelerating lit below idle (25 s): the gas path changes from the
    aerothermo low-speed model to the TF's tables or back, thrust and speeds stay within the
    bumpless limits in the switch frame, and the engine reaches idle."""
    from plugin.interfaces import AircraftSide, Controls
    from plugin.propulsion import Propulsion
    p = Propulsion(["cf6-class"], None, start)
    amb = sea_level()
    c = Controls(0.0, cutoff=True, starter=True, ignition=True)
    dt = 0.02
    o = p.start(amb, [c], [False], side=AircraftSide(on_ground=True, at_rest=True))[0]
    t, prev = 0.0, o
    while t < t_switch - 1e-9:
        if t >= 10.0:
            c = c._replace(cutoff=False)
        prev = o
        p.step(t, dt, amb, [c])
        o = p.outs[0]
        t += dt
    assert o.phase == ("crank" if t_switch < 10.0 else "start")
    natural = abs(o.thrust_lbf - prev.thrust_lbf)
    p.switch(0, to)
    p.step(t, dt, amb, [c])
    o2 = p.outs[0]
    assert p.active[0] == to and len(p.states[0].x) == (2 if to == "tf" else 4)  # other gas path
    assert abs(o2.thrust_lbf - o.thrust_lbf) <= natural + 0.01 * RATED_LBF
    assert abs(o2.n1_pct - o.n1_pct) <= 0.5 and abs(o2.n2_pct - o.n2_pct) <= 0.5
    assert not o2.off_map
    while t < 90.0:
        if t >= 10.0:
            c = c._replace(cutoff=False)
        p.step(t, dt, amb, [c])
        t += dt
    o = p.outs[0]
    ground_idle = load_engine("cf6-class").running_model.p.control.n2_min_pct   # control.toml
    assert o.phase == "run" and o.n2_pct == pytest.approx(ground_idle, abs=1.0)
