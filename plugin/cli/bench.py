"""`python -m plugin bench`: costs on this host, medians of repeats measured in one run.

Stock JSBSim B747 step (its four built-in engines); the B747P frame that `fly` flies
(plugin/app.py: bridge, four plug-in engines, the rest, JSBSim's step), split per layer; each
engine model alone through slams and in each regime below idle.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import time

from ..interfaces import engine_inputs, with_command, with_lever
from .common import positive_float, positive_int
from ..units import P_SL_PSIA, T_SL_DEGR


def add_parser(sub) -> None:
    ap = sub.add_parser("bench", help="measure step and frame costs on this machine")
    ap.add_argument("--repeats", type=positive_int("--repeats"), default=5,
                    help="timed repeats (default 5, at least 3)")
    ap.add_argument("--steps", type=positive_int("--steps"), default=2400,
                    help="steps per repeat (default 2400)")
    ap.add_argument("--regime-s", type=positive_float("--regime-s"), default=1.0,
                    dest="regime_scale",
                    help="scale of the regime scenarios' durations (default 1: a 70 s start, "
                         "a 60 s rundown, a 40 s windmill; smaller for a quick check)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--no-startup", action="store_true", dest="no_startup",
                    help="leave out the start-up figures (a first run's compile into a fresh "
                         "cache, about a minute, and a later run's load)")
    ap.add_argument("--no-main-job", action="store_true", dest="no_main_job",
                    help="leave out the main job's real-time factor (it flies the README's "
                         "main job, about 40 s)")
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
    from ..engines import load_engine
    m = load_engine(name, model=model)
    dt = m.p.native_dt_s
    lo, hi = m.lever_range
    inp = engine_inputs(lo, P_SL_PSIA * m.p.inlet_recovery, T_SL_DEGR, P_SL_PSIA)
    t0 = time.perf_counter()
    s0, _ = m.initial_state(inp)
    t_init = time.perf_counter() - t0
    levers = (with_lever(inp, hi), with_lever(inp, lo))
    stats_ok = m.capabilities.balance_stats
    period = max(1, int(round(10.0 / dt)))
    stats = {"passes": [], "residual": []}

    def run(n):
        s = s0
        for k in range(n):
            s, o = m.step(s, levers[(k // period) % 2], dt)
            if stats_ok and o.phase == "run":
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


# each model's compiled step: (module, kernel name), as the model's step calls it
STEP_KERNELS = {("gexx", "aerothermo"): ("plugin.cycle.turbojet_kernel", "step"),
                ("cf6-class", "aerothermo"): ("plugin.cycle.turbofan_kernel", "run_step"),
                ("cf6-class", "tf"): ("plugin.tf.model", "tf_step")}


def kernel_alone(name: str, steps: int, repeats: int, model: str = "aerothermo") -> list[float]:
    """µs per call of the model's compiled step kernel alone, called from compiled code with the
    arguments of one real step (steady at the take-off lever, sea level static, the EEC due):
    what the step costs without the interpreter around it (the wrapper, its records, the
    full-range logic). Empty with NUMBA_DISABLE_JIT."""
    import importlib
    import numba
    from .. import jit
    from ..engines import load_engine
    if not jit.compiled():
        return []
    mod_name, attr = STEP_KERNELS[(name, model)]
    mod = importlib.import_module(mod_name)
    kern = getattr(mod, attr)
    m = load_engine(name, model=model)
    inp = engine_inputs(m.lever_range[1], P_SL_PSIA * m.p.inlet_recovery, T_SL_DEGR, P_SL_PSIA)
    s, _ = m.initial_state(inp)
    seen = []

    def record(*a):
        seen.append(a)
        return kern(*a)
    setattr(mod, attr, record)
    try:
        m.step(s, inp, m.p.native_dt_s)
    finally:
        setattr(mod, attr, kern)
    args = seen[0]

    @numba.njit
    def loop(n, a):
        for _ in range(n):
            kern(*a)
    loop(1, args)
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        loop(steps, args)
        out.append(1e6 * (time.perf_counter() - t0) / steps)
    return out


def engine_regimes(name: str, repeats: int, model: str = "aerothermo",
                   scale: float = 1.0) -> dict:
    """Median µs per step in each regime of one engine at its native step: a ground start from
    rest (crank, lightoff, start, run at idle), a rundown after cutoff, a windmill at 35,000 ft /
    M0.8. Each scenario is flown repeats times; a step counts towards the phase it ends in."""
    from ..atmosphere import flight_condition
    from ..engines import load_engine
    m = load_engine(name, model=model)
    if not m.capabilities.low_speed:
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
                    inp = with_command(inp, **kv)
            t0 = time.perf_counter()
            s, o = m.step(s, inp, dt)
            per.setdefault(o.phase, []).append(time.perf_counter() - t0)
        for ph, v in per.items():
            costs.setdefault(ph, []).append(statistics.median(v))

    fc = flight_condition(35000.0, 0.8, 0.0, m.p.inlet_recovery)
    sls = engine_inputs(lo, P_SL_PSIA * m.p.inlet_recovery, T_SL_DEGR, P_SL_PSIA)
    alt = engine_inputs(lo, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach)
    k = max(0.05, scale)
    for _ in range(repeats):
        fly(with_command(sls, cutoff=True, starter=True, ignition=True), False,
            [(10.0 * k, dict(cutoff=False))], 70.0 * k)
        fly(sls, True, [(1.0, dict(cutoff=True))], max(2.0, 60.0 * k))
        fly(alt, True, [(0.5, dict(cutoff=True))], max(2.0, 40.0 * k))
    return {ph: 1e6 * statistics.median(v) for ph, v in costs.items()}


def stock_b747_step(steps: int, repeats: int) -> list[float]:
    from ..bridge import stock_b747
    fdm = stock_b747(1.0)

    def run(n):
        for _ in range(n):
            fdm.run()
    run(100)
    return _median_us(run, steps, repeats)


BENCH_SCRIPT = """<?xml version="1.0"?>
<runscript name="bench: B747P on the runway at take-off throttle">
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="100000.0" dt="0.008333333333333333">
    <event name="engines">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="fcs/throttle-cmd-norm[0]" value="1"/>
      <set name="fcs/throttle-cmd-norm[1]" value="1"/>
      <set name="fcs/throttle-cmd-norm[2]" value="1"/>
      <set name="fcs/throttle-cmd-norm[3]" value="1"/>
    </event>
  </run>
</runscript>
"""
LAYERS = ("bridge_s", "engines_s", "rest_s", "jsbsim_s")


# a set of active malfunctions, one of each kind of work per engine: a health change on the
# model (hpc-deterioration), per-frame noise on the fuel (fuel-flow-fluctuation), a failed sensor
# feeding the EEC (sensor-egt stuck) with an oil fault, and the fire detection (engine-fire)
BENCH_MALFUNCTIONS = ((0, "hpc-deterioration", 0.5), (1, "fuel-flow-fluctuation", 0.5),
                      (2, "sensor-egt", 2.0), (2, "oil-filter-clog", 0.5), (3, "engine-fire", 0.3))


def plugin_frame(steps: int, repeats: int, record: bool = False,
                 model: str = "aerothermo",
                 malfunctions: tuple = ()) -> tuple[list[float], dict]:
    """fly's own frame (plugin/app.py) for the B747P on the runway at take-off throttle, with
    the recording at fly's default rate to a temporary file when `record`, and these
    malfunctions (engine, id, value) active from the start: µs per frame of each repeat, and the
    median µs per frame of each layer over all timed frames."""
    import tempfile
    from pathlib import Path
    from ..app import Flight, FlightOptions
    from ..malfunctions import insert
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "bench.xml"
        script.write_text(BENCH_SCRIPT)
        flight = Flight.open(script, FlightOptions(
            model=model, report=lambda m: None, warn=lambda m: None,
            malfunctions=tuple((0.0, insert(i, mid, v)) for i, mid, v in malfunctions)))
        if record:
            from ..telemetry import RecordingSink
            flight.add_sink(RecordingSink(Path(tmp) / "bench.rrd", flight.prop.n))

        def run(n):
            for _ in range(n):
                flight.frame()
        run(50)
        flight.cost_stats.reset()
        out = _median_us(run, max(200, steps // 4), repeats)
        layers = {k[:-2]: 1e6 * flight.cost_stats.percentile_s(k, 50.0) for k in LAYERS}
        flight.close()
    return out, layers


# the instructor's link under a flood: a second process sends, as fast as it can, random bytes,
# truncated and corrupted MAVLink frames and well-formed commands that must be refused
FLOODER = r"""
import math, random, socket, sys
from plugin.instructor import dialect
mod = dialect()
mav = mod.MAVLink(None, 254, 190)
good = [mod.MAVLink_command_long_message(1, 1, 31050, 0, 7, 26, 1, 1, 0, 0, 0),
        mod.MAVLink_command_long_message(1, 1, 31050, 0, 1, 26, 1, math.nan, 0, 0, 0),
        mod.MAVLink_command_long_message(1, 1, 420, 0, 101, 1, 9, 0, 0, 0, 0),
        mod.MAVLink_command_long_message(1, 1, 4242, 0, 0, 0, 0, 0, 0, 0, 0)]
frames = [bytes(m.pack(mav)) for m in good]
rnd = random.Random(1)
junk = [bytes(rnd.randrange(256) for _ in range(rnd.randrange(1, 300))) for _ in range(200)]
bad = [f[:rnd.randrange(1, len(f))] for f in frames] + [
    f[:12] + bytes([f[12] ^ 0x55]) + f[13:] for f in frames]
mix = junk + bad + frames * 10
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
dest = ("127.0.0.1", int(sys.argv[1]))
sys.stdout.write("flooding\n"); sys.stdout.flush()
k = 0
while True:
    try:
        s.sendto(mix[k % len(mix)], dest)
    except OSError:
        pass
    k += 1
"""


def link_frame(steps: int, repeats: int, model: str, flood: bool) -> tuple[list[float], dict]:
    """fly's frame with the instructor's endpoint open and one station listening to its streams
    (heartbeat, ENGINE_INDICATION 4 Hz, EFI_STATUS 1 Hz per engine), idle or under a flood from
    a second process: µs per frame of each repeat and the median µs of each layer."""
    import subprocess
    import sys
    import tempfile
    from pathlib import Path
    from ..app import Flight, FlightOptions
    from ..instructor import Client
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "bench.xml"
        script.write_text(BENCH_SCRIPT)
        flight = Flight.open(script, FlightOptions(model=model, report=lambda m: None,
                                                   warn=lambda m: None,
                                                   instructor="udpin:127.0.0.1:0"))
        station = Client(f"udpout:127.0.0.1:{flight.link.port}")
        station.heartbeat()
        flooder = None
        if flood:
            flooder = subprocess.Popen([sys.executable, "-c", FLOODER, str(flight.link.port)],
                                       stdout=subprocess.PIPE, text=True)
            flooder.stdout.readline()

        def run(n):
            for _ in range(n):
                flight.frame()
        try:
            run(50)
            flight.cost_stats.reset()
            out = _median_us(run, max(200, steps // 4), repeats)
        finally:
            if flooder is not None:
                flooder.kill()
                flooder.wait()
        layers = {k[:-2]: 1e6 * flight.cost_stats.percentile_s(k, 50.0)
                  for k in LAYERS + ("link_s",)}
        layers["datagrams"] = flight.link.counters.datagrams
        layers["refused"] = flight.link.counters.refused
        flight.close()
        station.close()
    return out, layers


class _Held:
    """A stand-in engine for timing the systems alone: its step returns one precomputed
    detail record (the cf6-class at take-off), so what is timed around it is the systems'
    and the installed engine's own work."""

    def __init__(self, model, d) -> None:
        self.m, self.d = model, d

    def lever_from_throttle(self, t):
        return self.m.lever_from_throttle(t)

    def step(self, state, inp, dt):
        return state, self.d


def systems_cost(steps: int, repeats: int) -> dict:
    """µs per frame of the systems and indications of four cf6-class engines (the installed
    engine's work less the model step), each repeat's; and of the held model's own call."""
    from ..atmosphere import engine_face
    from ..engines import load_engine, systems_folder
    from ..installed import InstalledEngine, load_systems
    from ..interfaces import AircraftSide, Controls, engine_inputs, outputs
    m = load_engine("cf6-class")
    p2, t2 = engine_face(14.696, 518.67, 0.0, m.p.inlet_recovery)
    inp = engine_inputs(1.0, p2, t2, 14.696)
    s, d = m.initial_state(inp)
    o = outputs(d)
    held = _Held(m, d)
    eng = InstalledEngine(load_systems(systems_folder("cf6-class"), m))
    side = AircraftSide(on_ground=True)
    c = Controls(1.0)
    states = [eng.initial_state(o, inp, side, True) for _ in range(4)]
    dt = 1.0 / 120.0

    def run(n):
        for _ in range(n):
            for k in range(4):
                _, states[k], _, _, _ = eng.step(held, s, states[k], inp, c, o, side, 40.0, dt)

    def bare(n):
        for _ in range(n):
            for _k in range(4):
                held.step(s, inp, dt)
                outputs(d)
    us = _median_us(run, steps, repeats)
    base = _median_us(bare, steps, repeats)
    return {"four_engines_us": statistics.median(us), "model_call_us": statistics.median(base),
            "systems_us": statistics.median(us) - statistics.median(base)}


MAIN_JOB = "b747p_cold_start_takeoff.xml"     # the README's main job (scripts/dev.py run)


def _main_job():
    """The main job's runscript in a source checkout (an installed package has no scripts/)."""
    from ..paths import source_root
    root = source_root()
    return None if root is None else root / "scripts" / MAIN_JOB


def main_job_realtime() -> dict:
    """The README's main job flown as `fly` flies it (recording to Rerun at its default rate, to
    a temporary file): simulated seconds, wall seconds and their ratio."""
    import tempfile
    from pathlib import Path
    from ..app import Flight, FlightOptions
    from ..telemetry import RecordingSink
    script = _main_job()
    if script is None:
        return {}
    with tempfile.TemporaryDirectory() as tmp:
        flight = Flight.open(script, FlightOptions(report=lambda m: None, warn=lambda m: None))
        flight.add_sink(RecordingSink(Path(tmp) / "main.rrd", flight.prop.n))
        t0 = time.perf_counter()
        flight.run()
        wall = time.perf_counter() - t0
        sim = flight.t_s
        flight.close()
    return {"sim_s": sim, "wall_s": wall, "realtime_factor": sim / wall}


def startup() -> dict:
    """Seconds from the command to the main job's first frame (`fly`'s "flying" line): with a
    fresh kernel cache (NUMBA_CACHE_DIR: everything compiled, the first run on a machine) and
    again with that cache filled (a later run)."""
    import re
    import subprocess
    import sys
    import tempfile
    from pathlib import Path
    script = _main_job()
    if script is None:
        return {}
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"))
        for key in ("first_run_s", "later_run_s"):
            t0 = time.perf_counter()
            proc = subprocess.Popen([sys.executable, "-m", "plugin", "fly", str(script),
                                     "--no-rerun"], cwd=tmp, env=env, stdout=subprocess.DEVNULL,
                                    stderr=subprocess.PIPE, text=True)
            said = False
            try:
                for line in proc.stderr:
                    said = said or "compiling the engine kernels" in line
                    m = re.search(r"flying: first frame ([0-9.]+) s", line)
                    if m:
                        out[key] = float(m.group(1))
                        out[key.replace("_s", "_wall_s")] = time.perf_counter() - t0
                        break
            finally:
                proc.kill()
                proc.wait()
            out[key.replace("_s", "_said_compiling")] = said
    return out


def main(args) -> int:
    repeats = max(3, args.repeats)
    stock = statistics.median(stock_b747_step(args.steps * 4, repeats))
    us_at, layers_at = plugin_frame(args.steps, repeats)
    us_rec, _ = plugin_frame(args.steps, repeats, record=True)
    us_tf, layers_tf = plugin_frame(args.steps, repeats, model="tf")
    us_mf, layers_mf = plugin_frame(args.steps, repeats, malfunctions=BENCH_MALFUNCTIONS)
    frame, frame_rec, frame_tf = (statistics.median(v) for v in (us_at, us_rec, us_tf))
    link = {}
    for model in ("aerothermo", "tf"):
        for flood in (False, True):
            us, lay = link_frame(args.steps, repeats, model, flood)
            link[f"{model}/{'flood' if flood else 'idle'}"] = {"frame_us": statistics.median(us),
                                                               "layers_us": lay}
    engines = {}
    kernels = {}
    infos = {}
    for name, model in (("gexx", "aerothermo"), ("cf6-class", "aerothermo"), ("cf6-class", "tf")):
        us, info = engine_alone(name, args.steps, repeats, model)
        engines[f"{name}/{model}"] = statistics.median(us)
        k = kernel_alone(name, args.steps, repeats, model)
        if k:
            kernels[f"{name}/{model}"] = statistics.median(k)
        if model == "aerothermo":
            infos[name] = info
    regimes = {f"{name}/{model}": engine_regimes(name, repeats, model, args.regime_scale)
               for name, model in (("gexx", "aerothermo"), ("cf6-class", "aerothermo"),
                                   ("cf6-class", "tf"))}
    result = {"machine": machine(), "repeats": repeats, "jsbsim_b747_step_us": stock,
              "engine_regime_step_us": regimes,
              "frame_us": {"aerothermo": frame, "tf": frame_tf},
              "frame_layers_us": {"aerothermo": layers_at, "tf": layers_tf},
              "frame_recording_us": frame_rec,
              "frame_malfunctions_us": statistics.median(us_mf),
              "frame_malfunctions_layers_us": layers_mf,
              "instructor_link": link,
              "malfunctions": [list(m) for m in BENCH_MALFUNCTIONS],
              "recording_overhead_pct": 100.0 * (frame_rec / frame - 1.0),
              "engine_step_us": engines, "engine_details": infos,
              "engine_kernel_us": kernels,
              "systems_four_engines_us": systems_cost(args.steps, repeats)}
    if not args.no_main_job:
        result["main_job"] = main_job_realtime()
    if not args.no_startup:
        result["startup"] = startup()
    if args.json:
        print(json.dumps(result))
    else:
        print_table(result)
    return 0


def print_table(result: dict) -> None:
    """The readable form of bench's result: every figure with its ratio to the stock JSBSim
    B747 step measured in the same run."""
    stock = result["jsbsim_b747_step_us"]

    def x(v: float) -> str:
        return f"{v:8.1f} us {v / stock:6.1f} x"
    frame, frame_tf = result["frame_us"]["aerothermo"], result["frame_us"]["tf"]
    frame_rec = result["frame_recording_us"]
    infos, regimes = result["engine_details"], result["engine_regime_step_us"]
    print(f"machine: {result['machine']} (medians of {result['repeats']} repeats, one run; "
          "x: the ratio to the stock JSBSim step below)")
    print(f"  stock JSBSim B747 step (four built-in engines):  {x(stock)}")
    print(f"  B747P frame, four cf6-class aerothermo engines:  {x(frame)}")
    for model, lay in result["frame_layers_us"].items():
        own = lay["bridge"] + lay["engines"] + lay["rest"]
        print(f"    {model:10s} the plug-in's frame without JSBSim's step (bridge {lay['bridge']:.1f}"
              f" + engines {lay['engines']:.1f} + rest {lay['rest']:.1f}, layer medians): "
              f"{x(own)}; JSBSim's step in the frame {lay['jsbsim']:.1f} us")
    print(f"  the same, recording to Rerun (30 Hz):            {x(frame_rec)}   "
          f"({result['recording_overhead_pct']:+.1f} %; the host's noise is about 10 %)")
    print(f"  B747P frame, four cf6-class TF engines:          {x(frame_tf)}")
    fm = result["frame_malfunctions_us"]
    lm, la = result["frame_malfunctions_layers_us"], result["frame_layers_us"]["aerothermo"]
    print(f"  aerothermo frame with malfunctions active:       {x(fm)}"
          f"   ({fm - frame:+.1f} us; engines layer {lm['engines'] - la['engines']:+.1f} us: "
          + ", ".join(f"engine {i} {m} {v:g}" for i, m, v in result["malfunctions"]) + ")")
    for model in ("aerothermo", "tf"):
        idle, fl = (result["instructor_link"][f"{model}/{k}"] for k in ("idle", "flood"))
        base = result["frame_us"][model]
        print(f"  {model} frame with the instructor's link open: idle {idle['frame_us']:.1f} us "
              f"({idle['frame_us'] / stock:.1f} x; link {idle['layers_us']['link']:.1f} us, "
              f"{idle['frame_us'] / base:.2f} x the frame without it); under a flood "
              f"{fl['frame_us']:.1f} us ({fl['frame_us'] / stock:.1f} x; link "
              f"{fl['layers_us']['link']:.1f} us, {fl['frame_us'] / idle['frame_us']:.2f} x idle; "
              f"{fl['layers_us']['datagrams']} datagrams read, {fl['layers_us']['refused']} "
              "commands refused)")
    sc = result["systems_four_engines_us"]
    print(f"  systems and indications of four engines:         {x(sc['systems_us'])}   "
          f"(installed step {sc['four_engines_us']:.1f} us less the model calls "
          f"{sc['model_call_us']:.1f} us)")
    for k, v in result["engine_step_us"].items():
        print(f"  {k} engine step alone:{'':>{25 - len(k)}} {x(v)}")
        kv = result.get("engine_kernel_us", {}).get(k)
        if kv is not None:
            print(f"    its compiled step kernel alone (no interpreter around it): {x(kv)}")
    steps = result["engine_step_us"]
    print(f"  cf6-class TF step / aerothermo step: "
          f"{100.0 * steps['cf6-class/tf'] / steps['cf6-class/aerothermo']:.1f} %")
    d = infos["cf6-class"]
    print(f"  cf6-class balance: {d['passes']} passes per step, Jacobian recomputed in "
          f"{d['refresh_pct']:.2f} % of steps ({d['evaluations_per_step']:.2f} evaluations per "
          f"step); continuity residual median {d['residual_median']:.1e}, 99th percentile "
          f"{d['residual_p99']:.1e}, max {d['residual_max']:.1e}")
    for name, per in regimes.items():
        print(f"  {name} per regime (us/step, x): " + ", ".join(
            f"{ph} {v:.0f} ({v / stock:.1f} x)" for ph, v in sorted(per.items(),
                                                                 key=lambda kv: kv[0])))
    print(f"  steady-state initialization: gexx {infos['gexx']['init_ms']:.1f} ms, cf6-class "
          f"{d['init_ms']:.0f} ms")
    mj = result.get("main_job")
    if mj:
        print(f"  main job ({MAIN_JOB}, recording): {mj['sim_s']:.0f} s flown in "
              f"{mj['wall_s']:.1f} s wall: {mj['realtime_factor']:.1f} x real time")
    st = result.get("startup")
    if st:
        print(f"  start-up of the main job, command to its first frame: first run (kernels "
              f"compiled into a fresh cache{'' if st.get('first_run_said_compiling') else '; NOT announced'}) "
              f"{st.get('first_run_s', float('nan')):.1f} s, later run (loaded from the cache) "
              f"{st.get('later_run_s', float('nan')):.1f} s")
