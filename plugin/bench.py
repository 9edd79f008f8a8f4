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
    return 0
