"""One engine stepped through a scripted sequence of commands, for the report's tests."""

from __future__ import annotations

from ..atmosphere import flight_condition
from ..interfaces import EngineInputs, engine_inputs, outputs, with_command


def inputs_at(model, alt_ft: float, mach: float, lever: float, disa_degR: float = 0.0,
              **kw) -> EngineInputs:
    """The engine's inputs at a flight condition: on the ground (ground idle) at Mach 0, in the
    air (flight idle) otherwise, unless on_ground is given."""
    fc = flight_condition(alt_ft, mach, disa_degR, model.p.inlet_recovery)
    kw.setdefault("on_ground", mach == 0.0)
    return engine_inputs(lever, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach, **kw)


def apply(inp: EngineInputs, kv: dict) -> EngineInputs:
    """inp with an event's fields: command fields (lever, starter, ignition, cutoff) and the
    start-air duct pressure (start_air_psia)."""
    if "start_air_psia" in kv:
        kv = dict(kv)
        inp = inp._replace(supply=inp.supply._replace(start_air_psia=kv.pop("start_air_psia")))
    return with_command(inp, **kv) if kv else inp


def fly(model, inp: EngineInputs, events: list[tuple[float, dict]], until_s: float,
        running: bool = True, dt_s: float | None = None) -> list[tuple[float, object]]:
    """[(t, EngineOutputs)] from t = 0 (the initial state) to until_s; events (t, fields, see
    apply) apply from the first step starting at or after t - dt/2 (as the engine command line does)."""
    dt = dt_s or model.p.native_dt_s
    pending = sorted(events, key=lambda e: e[0])
    while pending and pending[0][0] - dt / 2 <= 0.0:
        inp = apply(inp, pending.pop(0)[1])
    s, d = model.initial_state(inp, running=running)
    rows = [(0.0, outputs(d))]
    n = int(round(until_s / dt))
    for k in range(1, n + 1):
        t0 = (k - 1) * dt
        while pending and pending[0][0] - dt / 2 <= t0 + 1e-12:
            inp = apply(inp, pending.pop(0)[1])
        s, d = model.step(s, inp, dt)
        rows.append((k * dt, outputs(d)))
    return rows


def first_time(rows, pred, after_s: float = 0.0) -> float | None:
    """The first time at or after after_s where pred(outputs) holds."""
    return next((t for t, o in rows if t >= after_s and pred(o)), None)


def degC(t_degR: float) -> float:
    return t_degR / 1.8 - 273.15
