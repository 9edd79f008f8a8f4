"""`python -m plugin bench`: speed of the engine models on this host (medians of repeats)."""

from __future__ import annotations

import platform
import statistics
import time


def add_parser(sub) -> None:
    ap = sub.add_parser("bench", help="measure model step costs on this machine")
    ap.add_argument("--repeats", type=int, default=7, help="timed repeats (default 7)")
    ap.add_argument("--steps", type=int, default=2000, help="steps per repeat (default 2000)")
    ap.set_defaults(func=main)


def machine() -> str:
    import os
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            for ln in fh:
                if ln.startswith("model name"):
                    cpu = ln.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return (f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, "
            f"Python {platform.python_version()}")


def time_engine_steps(model, state, inp, dt: float, steps: int, repeats: int) -> list[float]:
    """Microseconds per step, one figure per repeat (transient: lever slams every 100 steps)."""
    from dataclasses import replace
    lo, hi = model.lever_range
    inputs = (replace(inp, lever=hi), replace(inp, lever=lo))
    out = []
    for _ in range(repeats):
        s = state
        t0 = time.perf_counter()
        for k in range(steps):
            s, _ = model.step(s, inputs[(k // 100) % 2], dt)
        out.append(1e6 * (time.perf_counter() - t0) / steps)
    return out


def main(args) -> int:
    from .engines import load_engine
    from .interfaces import EngineInputs
    print(f"machine: {machine()}")
    model = load_engine("gexx")
    inp = EngineInputs(lever=100.0, p2_psia=14.696, t2_degR=518.67, pamb_psia=14.696)
    state, _ = model.initial_state(inp)
    dt = model.p.native_dt_s
    time_engine_steps(model, state, inp, dt, 200, 1)   # warm-up
    us = time_engine_steps(model, state, inp, dt, args.steps, args.repeats)
    print(f"gexx aerothermo step (dt {dt} s, slams 100<->70 every 2 s): "
          f"median {statistics.median(us):.1f} us/step over {args.repeats} x {args.steps} steps "
          f"(min {min(us):.1f}, max {max(us):.1f})")
    t0 = time.perf_counter()
    model.initial_state(inp)
    print(f"gexx steady-state initialization: {1e3 * (time.perf_counter() - t0):.1f} ms")
    bench_turbofan(args)
    return 0


def bench_turbofan(args) -> None:
    """cf6-class: step cost through idle/take-off slams, balance passes and residuals."""
    import numpy as np
    from dataclasses import replace
    from .engines import load_engine
    from .interfaces import EngineInputs
    model = load_engine("cf6-class")
    dt = model.p.native_dt_s
    inp = EngineInputs(0.0, 14.696 * model.p.inlet_recovery, 518.67, 14.696)
    t0 = time.perf_counter()
    state, _ = model.initial_state(inp)
    t_init = time.perf_counter() - t0
    levers = (replace(inp, lever=1.0), replace(inp, lever=0.0))
    period = int(round(10.0 / dt))          # slam every 10 s: the run sees accelerations,
    steps = max(args.steps, 2 * period)     # decelerations and steady running
    times, passes, resid = [], [], []
    for _ in range(args.repeats):
        s = state
        t0 = time.perf_counter()
        for k in range(steps):
            s, o = model.step(s, levers[(k // period) % 2], dt)
            passes.append(o.passes)
            resid.append(o.residual_max)
        times.append(1e6 * (time.perf_counter() - t0) / steps)
    r = np.array(resid)
    pa = np.array(passes)
    print(f"cf6-class aerothermo step (dt {dt:.5f} s, slams idle<->take-off every 10 s): "
          f"median {statistics.median(times):.1f} us/step over {args.repeats} x {steps} steps "
          f"(min {min(times):.1f}, max {max(times):.1f})")
    print(f"  balance: {model.p.balance_passes} passes per step, Jacobian recomputed in "
          f"{100.0 * np.mean(pa > model.p.balance_passes):.2f} % of steps "
          f"(mean {pa.mean():.2f} cycle evaluations per step)")
    print(f"  continuity residual (max of the six, relative): median {np.median(r):.1e}, "
          f"99th percentile {np.percentile(r, 99):.1e}, max {r.max():.1e}")
    print(f"  steady-state initialization (idle, sea level): {1e3 * t_init:.0f} ms")
