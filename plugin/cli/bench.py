"""`python -m plugin bench`: costs on this host, medians of repeats measured in one run.

Stock JSBSim B747 step (its four built-in engines); a B747P frame with four plug-in engines
(JSBSim step, bridge and engines together); each engine model alone through slams.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import time
from dataclasses import replace


def add_parser(sub) -> None:
    ap = sub.add_parser("bench", help="measure step and frame costs on this machine")
    ap.add_argument("--repeats", type=int, default=5, help="timed repeats (default 5, at least 3)")
    ap.add_argument("--steps", type=int, default=2400, help="steps per repeat (default 2400)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.set_defaults(func=main)


def machine() -> str:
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


def _median_us(fn, steps: int, repeats: int) -> list[float]:
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(steps)
        out.append(1e6 * (time.perf_counter() - t0) / steps)
    return out


def engine_alone(name: str, steps: int, repeats: int,
                 model: str = "aerothermo") -> tuple[list[float], dict]:
    """µs per step of one engine through lever slams (every 10 s of simulated time)."""
    import numpy as np
    from .engines import load_engine
    from .interfaces import EngineInputs
    m = load_engine(name, model=model)
    dt = m.p.native_dt_s
    lo, hi = m.lever_range
    inp = EngineInputs(lo, 14.696 * m.p.inlet_recovery, 518.67, 14.696)
    t0 = time.perf_counter()
    s0, _ = m.initial_state(inp)
    t_init = time.perf_counter() - t0
    levers = (replace(inp, lever=hi), replace(inp, lever=lo))
    period = max(1, int(round(10.0 / dt)))
    stats = {"passes": [], "residual": []}

    def run(n):
        s = s0
        for k in range(n):
            s, o = m.step(s, levers[(k // period) % 2], dt)
            if hasattr(o, "residual_max") and o.phase == "run":
                stats["passes"].append(o.passes)
                stats["residual"].append(o.residual_max)

    run(200)
    stats = {"passes": [], "residual": []}
    us = _median_us(run, max(steps, 2 * period), repeats)
    info = {"dt_s": dt, "init_ms": 1e3 * t_init}
    if stats["passes"]:
        pa, r = np.array(stats["passes"]), np.array(stats["residual"])
        info.update(passes=int(m.p.balance_passes), refresh_pct=100.0 * float(np.mean(
            pa > m.p.balance_passes)), evaluations_per_step=float(pa.mean()),
                    residual_median=float(np.median(r)), residual_p99=float(np.percentile(r, 99)),
                    residual_max=float(r.max()))
    return us, info


def engine_regimes(name: str, repeats: int, model: str = "aerothermo") -> dict:
    """Median µs per step in each regime of one engine at its native step: a ground start from
    rest (crank, lightoff, start, run at idle), a rundown after cutoff, a windmill at 35,000 ft /
    M0.8. Each scenario is flown repeats times; a step counts towards the phase it ends in."""
    from .atmosphere import flight_condition
    from .engines import load_engine
    from .interfaces import EngineInputs
    m = load_engine(name, model=model)
    if not hasattr(m, "low"):
        return {}
    dt = m.p.native_dt_s
    lo, _ = m.lever_range
    costs: dict[str, list[float]] = {}

    def fly(inp, running, events, until):
        s, _ = m.initial_state(inp, running=running)
        per: dict[str, list[float]] = {}
        for k in range(int(until / dt)):
            t = k * dt
            for te, kv in events:
                if te <= t < te + dt:
                    inp = replace(inp, **kv)
            t0 = time.perf_counter()
            s, o = m.step(s, inp, dt)
            per.setdefault(o.phase, []).append(time.perf_counter() - t0)
        for ph, v in per.items():
            costs.setdefault(ph, []).append(statistics.median(v))

    fc = flight_condition(35000.0, 0.8, 0.0, m.p.inlet_recovery)
    sls = EngineInputs(lo, 14.696 * m.p.inlet_recovery, 518.67, 14.696)
    alt = EngineInputs(lo, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s)
    for _ in range(repeats):
        fly(replace(sls, cutoff=True, starter=True, ignition=True), False,
            [(10.0, dict(cutoff=False))], 70.0)
        fly(sls, True, [(1.0, dict(cutoff=True))], 60.0)
        fly(alt, True, [(0.5, dict(cutoff=True))], 40.0)
    return {ph: 1e6 * statistics.median(v) for ph, v in costs.items()}


def stock_b747_step(steps: int, repeats: int) -> list[float]:
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    import jsbsim
    fdm = jsbsim.FGFDMExec(None, None)
    fdm.set_debug_level(0)
    fdm.load_model("B747")
    fdm.load_ic("reset00", True)
    fdm.run_ic()
    fdm["propulsion/set-running"] = -1
    for i in range(4):
        fdm[f"fcs/throttle-cmd-norm[{i}]"] = 1.0

    def run(n):
        for _ in range(n):
            fdm.run()
    run(100)
    return _median_us(run, steps, repeats)


def plugin_frame(steps: int, repeats: int, record: bool = False,
                 model: str = "aerothermo") -> list[float]:
    """A B747P frame on the runway at take-off throttle: JSBSim step, bridge, four engines
    (and, with record, the Rerun recording at fly's default rate, to a temporary file)."""
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    import jsbsim
    from .atmosphere import engine_face
    from .bridge import Bridge
    from .engines import REPO_ROOT, load_engine
    from .fly import load_installation
    from .interfaces import EngineInputs
    inst = load_installation("B747P")
    by_type = {t: load_engine(t, model=model) for t in set(inst.engine_types)}
    models = [by_type[t] for t in inst.engine_types]     # one model per type, as fly's
    fdm = jsbsim.FGFDMExec(str(REPO_ROOT), None)
    fdm.set_debug_level(0)
    bridge = Bridge(fdm, list(inst.feed_tanks))
    fdm.load_model("B747P")
    fdm.load_ic("reset00", True)
    fdm.run_ic()
    bridge.after_load()
    dt = fdm.get_delta_t()

    from .fly import _inputs
    fc0 = bridge.flight_condition()
    p2, t2 = engine_face(fc0[0], fc0[1], fc0[2], models[0].p.inlet_recovery)
    states = [m.initial_state(EngineInputs(1.0, p2, t2, fc0[0], fc0[3]))[0] for m in models]
    recorder = None
    if record:
        import tempfile
        from pathlib import Path
        from .telemetry import Recorder
        tmp = tempfile.mkdtemp()
        recorder = Recorder(Path(tmp) / "bench.rrd", len(models))
    frame = [0]

    def run(n):            # the frame of fly's loop: flight condition once, then each engine
        for _ in range(n):
            fc = bridge.flight_condition()
            for i, m in enumerate(models):
                _, cutoff, starter, ign, _ = bridge.commands(i)
                inp = _inputs(m, fc, 1.0, cutoff, starter, ign)
                states[i], o = m.step(states[i], inp, dt)
                bridge.write(i, o, 0 if model == "aerothermo" else 1)
                bridge.burn(i, o.fuel_flow_pph / 3600.0 * dt)
            frame[0] += 1
            if recorder is not None and frame[0] % 4 == 0:
                vals = [[node.get_double_value() for node in e.outputs[:3]]
                        + [e.outputs[4].get_double_value(), e.outputs[5].get_double_value(),
                           e.outputs[7].get_double_value(), e.outputs[8].get_double_value()]
                        for e in bridge.engines]
                vg, vc, h, psi, r, _ = bridge.aircraft_state()
                recorder.frame(fdm.get_sim_time(), vals, (h, vc, psi, r, bridge.fuel_total_lbs()))
            if recorder is not None:
                recorder.cost_of_frame(fdm.get_sim_time(), 0.0)
            fdm.run()
    run(50)
    out = _median_us(run, max(200, steps // 4), repeats)
    if recorder is not None:
        recorder.close()
    return out


def main(args) -> int:
    repeats = max(3, args.repeats)
    stock = statistics.median(stock_b747_step(args.steps * 4, repeats))
    frame = statistics.median(plugin_frame(args.steps, repeats))
    frame_rec = statistics.median(plugin_frame(args.steps, repeats, record=True))
    frame_tf = statistics.median(plugin_frame(args.steps, repeats, model="tf"))
    engines = {}
    infos = {}
    for name, model in (("gexx", "aerothermo"), ("cf6-class", "aerothermo"), ("cf6-class", "tf")):
        us, info = engine_alone(name, args.steps, repeats, model)
        engines[f"{name}/{model}"] = statistics.median(us)
        if model == "aerothermo":
            infos[name] = info
    regimes = {f"{name}/{model}": engine_regimes(name, repeats, model)
               for name, model in (("gexx", "aerothermo"), ("cf6-class", "aerothermo"),
                                   ("cf6-class", "tf"))}
    result = {"machine": machine(), "repeats": repeats, "jsbsim_b747_step_us": stock,
              "engine_regime_step_us": regimes,
              "frame_us": {"aerothermo": frame, "tf": frame_tf},
              "frame_recording_us": frame_rec,
              "recording_overhead_pct": 100.0 * (frame_rec / frame - 1.0),
              "engine_step_us": engines, "engine_details": infos}
    if args.json:
        print(json.dumps(result))
    else:
        print_table(result)
    return 0


def print_table(result: dict) -> None:
    """The readable form of bench's result, with the ratios to the stock JSBSim step."""
    stock = result["jsbsim_b747_step_us"]
    frame, frame_tf = result["frame_us"]["aerothermo"], result["frame_us"]["tf"]
    frame_rec = result["frame_recording_us"]
    infos, regimes = result["engine_details"], result["engine_regime_step_us"]
    print(f"machine: {result['machine']} (medians of {result['repeats']} repeats, one run)")
    print(f"  stock JSBSim B747 step (four built-in engines): {stock:8.1f} us   1.0 x")
    print(f"  B747P frame, four cf6-class aerothermo engines: {frame:8.1f} us "
          f"{frame / stock:6.1f} x")
    print(f"  the same, recording to Rerun (30 Hz):            {frame_rec:8.1f} us "
          f"{frame_rec / stock:6.1f} x   ({result['recording_overhead_pct']:+.1f} %; the host's "
          "noise is about 10 %)")
    print(f"  B747P frame, four cf6-class TF engines:          {frame_tf:8.1f} us "
          f"{frame_tf / stock:6.1f} x")
    for k, v in result["engine_step_us"].items():
        print(f"  {k} engine step alone:{'':>{21 - len(k)}} {v:8.1f} us {v / stock:6.1f} x")
    steps = result["engine_step_us"]
    print(f"  cf6-class TF step / aerothermo step: "
          f"{100.0 * steps['cf6-class/tf'] / steps['cf6-class/aerothermo']:.1f} %")
    d = infos["cf6-class"]
    print(f"  cf6-class balance: {d['passes']} passes per step, Jacobian recomputed in "
          f"{d['refresh_pct']:.2f} % of steps ({d['evaluations_per_step']:.2f} evaluations per "
          f"step); continuity residual median {d['residual_median']:.1e}, 99th percentile "
          f"{d['residual_p99']:.1e}, max {d['residual_max']:.1e}")
    for name, per in regimes.items():
        print(f"  {name} per regime (us/step): " + ", ".join(
            f"{ph} {v:.0f}" for ph, v in sorted(per.items(), key=lambda kv: kv[0])))
    print(f"  steady-state initialization: gexx {infos['gexx']['init_ms']:.1f} ms, cf6-class "
          f"{d['init_ms']:.0f} ms")
