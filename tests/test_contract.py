"""The engine contract of plugin/interfaces.py, held by every engine model the loader builds:
the protocol's members, declared capabilities that match what the model does, and the common
outputs record built from any model's detail."""

from __future__ import annotations

import pytest

from plugin.engines import load_engine
from plugin.interfaces import (PHASE_CODES, Capabilities, EngineModel, EngineOutputs,
                               engine_inputs, outputs)

MODELS = [("gexx", "aerothermo"), ("gexx-58k", "aerothermo"), ("cf6-class", "aerothermo"),
          ("cf6-class", "tf")]


@pytest.fixture(scope="module", params=MODELS, ids=[f"{e}-{m}" for e, m in MODELS])
def model(request):
    name, kind = request.param
    return load_engine(name, model=kind)


def test_every_model_satisfies_the_protocol(model):
    assert isinstance(model, EngineModel)
    assert isinstance(model.capabilities, Capabilities)
    assert model.running_model.capabilities.low_speed is False      # the model above idle
    assert model.capabilities.low_speed and model.capabilities.model_switch


def test_common_outputs_from_any_model(model):
    lo, _ = model.lever_range
    inp = engine_inputs(lo, 14.696 * model.p.inlet_recovery, 518.67, 14.696)
    s, d = model.initial_state(inp)
    o = outputs(d)
    assert isinstance(o, EngineOutputs) and o.detail is d
    assert o.phase == "run" and o.phase_code == PHASE_CODES["run"] and o.lit
    assert o.thrust_lbf > 0 and o.fuel_flow_pph > 0 and o.p3_psia > 14.696
    _, d2 = model.step(s, inp, model.p.native_dt_s)
    assert outputs(d2).n2_pct == pytest.approx(o.n2_pct, rel=1e-3)   # balanced: it stays


def test_capabilities_say_what_the_model_does(model):
    caps = model.capabilities
    inp = engine_inputs(model.lever_range[0], 14.696 * model.p.inlet_recovery, 518.67, 14.696)
    if caps.time0:
        model.time0_state(inp)
    else:
        with pytest.raises(TypeError):
            model.time0_state(inp)
    assert caps.offtake == model.kind.startswith("turbofan")       # gexx: a fixed accessory load
    _, d = model.initial_state(inp)
    assert hasattr(d, "residual_max") == caps.balance_stats
