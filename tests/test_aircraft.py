"""B747P, derived from the jsbsim package's B747: regenerates identically, loads in real JSBSim,
and its external engine forces move it as the stock engines' thrust moves the stock B747."""

from __future__ import annotations

import subprocess
import sys

import jsbsim
import pytest

from conftest import ROOT

pytestmark = pytest.mark.slow          # flies JSBSim (the integration part)

RATE_HZ = 120


def test_generator_is_deterministic(tmp_path):
    before = (ROOT / "aircraft" / "B747P" / "B747P.xml").read_text()
    proc = subprocess.run([sys.executable, str(ROOT / "scripts" / "make_b747p.py")], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert (ROOT / "aircraft" / "B747P" / "B747P.xml").read_text() == before
    assert "<engine" not in before and before.count('<force name="engine') == 4


def fdm_for(model: str):
    fdm = jsbsim.FGFDMExec(str(ROOT) if model == "B747P" else None, None)
    fdm.set_debug_level(0)
    if model == "B747P":
        fdm.set_aircraft_path("aircraft")
    assert fdm.load_model(model)
    assert fdm.load_ic("reset00", True)
    assert fdm.run_ic()
    return fdm


def test_external_forces_replay_the_stock_take_off_roll():
    stock = fdm_for("B747")
    plug = fdm_for("B747P")
    stock["propulsion/set-running"] = -1
    for i in range(4):
        stock[f"fcs/throttle-cmd-norm[{i}]"] = 1.0
    for _ in range(30 * RATE_HZ):
        stock.run()
        for i in range(4):     # the stock engines' thrust, applied at the same places
            plug[f"external_reactions/engine{i}/magnitude"] = stock[
                f"propulsion/engine[{i}]/thrust-lbs"]
        plug.run()
    v_stock, v_plug = stock["velocities/vg-fps"], plug["velocities/vg-fps"]
    assert v_stock > 250.0
    assert v_plug == pytest.approx(v_stock, rel=0.02)
    assert abs(plug["velocities/r-rad_sec"]) < 1e-3          # symmetric thrust: no yaw


def test_one_outboard_engine_yaws_toward_the_dead_side():
    plug = fdm_for("B747P")
    for _ in range(20 * RATE_HZ):
        for i, f in enumerate((0.0, 50000.0, 50000.0, 50000.0)):   # engine 0 (left outboard) out
            plug[f"external_reactions/engine{i}/magnitude"] = f
        plug.run()
    assert plug["velocities/vg-fps"] > 100.0
    assert plug["velocities/r-rad_sec"] < -1e-4               # nose left: toward engine 0
