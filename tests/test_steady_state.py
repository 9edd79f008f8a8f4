"""Steady state anywhere: initialized directly at flight conditions, hot and cold days and three
lever positions, the engine does not drift on its first step, and mass and power balances close."""

from __future__ import annotations

import pytest

from plugin.atmosphere import flight_condition
from plugin.interfaces import engine_inputs
from plugin.units import S_PER_H

CONDITIONS = [(0.0, 0.0), (20000.0, 0.6), (35000.0, 0.8)]
DAYS = [-30.0, 0.0, 30.0]
LEVERS = [70.0, 85.0, 100.0]


def inputs(alt, mach, disa, pla, bleed=0.0):
    fc = flight_condition(alt, mach, disa)
    return engine_inputs(pla, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach,
                         bleed_frac=bleed)


@pytest.mark.parametrize("alt,mach", CONDITIONS)
@pytest.mark.parametrize("disa", DAYS)
@pytest.mark.parametrize("pla", LEVERS)
def test_balanced_start(gexx, alt, mach, disa, pla):
    inp, msgs = gexx.clamp_inputs(inputs(alt, mach, disa, pla))
    assert not msgs
    s0, o0 = gexx.initial_state(inp)
    s1, o1 = gexx.step(s0, inp, gexx.p.native_dt_s)
    assert abs(o1.ndot_rpm_s) < 1.0
    # the control holds its demands: corrected speed = PLA, P3/P2 = scheduled demand
    assert o0.pnrm_pct == pytest.approx(pla, abs=1e-3)
    assert abs(s1.wf_pph - s0.wf_pph) / s0.wf_pph < 1e-5
    # mass: nozzle flow (from the nozzle's own balance) = inlet - bleed + fuel
    w_in = o0.w2_lbm_s - o0.bleed_lbm_s + o0.wf_pph / S_PER_H
    assert o0.w7_lbm_s == pytest.approx(w_in, rel=1e-3)
    # power: turbine = compressor + accessory load
    assert o0.pw_turbine_btu_s == pytest.approx(o0.pw_compressor_btu_s + o0.pw_accessory_btu_s,
                                                rel=1e-3)
    # net thrust is positive and below gross thrust by the ram drag
    assert 0.0 < o0.thrust_lbf < o0.thrust_gross_lbf + 1e-9
    assert o0.ram_drag_lbf == pytest.approx(o0.w2_lbm_s * inp.flight.v0_ft_s / 32.174)


def test_bleed_is_a_fraction_of_compressor_flow(gexx):
    inp = inputs(0.0, 0.0, 0.0, 100.0, bleed=0.05)
    s0, o0 = gexx.initial_state(inp)
    assert o0.bleed_lbm_s == pytest.approx(0.05 * o0.w2_lbm_s)
    assert o0.w7_lbm_s == pytest.approx(o0.w2_lbm_s * 0.95 + o0.wf_pph / S_PER_H, rel=1e-3)
    _, o1 = gexx.step(s0, inp, 0.02)
    assert abs(o1.ndot_rpm_s) < 1.0
    # held at the same corrected speed and P3/P2 by the control, bleed costs fuel, turbine
    # temperature and specific fuel consumption
    _, clean = gexx.initial_state(inputs(0.0, 0.0, 0.0, 100.0))
    assert o0.wf_pph > clean.wf_pph
    assert o0.t41_degR > clean.t41_degR
    assert o0.wf_pph / o0.thrust_lbf > clean.wf_pph / clean.thrust_lbf


def test_thrust_lapse_and_plausible_sls_figures(gexx):
    _, sls = gexx.initial_state(inputs(0.0, 0.0, 0.0, 100.0))
    _, cruise = gexx.initial_state(inputs(35000.0, 0.8, 0.0, 100.0))
    # SLS: a 39 lb/s, PR 6.2 turbojet at a 1460 F turbine inlet: about 2,100 lbf at TSFC 0.83
    assert 1900.0 < sls.thrust_lbf < 2300.0
    assert 0.75 < sls.wf_pph / sls.thrust_lbf < 0.95
    # thrust falls with altitude, TSFC rises with flight speed
    assert cruise.thrust_lbf < 0.4 * sls.thrust_lbf
    assert cruise.wf_pph / cruise.thrust_lbf > sls.wf_pph / sls.thrust_lbf


@pytest.mark.parametrize("name", ["gexx", "cf6-class"])
def test_models_never_raise_on_physics(name):
    """Abrupt or impossible engine-face conditions: the model holds or flags, never raises; after
    a reposition (face and ambient pressure jump together) and back it recovers."""
    import math
    from plugin.engines import load_engine
    m = load_engine(name)
    inp = engine_inputs(m.lever_range[1], 14.696, 518.67, 14.696)
    s0, _ = m.initial_state(inp)
    rated = 2100.0 if name == "gexx" else 58000.0
    for case in (dict(p2_psia=3.0, pamb_psia=3.0), dict(p2_psia=3.0), dict(pamb_psia=30.0),
                 dict(t2_degR=390.0)):
        s = s0
        for _ in range(100):
            s, o = m.step(s, inp._replace(flight=inp.flight._replace(**case)), m.p.native_dt_s)
        for f in o._fields:
            v = getattr(o, f)
            assert isinstance(v, (int, float, str, bool)), (case, f)
            assert not isinstance(v, float) or math.isfinite(v), (case, f)
        if case == dict(p2_psia=3.0, pamb_psia=3.0):
            for _ in range(int(40.0 / m.p.native_dt_s)):
                s, o = m.step(s, inp, m.p.native_dt_s)
            assert not o.off_map
            assert o.thrust_lbf == pytest.approx(rated, rel=0.02)
