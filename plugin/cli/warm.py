"""Compiling every kernel at once (plugin/jit.py): what the command line does, before its
command, when the disk cache does not hold them all, so that a later command of any kind only
loads them. Each engine model is stepped through the regimes whose kernels differ: running, a
start from rest, a windmill (GEXX: also the seed's TIME0 balance)."""

from __future__ import annotations

import time

from ..atmosphere import flight_condition
from ..engines import load_engine
from ..interfaces import engine_inputs, with_command
from ..units import P_SL_PSIA, T_SL_DEGR

MODELS = (("gexx", "aerothermo"), ("cf6-class", "aerothermo"), ("cf6-class", "tf"))


def compile_all() -> float:
    """Step every model through its regimes once (a few steps each). Seconds taken."""
    t0 = time.perf_counter()
    for name, model in MODELS:
        m = load_engine(name, model=model)
        dt = m.p.native_dt_s
        lo, hi = m.lever_range
        sls = engine_inputs(hi, P_SL_PSIA * m.p.inlet_recovery, T_SL_DEGR, P_SL_PSIA)
        s, _ = m.initial_state(sls)
        for _ in range(3):
            s, _ = m.step(s, sls, dt)
        if m.capabilities.time0:
            s, _ = m.time0_state(sls)
            m.step(s, sls, dt)
        start = with_command(sls, lever=lo, cutoff=True, starter=True, ignition=True)
        s, _ = m.initial_state(start, running=False)
        for k in range(6):
            s, _ = m.step(s, start if k < 3 else with_command(start, cutoff=False), dt)
        fc = flight_condition(20000.0, 0.7, 0.0, m.p.inlet_recovery)
        aloft = engine_inputs(lo, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach,
                              cutoff=True, on_ground=False)
        s, _ = m.initial_state(aloft, running=False)
        for _ in range(3):
            s, _ = m.step(s, aloft, dt)
    return time.perf_counter() - t0
