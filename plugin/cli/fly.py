"""`python -m plugin fly SCRIPT`: fly a JSBSim runscript with the plug-in's engines.

A first version: engines that start running (set-running = 1 by the first frame), the
aerothermo models, a CSV of every ICD output. Start, trim, transfer-function models, the
autopilot and recordings come with their issues.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from .atmosphere import engine_face
from .bridge import AIRCRAFT_OUTPUTS, ENGINE_OUTPUTS, Bridge, unknown_plugin_properties
from .config import open_section
from .engines import REPO_ROOT
from .propulsion import Propulsion
from .engine_cli import UsageError, fmt, guarded
from .interfaces import EngineInputs

AIRCRAFT_DIR = REPO_ROOT / "aircraft"


def add_parser(sub) -> None:
    ap = sub.add_parser("fly", help="fly a JSBSim runscript with the plug-in's engines")
    ap.add_argument("script", metavar="SCRIPT", help="a JSBSim runscript (any path)")
    ap.add_argument("--model", choices=("auto", "aerothermo", "tf"), default=None,
                    help="engine model: aerothermo, transfer-function, or auto: chosen per engine "
                         "by the frame budget (--budget-ms) and watched in flight; default: "
                         "the installation's [propulsion] model, else aerothermo")
    ap.add_argument("--budget-ms", type=float, dest="budget_ms",
                    help="engine work allowed per frame, all engines together (with --model auto)")
    ap.add_argument("--test-slow-after", type=float, metavar="S", help=argparse.SUPPRESS)
    ap.add_argument("--test-slow-us", type=float, default=0.0, metavar="US",
                    help=argparse.SUPPRESS)      # test hook: each aerothermo step takes US longer
    ap.add_argument("--csv", metavar="PATH|-", help="write every ICD output as CSV")
    ap.add_argument("--every", type=int, default=1, help="write every Nth frame")
    ap.add_argument("--realtime", action="store_true", help="pace the flight to the wall clock")
    ap.add_argument("--rerun", metavar="PATH",
                    help="recording file (default logs/<YYYYmmdd-HHMMSS>_<script>.rrd)")
    ap.add_argument("--no-rerun", action="store_true", help="do not record")
    ap.add_argument("--rerun-live", action="store_true",
                    help="stream to a Rerun viewer on 127.0.0.1:9876 as well")
    ap.add_argument("--record-every", type=int, default=4,
                    help="record every Nth frame (default 4: 30 Hz at JSBSim's 120 Hz)")
    ap.add_argument("--trim", action="store_true",
                    help="trim for level flight at the (airborne) initial condition")
    ap.add_argument("--quiet", action="store_true")
    ap.set_defaults(func=guarded(run))


@dataclass(frozen=True)
class Installation:
    aircraft: str
    engine_types: tuple[str, ...]
    feed_tanks: tuple[int, ...]
    model: str = "aerothermo"         # [propulsion] model: aerothermo, tf or auto
    budget_ms: float | None = None    # [propulsion] budget_ms: engine work per frame (auto)


def load_installation(aircraft: str) -> Installation:
    path = AIRCRAFT_DIR / aircraft / "installation.toml"
    if not path.is_file():
        have = sorted(d.name for d in AIRCRAFT_DIR.iterdir() if (d / "installation.toml").is_file())
        raise UsageError(f"aircraft '{aircraft}' is not one of the plug-in's aircraft "
                         f"({', '.join(have)}): no {path}")
    top = open_section(path)
    engines = top.data.get("engine")
    if not isinstance(engines, list) or not engines:
        raise top.fail("engine", "expected one [[engine]] table per engine position")
    types, tanks = [], []
    from .config import Section
    for k, e in enumerate(engines):
        sec = Section(path, e, f"engine[{k}].")
        types.append(sec.take_str("type"))
        tanks.append(int(sec.take_float("feed_tank", 0, 100)))
        sec.finish()
    top._used.add("engine")
    model, budget = "aerothermo", None
    if top.has("propulsion"):
        ps = top.section("propulsion")
        model = ps.take_str("model", ("aerothermo", "tf", "auto"))
        budget = ps.take_float("budget_ms", 0.001, 1000.0) if ps.has("budget_ms") else None
        ps.finish()
    top.finish()
    return Installation(aircraft, tuple(types), tuple(tanks), model, budget)


def read_script(script: Path) -> tuple[str, list[str]]:
    """The aircraft a runscript uses and every property name it sets or tests."""
    try:
        root = ET.parse(script).getroot()
    except (ET.ParseError, OSError) as exc:
        raise UsageError(f"{script}: not a readable JSBSim runscript ({exc})") from None
    use = root.find("use")
    if use is None or not use.get("aircraft"):
        raise UsageError(f"{script}: no <use aircraft=...> element")
    names = [e.get("name") for e in root.iter("set") if e.get("name")]
    names += [e.text.strip() for e in root.iter("property") if e.text]
    for cond in root.iter("condition"):
        names += [tok for tok in (cond.text or "").split() if "/" in tok]
    return use.get("aircraft"), names




def run(args) -> int:
    import os
    os.environ.setdefault("JSBSIM_DEBUG", "0")    # no banner on stdout (the CSV may go there)
    import jsbsim
    script = Path(args.script).resolve()
    if not script.is_file():
        raise UsageError(f"{args.script}: no such runscript")
    aircraft, names = read_script(script)
    inst = load_installation(aircraft)
    args.model = args.model or inst.model
    if args.budget_ms is None:
        args.budget_ms = inst.budget_ms
    elif args.model != "auto":
        raise UsageError("--budget-ms goes with --model auto")
    unknown = unknown_plugin_properties(names, len(inst.engine_types))
    if unknown:
        raise UsageError(f"{script}: property {unknown[0]} is not in the interface "
                         "(docs/ICD.md lists the plug-in's properties)")
    slow = None
    if args.test_slow_after is not None:
        after, extra = args.test_slow_after, args.test_slow_us * 1e-6
        slow = lambda t: extra if t >= after else 0.0     # noqa: E731
    try:
        prop = Propulsion(list(inst.engine_types), args.model, args.budget_ms,
                          report=lambda m: print(m, file=sys.stderr), slow_hook=slow)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    engines = [prop.engine(i) for i in range(len(inst.engine_types))]
    fdm = jsbsim.FGFDMExec(str(REPO_ROOT), None)
    fdm.set_debug_level(0)
    bridge = Bridge(fdm, list(inst.feed_tanks))
    if not fdm.load_script(str(script)):
        raise UsageError(f"{script}: JSBSim could not load it")
    fdm.run_ic()
    bridge.after_load()
    dt = fdm.get_delta_t()
    n = len(engines)
    fdm.run()                                  # the script's events at t = 0 are applied here
    states, outs = [None] * n, [None] * n
    if args.trim or bridge.trim_request.get_double_value() >= 0.5:
        _trim(fdm, bridge, engines, n)
    inputs = [None] * n
    for calibrated in (False, True):
        for i in range(n):
            m = prop.engine(i)
            thr, cutoff, starter, ign, set_running = bridge.commands(i)
            if not set_running and not hasattr(m, "low"):
                raise UsageError(f"engine {i}: set-running is 0, and {m.p.name} has no low-speed "
                                 "data (lowspeed.toml) to start from rest")
            inputs[i] = _inputs(m, bridge.flight_condition(), thr, cutoff or not set_running,
                                starter, ign)
            states[i], outs[i] = m.initial_state(inputs[i], running=set_running)
            bridge.write(i, outs[i], prop.code(i))
        if calibrated or args.model != "auto":
            break
        prop.calibrate(inputs, dt)                 # the models may change: initialise again
    writer = sink = None
    if args.csv:
        try:
            sink = sys.stdout if args.csv == "-" else open(args.csv, "w", newline="")
        except OSError as exc:
            raise UsageError(f"--csv {args.csv}: cannot write: {exc.strerror}") from None
        writer = csv.writer(sink, lineterminator="\n")
        writer.writerow(["time_s"] + [p.format(i=i) for i in range(n) for p, *_ in ENGINE_OUTPUTS]
                        + list(AIRCRAFT_OUTPUTS) + ["fuel_total_lbs"])
    burned = [0.0] * n
    costs = []
    frame = 0
    slams = SlamLog(n)
    recorder = None
    if not args.no_rerun:
        from .telemetry import Recorder
        path = Path(args.rerun) if args.rerun else REPO_ROOT / "logs" / (
            time.strftime("%Y%m%d-%H%M%S") + f"_{script.stem}.rrd")
        recorder = Recorder(path, n, live=args.rerun_live)
        t0_s = fdm.get_sim_time()
        for i, o in enumerate(outs):
            recorder.event(t0_s, f"engine {i}: running at throttle {bridge.throttle(i):.2f} "
                                 f"(N1 {o.n1_pct:.1f} %, {o.thrust_lbf:.0f} lbf)")
        if args.trim or bridge.trim_request.get_double_value() >= 0.5:
            recorder.event(t0_s, "trimmed for level flight at the initial condition")
    last_cmd = [tuple(bridge.commands(i)[:4]) for i in range(n)]
    last_phase = [o.phase for o in outs]
    last_ap = [0.0, 0.0]
    interrupted = False
    wall0 = time.perf_counter()
    show = not args.quiet and sys.stderr.isatty()
    try:
        frame = _fly_loop(args, fdm, bridge, engines, states, outs, dt, burned, costs, slams,
                          writer, recorder, last_cmd, last_phase, last_ap, show, wall0, prop)
    except KeyboardInterrupt:
        interrupted = True
        frame = len(costs)
    finally:
        if recorder is not None:
            recorder.close()
    if show:
        print(file=sys.stderr)
    if sink is not None and sink is not sys.stdout:
        sink.close()
    if not args.quiet:
        report = sys.stderr if args.csv == "-" else sys.stdout
        costs.sort()
        print(f"{script.name}: {fdm.get_sim_time():.1f} s flown, {frame} frames"
              + (" (interrupted)" if interrupted else "") + "; engine work "
              f"median {1e6 * costs[len(costs) // 2]:.0f} us, 99th percentile "
              f"{1e6 * costs[int(0.99 * (len(costs) - 1))]:.0f} us per frame", file=report)
        for i, o in enumerate(outs):
            print(f"  engine {i}: {o.phase} N1 {o.n1_pct:.1f} % N2 {o.n2_pct:.1f} % EGT "
                  f"{o.egt_degR / 1.8 - 273.15:.0f} C, fuel used {burned[i]:.0f} lb", file=report)
        for line in slams.report():
            print(line, file=report)
    if recorder is not None and recorder.ok:
        print(f"recording: {recorder.path}", file=sys.stderr if args.csv == "-" else sys.stdout)
    return 130 if interrupted else 0


def _fly_loop(args, fdm, bridge, engines, states, outs, dt, burned, costs, slams, writer,
              recorder, last_cmd, last_phase, last_ap, show, wall0, prop) -> int:
    n = len(engines)
    frame = 0
    starved = [False] * n
    inputs = [None] * n
    n_events = 0
    while True:
        t0 = time.perf_counter()
        t_now = fdm.get_sim_time()
        bridge.latch_autopilot()
        fc = bridge.flight_condition()
        for i in range(n):
            m = prop.engine(i)
            thr, cutoff, starter, ign, _ = bridge.commands(i)
            # an engine whose feed tank ran dry flames out: no fuel reaches it
            inputs[i] = inp = _inputs(m, fc, thr, cutoff or starved[i], starter, ign)
            states[i], outs[i] = prop.step(i, states[i], inp, dt, t_now)
            slams.record(i, t_now, thr, outs[i].thrust_lbf, outs[i].n1_pct)
            bridge.write(i, outs[i], prop.code(i))
            want = outs[i].fuel_flow_pph / 3600.0 * dt
            got = bridge.burn(i, want)
            burned[i] += got
            if got < want * (1.0 - 1e-9):
                starved[i] = True
        costs.append(time.perf_counter() - t0)
        frame += 1
        prop.watch(t_now, costs[-1], dt, states, inputs)
        while n_events < len(prop.events):          # model changes: said and recorded
            t_ev, msg = prop.events[n_events]
            n_events += 1
            print(f"t = {t_ev:.2f} s: {msg}", file=sys.stderr)
            if recorder is not None:
                recorder.event(t_ev, msg)
        if recorder is not None:
            _record(recorder, bridge, t_now, frame, args.record_every, outs, costs[-1],
                    last_cmd, last_phase, last_ap)
        if writer is not None and frame % args.every == 0:
            row = [fdm.get_sim_time()]
            for i in range(n):
                row += [node.get_double_value() for node in bridge.engines[i].outputs]
            writer.writerow([fmt(v) for v in row + list(bridge.aircraft_state())
                             + [bridge.fuel_total_lbs()]])
        if args.realtime:
            lag = fdm.get_sim_time() - (time.perf_counter() - wall0)
            if lag > 0:
                time.sleep(lag)
        if show and frame % 1200 == 0:
            print(f"\r  t = {fdm.get_sim_time():7.1f} s", end="", file=sys.stderr, flush=True)
        if not fdm.run():
            break
    return frame


def _record(recorder, bridge, t, frame, every, outs, cost_s, last_cmd, last_phase,
            last_ap) -> None:
    """Events and the frame cost every frame (commands, regimes, autopilot); traces every
    `every` frames."""
    recorder.cost_of_frame(t, 1e6 * cost_s)
    for i, o in enumerate(outs):
        thr, *switches = bridge.commands(i)
        if abs(thr - last_cmd[i][0]) >= 0.05:
            recorder.event(t, f"engine {i}: throttle {last_cmd[i][0]:.2f} -> {thr:.2f}")
        for name, was, now in zip(("fuel cutoff", "starter", "ignition"), last_cmd[i][1:4],
                                  switches[:3]):
            if was != now:
                recorder.event(t, f"engine {i}: {name} {'on' if now else 'off'}")
        if abs(thr - last_cmd[i][0]) >= 0.05 or tuple(switches[:3]) != last_cmd[i][1:4]:
            last_cmd[i] = (thr, *switches[:3])
        if o.phase != last_phase[i]:
            recorder.event(t, f"engine {i}: {last_phase[i]} -> {o.phase}")
            last_phase[i] = o.phase
    for k, (name, v) in enumerate(zip(("altitude hold", "heading hold"), bridge.ap_modes())):
        if v != last_ap[k]:
            recorder.event(t, f"autopilot {name} {'engaged' if v >= 0.5 else 'off'}")
            last_ap[k] = v
    if frame % every:
        return
    engine_values = [[node.get_double_value() for node in e.outputs[:3]]
                     + [e.outputs[4].get_double_value(), e.outputs[5].get_double_value(),
                        e.outputs[7].get_double_value(), e.outputs[8].get_double_value()]
                     for e in bridge.engines]
    vg, vc, h, psi, r, _ = bridge.aircraft_state()
    recorder.frame(t, engine_values, (h, vc, psi, r * 57.29577951308232,
                                      bridge.fuel_total_lbs()))


def _trim(fdm, bridge, engines, n) -> None:
    from .trim import TrimError, throttle_for_thrust, trim_level
    if fdm["position/h-agl-ft"] < 50.0:
        raise UsageError("--trim: the initial condition is on the ground; trim is for flight")
    t = fdm.get_sim_time()
    try:
        alpha, trim, thrust = trim_level(fdm, bridge, n, 15000.0)
        throttles = [throttle_for_thrust(m, bridge, thrust) for m in engines]
    except TrimError as exc:
        raise UsageError(f"--trim: {exc}") from None
    for i, thr in enumerate(throttles):
        bridge.set_throttle(i, thr)
    del t


class SlamLog:
    """Throttle slams (a change of 0.3 or more within one frame) and the response after each:
    14 CFR Part 60 Appendix A times Ti and Tt (lever movement to 10 % and to 90 % of the change
    of thrust and N1, the change taken up to the next slam or the end of the run)."""

    def __init__(self, n: int) -> None:
        self.prev = [None] * n
        self.runs: list[list] = [[] for _ in range(n)]   # per engine: [t0, up, [(t, F, N1)...]]

    def record(self, i: int, t: float, thr: float, thrust: float, n1: float) -> None:
        if self.prev[i] is not None and abs(thr - self.prev[i][0]) >= 0.3:
            self.runs[i].append([t, thr > self.prev[i][0], [(t, self.prev[i][1],
                                                            self.prev[i][2])]])
        self.prev[i] = (thr, thrust, n1)
        if self.runs[i]:
            self.runs[i][-1][2].append((t, thrust, n1))

    def report(self) -> list[str]:
        lines = []
        for i, runs in enumerate(self.runs):
            for t0, up, pts in runs:
                words = []
                for k, name in ((1, "thrust"), (2, "N1")):
                    y0, y1 = pts[0][k], pts[-1][k]
                    if abs(y1 - y0) < 1e-9:
                        continue
                    frac = [(p[0], (p[k] - y0) / (y1 - y0)) for p in pts]
                    ti = next(t for t, f in frac if f >= 0.1) - t0
                    tt = next(t for t, f in frac if f >= 0.9) - t0
                    words.append(f"{name} Ti {ti:.2f} s Tt {tt:.2f} s")
                lines.append(f"  engine {i} {'acceleration' if up else 'deceleration'} at "
                             f"{t0:.2f} s: " + ", ".join(words))
        return lines


def _inputs(model, fc: tuple[float, float, float, float], throttle: float, cutoff: bool = False,
            starter: bool = False, ignition: bool = False) -> EngineInputs:
    pamb, tamb, mach, v = fc
    p2, t2 = engine_face(pamb, tamb, mach, model.p.inlet_recovery)
    lever = model.lever_from_throttle(min(max(throttle, 0.0), 1.0))
    inp, _ = model.clamp_inputs(EngineInputs(lever, p2, t2, pamb, v, starter=starter,
                                             ignition=ignition, cutoff=cutoff))
    return inp
