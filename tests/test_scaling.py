"""Flow scaling: a copy of gexx at 10 times the flow gives 10 times the thrust and fuel flow, the
same speeds and temperatures; a rated-thrust copy reaches its rating."""

from __future__ import annotations

import pytest

from plugin.atmosphere import flight_condition
from plugin.engines import load_engine
from plugin.interfaces import engine_inputs, with_lever


def write_scaled(folder, **keys):
    folder.mkdir()
    body = "".join(f"{k} = {v!r}\n".replace("'", '"') for k, v in keys.items())
    (folder / "engine.toml").write_text('kind = "scaled"\nname = "test copy"\nbase = "gexx"\n' + body)
    return folder


@pytest.fixture(scope="module")
def x10(tmp_path_factory):
    return load_engine(write_scaled(tmp_path_factory.mktemp("eng") / "gexx-x10", flow_factor=10.0))


@pytest.mark.parametrize("alt,mach,pla", [(0.0, 0.0, 100.0), (0.0, 0.0, 70.0),
                                          (20000.0, 0.6, 85.0), (35000.0, 0.8, 100.0)])
def test_ten_times_the_flow(gexx, x10, alt, mach, pla):
    fc = flight_condition(alt, mach)
    inp = engine_inputs(pla, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s)
    _, a = gexx.initial_state(inp)
    _, b = x10.initial_state(inp)
    assert b.thrust_lbf == pytest.approx(10.0 * a.thrust_lbf, rel=0.005)
    assert b.wf_pph == pytest.approx(10.0 * a.wf_pph, rel=0.005)
    assert b.w2_lbm_s == pytest.approx(10.0 * a.w2_lbm_s, rel=0.005)
    assert b.a8_in2 == pytest.approx(10.0 * a.a8_in2, rel=0.005)
    for name in ("n_rpm", "t3_degR", "t4_degR", "t41_degR", "t5_degR", "p3_psia"):
        assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-4), name


def test_bigger_engine_spools_slower_by_the_documented_rule(gexx, x10):
    """Inertia ~ k^1.5 at constant rpm: the initial deceleration rate after a slam is sqrt(k) lower."""
    inp = engine_inputs(100.0, 14.696, 518.67, 14.696)
    out = []
    for m in (gexx, x10):
        s, _ = m.initial_state(inp)
        for _ in range(3):
            s, o = m.step(s, with_lever(inp, 70.0), 0.02)
        out.append(o.ndot_rpm_s)
    assert out[0] < 0 and out[1] < 0
    assert out[0] / out[1] == pytest.approx(10.0 ** 0.5, rel=0.05)


def test_rated_thrust_sets_the_factor(tmp_path):
    m = load_engine(write_scaled(tmp_path / "gexx-big", rated_thrust_lbf=58000.0))
    _, o = m.initial_state(engine_inputs(100.0, 14.696, 518.67, 14.696))
    assert o.thrust_lbf == pytest.approx(58000.0, rel=1e-3)
    assert m.p.scaling.flow_factor == pytest.approx(58000.0 / 2100.0, rel=0.02)


def test_shipped_stand_in_reaches_its_rating():
    m = load_engine("gexx-58k")
    _, o = m.initial_state(engine_inputs(100.0, 14.696, 518.67, 14.696))
    assert o.thrust_lbf == pytest.approx(58000.0, rel=1e-3)
