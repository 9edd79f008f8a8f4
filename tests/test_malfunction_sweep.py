"""Robustness: every catalogue entry at every severity step of 0.25 (every sensor mode, both loop
counts) on the cf6-class engine's rig at four flight conditions (ground idle, take-off, climb,
cruise) and through a ground start: no exception, no NaN in any output, speeds and temperatures
inside physical bounds. And the same runscript flown twice gives identical CSV files."""

from __future__ import annotations

import math
import time

import pytest

from conftest import cli
from plugin.engines import load_engine
from plugin.malfunctions import SENSOR_MODES, load_catalogue
from plugin.rig import CONDITIONS, Event, condition_inputs, rig_parts, run_at

pytestmark = pytest.mark.slow
ENGINE = "cf6-class"
STEPS = (0.25, 0.5, 0.75, 1.0)
# (insertion time s, time at each value s, dt s): in one run per entry and condition the entry
# is inserted at each severity step (each sensor mode, each loop count) in turn, held, then
# cleared and flown on; a start is swept through its light-off (fuel on at 10 s)
SWEEP = {"ground-idle": (0.5, 0.6, 0.05), "take-off": (0.5, 0.6, 0.05),
         "climb": (0.5, 0.6, 0.05), "cruise": (0.5, 0.6, 0.05), "start": (8.0, 2.0, 0.1)}
ACTIONS = {"reverser-fails-to-stow": ((-0.3, "reverser", 1.0), (1.0, "reverser", 0.0)),
           "reverser-fails-to-deploy": ((0.2, "reverser", 1.0),),
           "engine-fire": ((1.0, "fire_handle", 1.0), (1.5, "fire_bottles", 1.0))}


def values(e):
    if e.kind == "sensor":
        return tuple(SENSOR_MODES)
    if e.kind == "loops":
        return (1, 2)
    return STEPS


def problems(samples) -> list[str]:
    bad = []
    for s in samples:
        o, sy = s.out, s.systems
        nums = (o.n1_pct, o.n2_pct, o.thrust_lbf, o.fuel_flow_pph, o.egt_degR, o.p3_psia,
                sy.oil.pressure_psid, sy.oil.temperature_degR, sy.oil.quantity_qt,
                sy.indicated.n1_pct, sy.indicated.n2_pct, sy.indicated.egt_degR,
                sy.indicated.fuel_flow_pph, sy.indicated.vibration_n1, sy.indicated.vibration_n2)
        if not all(math.isfinite(x) for x in nums):
            bad.append(f"t {s.t_s:.2f}: not finite: {nums}")
        elif not (0.0 <= o.n1_pct <= 130.0 and 0.0 <= o.n2_pct <= 130.0):
            bad.append(f"t {s.t_s:.2f}: speeds N1 {o.n1_pct:.1f} N2 {o.n2_pct:.1f}")
        elif not (300.0 <= o.egt_degR <= 3200.0 and 300.0 <= sy.oil.temperature_degR <= 1200.0):
            bad.append(f"t {s.t_s:.2f}: EGT {o.egt_degR:.0f} R, oil {sy.oil.temperature_degR:.0f} R")
        elif o.fuel_flow_pph < 0.0 or sy.oil.quantity_qt < 0.0 or sy.oil.pressure_psid < 0.0:
            bad.append(f"t {s.t_s:.2f}: negative fuel, oil quantity or pressure")
        if bad:
            break
    return bad


@pytest.fixture(scope="module")
def model():
    return load_engine(ENGINE)


@pytest.mark.parametrize("cond", list(SWEEP))
def test_every_entry_at_every_severity_keeps_the_engine_physical(model, cond):
    c = CONDITIONS[cond]
    t_ins, hold, dt = SWEEP[cond]
    initial = model.initial_state(model.clamp_inputs(condition_inputs(model, c))[0],
                                  running=c.running)
    parts = rig_parts(ENGINE, model)
    fails, runs, injections = [], 0, 0
    t0 = time.perf_counter()
    for e in load_catalogue().entries:
        vs = values(e)
        evs = [Event(t_ins + k * hold, f"mf.{e.id}", float(v)) for k, v in enumerate(vs)]
        t_clear = t_ins + len(vs) * hold
        evs += [Event(t_clear, f"mf.{e.id}", 0.0)]
        evs += [Event(max(t_ins + t, 0.0), k, x) for t, k, x in ACTIONS.get(e.id, ())]
        try:
            samples, _ = run_at(ENGINE, model, c, evs, t_clear + 2 * hold, dt,
                                initial=initial, parts=parts)
        except Exception as exc:                  # noqa: BLE001 - the sweep reports it
            fails.append(f"{e.id}: {type(exc).__name__}: {exc}")
            continue
        runs += 1
        injections += len(vs)
        bad = problems(samples)
        if bad:
            fails.append(f"{e.id}: {bad[0]}")
    print(f"sweep at {cond}: {injections} injections in {runs} runs, "
          f"{time.perf_counter() - t0:.1f} s")
    assert not fails, "\n".join(fails)


SHORT_ROLL = """<?xml version="1.0"?>
<runscript name="short take-off roll">
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="8.0" dt="0.008333333333333333">
    <event name="run at take-off thrust">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="fcs/throttle-cmd-norm[0]" value="1"/>
      <set name="fcs/throttle-cmd-norm[1]" value="1"/>
      <set name="fcs/throttle-cmd-norm[2]" value="1"/>
      <set name="fcs/throttle-cmd-norm[3]" value="1"/>
      <set name="propulsion/engine[0]/malfunction/compressor-stall" value="0.3"/>
    </event>
  </run>
</runscript>
"""


def test_the_same_runscript_flown_twice_gives_identical_csv(tmp_path):
    script = tmp_path / "roll.xml"
    script.write_text(SHORT_ROLL)
    out = []
    for k in range(2):
        path = tmp_path / f"run{k}.csv"
        cli("fly", "--no-rerun", "--quiet", "--model", "tf", "--csv", str(path), "--every", "6",
            str(script),
            "--malfunction", "2:1:fuel-flow-fluctuation:1", "--malfunction", "3:2:sensor-egt:3",
            "--malfunction", "4:3:sensor-n2:7", "--seed", "7")
        out.append(path.read_text())
    assert out[0] == out[1]
    assert "fuel-flow-fluctuation=1" in out[0] and "sensor-egt=3" in out[0]
    assert "compressor-stall=0.3" in out[0]
