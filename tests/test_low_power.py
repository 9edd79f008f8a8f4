"""Issue 17 acceptance: the cf6-class engine below and around idle. A CF6-80C2-class ground idle,
the start's EGT, windmill from rest on both models, no fuel into a stopped engine, a clean idle
capture after a chop. (cruise-fl350's trim: tests/test_fly.py.)"""

from __future__ import annotations

import re

import pytest

from conftest import cli
from plugin.engines import load_engine
from plugin.qtg.runs import degC, fly, inputs_at
from plugin.qtg.start import ground_start

# sea level static, ISA, weight on wheels: issue 17's bands for a CF6-80C2-class ground idle
IDLE_BANDS = {"n1_pct": (19.0, 27.0), "n2_pct": (59.0, 68.0), "egt_C": (380.0, 520.0),
              "fuel_flow_pph": (900.0, 1400.0), "thrust_lbf": (1200.0, 3500.0)}


@pytest.fixture(scope="module")
def fan():
    return load_engine("cf6-class")


def test_ground_idle_is_a_cf6_80c2_s(fan):
    """The engine's own steady state at throttle 0, as `python -m plugin engine cf6-class --at 0
    throttle=0` prints it."""
    _, o = fan.initial_state(inputs_at(fan, 0.0, 0.0, fan.lever_range[0]))
    got = {"n1_pct": o.n1_pct, "n2_pct": o.n2_pct, "egt_C": degC(o.egt_degR),
           "fuel_flow_pph": o.fuel_flow_pph, "thrust_lbf": o.thrust_lbf}
    for k, (lo, hi) in IDLE_BANDS.items():
        assert lo <= got[k] <= hi, (k, got[k])


def test_the_command_line_shows_that_idle():
    out = cli("engine", "cf6-class", "--at", "0", "throttle=0").stdout
    m = re.search(r"initial\s+N1\s+([\d.]+) %\s+N2\s+([\d.]+) %\s+thrust\s+([\d.]+) lbf\s+fuel\s+"
                  r"([\d.]+) pph.*EGT\s+([\d.]+) C", out)
    assert m, out
    n1, n2, thrust, ff, egt = (float(v) for v in m.groups())
    assert IDLE_BANDS["n1_pct"][0] <= n1 <= IDLE_BANDS["n1_pct"][1]
    assert IDLE_BANDS["egt_C"][0] <= egt <= IDLE_BANDS["egt_C"][1]
    assert IDLE_BANDS["fuel_flow_pph"][0] <= ff <= IDLE_BANDS["fuel_flow_pph"][1]


def test_a_standard_ground_start_peaks_at_500_to_700_C(fan):
    """Starter and ignition at 0 s, fuel at 10 s, sea level static: EGT peaks 500-700 C (about
    600 C on a B747-8, plausibility.md), below the 750 C start limit; light-off 2 s after fuel;
    starter cut-out at 43-56 % N2; stable idle 30-60 s after the starter (plausibility.md);
    idle in the ground-idle bands."""
    rows, f = ground_start(fan, 120.0, fuel_at_n2_pct=None, fuel_at_s=10.0)
    assert 500.0 <= f["peak_egt_C"] <= 700.0
    assert f["light_up_after_fuel_s"] is not None and f["light_up_after_fuel_s"] <= 10.0
    cut = next(o for (_, a), (_, o) in zip(rows, rows[1:])
               if a.starter_engaged and not o.starter_engaged)
    assert 43.0 <= cut.n2_pct <= 56.0
    assert 30.0 <= f["stable_idle_after_starter_s"] <= 60.0
    assert IDLE_BANDS["egt_C"][0] <= f["idle_egt_C"] <= IDLE_BANDS["egt_C"][1]
    assert IDLE_BANDS["n1_pct"][0] <= f["idle_n1_pct"] <= IDLE_BANDS["n1_pct"][1]


@pytest.mark.parametrize("model", ["aerothermo", "tf"])
def test_no_fuel_into_a_stopped_engine(model):
    """At rest (0 rpm, no airstream), fuel lever open and ignition on: no fuel flows (the pump is
    driven by the core), nothing lights, nothing turns, for 30 s."""
    m = load_engine("cf6-class", model=model)
    inp = inputs_at(m, 0.0, 0.0, m.lever_range[0], cutoff=False, ignition=True)
    rows = fly(m, inp, [], 30.0, running=False, dt_s=0.05)
    assert all(o.fuel_flow_pph == 0.0 and not o.lit and o.n2_pct == 0.0 for _, o in rows)
    assert rows[-1][1].phase == "off"


def test_a_stopped_engine_on_the_ground_draws_nothing_from_the_tanks(tmp_path):
    """In JSBSim: the B747P at rest on the runway, engine 0's fuel lever open, engine 1's too with
    ignition on: after 20 s no engine has used fuel and the tanks hold what they held."""
    script = tmp_path / "rest.xml"
    script.write_text(
        '<runscript name="rest"><use aircraft="B747P" initialize="reset00"/>'
        '<run start="0" end="20.0" dt="0.008333333333333333"><event name="e">'
        '<condition>simulation/sim-time-sec ge 0</condition>'
        '<set name="propulsion/engine[0]/cutoff-cmd" value="0"/>'
        '<set name="propulsion/engine[1]/cutoff-cmd" value="0"/>'
        '<set name="propulsion/engine[1]/ignition-cmd" value="1"/>'
        '</event></run></runscript>')
    out = cli("fly", "--no-rerun", str(script)).stdout
    fuel0 = 5 * 5456.4                     # aircraft/B747P/B747P.xml: five tanks at 5,456.4 lb
    m = re.search(r"aircraft: .* fuel (\d+) lb", out)
    assert m and abs(float(m.group(1)) - fuel0) < 1.0, out
    for i in range(4):
        line = re.search(rf"engine {i}: (\w+) .* fuel used (\d+) lb", out)
        assert line and line.group(1) == "off" and line.group(2) == "0", out


def _windmill(m, alt, mach, from_rest: bool, until_s: float = 240.0):
    inp = inputs_at(m, alt, mach, m.lever_range[0])
    if from_rest:                          # shut down: fuel lever at cutoff
        rows = fly(m, inp._replace(command=inp.command._replace(cutoff=True)), [], until_s,
                   running=False, dt_s=0.02)
    else:
        rows = fly(m, inp, [(0.5, dict(cutoff=True))], until_s, dt_s=0.02)
    return rows[-1][1], rows


@pytest.mark.slow
@pytest.mark.parametrize("model", ["aerothermo", "tf"])
@pytest.mark.parametrize("alt,mach", [(35000.0, 0.8), (10000.0, 0.45)])
def test_an_engine_at_rest_windmills_as_one_that_ran_down(model, alt, mach):
    """A stopped engine in an airstream breaks away (the ram air's torque on the blades over the
    bearing friction) and settles within 10 % of the windmill speeds that a rundown after a fuel
    cut reaches, with the windmill's drag."""
    m = load_engine("cf6-class", model=model)
    rest, rows = _windmill(m, alt, mach, True)
    down, _ = _windmill(m, alt, mach, False)
    assert rows[0][1].n1_pct == 0.0 and rest.phase == "windmill"
    assert rest.n1_pct == pytest.approx(down.n1_pct, rel=0.10)
    assert rest.n2_pct == pytest.approx(down.n2_pct, rel=0.10)
    assert rest.thrust_lbf < 0.0 and down.thrust_lbf < 0.0


def test_no_airstream_no_windmill(fan):
    """At rest without ram air the bearings' friction holds the rotors: nothing turns."""
    rows = fly(fan, inputs_at(fan, 0.0, 0.0, fan.lever_range[0]), [], 20.0, running=False,
               dt_s=0.05)
    assert rows[-1][1].n1_pct == 0.0 and rows[-1][1].n2_pct == 0.0


@pytest.mark.parametrize("from_lever", [1.0, 0.8])
def test_a_chop_to_ground_idle_is_captured_cleanly(fan, from_lever):
    """Take-off (or climb) to idle at sea level static: N2 at most 1 point below ground idle,
    EGT's rebound after its dip at most 20 C above idle's steady EGT."""
    inp = inputs_at(fan, 0.0, 0.0, from_lever)
    idle = fan.initial_state(inputs_at(fan, 0.0, 0.0, fan.lever_range[0]))[1]
    rows = fly(fan, inp, [(0.0, dict(lever=fan.lever_range[0]))], 30.0)
    n2 = [o.n2_pct for _, o in rows]
    egt = [degC(o.egt_degR) for _, o in rows]
    assert idle.n2_pct - min(n2) <= 1.0
    k = egt.index(min(egt))
    assert max(egt[k:]) - degC(idle.egt_degR) <= 20.0
    assert rows[-1][1].n2_pct == pytest.approx(idle.n2_pct, abs=0.2)

