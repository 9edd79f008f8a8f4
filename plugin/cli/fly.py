"""`python -m plugin fly SCRIPT`: fly a JSBSim runscript with the plug-in's engines (the frame
itself is plugin/app.py)."""

from __future__ import annotations

import argparse
import csv
import os
import sys
import time
from pathlib import Path

from ..app import Flight, FlightOptions, FrameCost
from ..bridge import (AIRCRAFT_OUTPUTS, DUCT, ENGINE_OUTPUTS, SYSTEM_OUTPUTS,
                      engine_output_values, system_output_values)
from ..interfaces import Sink
from ..metrics import SlamLog
from ..paths import logs_dir
from ..propulsion import check_model_choice
from ..systems.indications import alert_text
from ..units import degR_to_degC
from .common import UsageError, Warnings, fmt, guarded

PROGRESS_WALL_S = 5.0          # off a terminal: a progress line this often
MALFUNCTION_COLUMN = ("propulsion/engine[{i}]/malfunctions",)   # the CSV's: id=value+...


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
    ap.add_argument("--every", type=int, default=1, help="write every Nth frame (1 or more)")
    ap.add_argument("--realtime", action="store_true", help="pace the flight to the wall clock")
    ap.add_argument("--rerun", metavar="PATH",
                    help="recording file (default logs/<YYYYmmdd-HHMMSS>_<script>.rrd in the "
                         "current folder)")
    ap.add_argument("--no-rerun", action="store_true", help="do not record")
    ap.add_argument("--rerun-live", action="store_true",
                    help="stream to a Rerun viewer on 127.0.0.1:9876 as well")
    ap.add_argument("--record-every", type=int, default=4,
                    help="record every Nth frame (1 or more; default 4: 30 Hz at JSBSim's 120 Hz)")
    ap.add_argument("--trim", action="store_true",
                    help="trim for level flight at the (airborne) initial condition")
    ap.add_argument("--malfunction", action="append", default=[], metavar="T:ENGINE:ID[:VALUE[:RAMP_S]]",
                    help="insert malfunction ID (engines/malfunctions.toml) at simulation time T s "
                         "on ENGINE (0..3, or all); VALUE: severity 0..1 (0 clears), sensor mode "
                         "1..7 or fire-detector loops 1..2 (default 1); RAMP_S: the severity's "
                         "ramp time (default 0). Repeatable")
    ap.add_argument("--instructor", nargs="?", const="udpin:127.0.0.1:14560", metavar="URL",
                    help="open the instructor station's MAVLink endpoint (default URL "
                         "udpin:127.0.0.1:14560; port 0: any free port, said at the start); "
                         "README \"The instructor station\"")
    ap.add_argument("--instructor-key", metavar="FILE",
                    help="MAVLink 2 signing for the instructor's link: FILE holds a passphrase "
                         "(the key is its SHA-256, as MAVProxy's 'signing setup'); unsigned "
                         "commands are then ignored. Needed to listen on a non-loopback address")
    ap.add_argument("--seed", type=int, default=0,
                    help="the malfunctions' noise seed (the same seed flies the same flight)")
    ap.add_argument("--quiet", action="store_true")
    ap.set_defaults(func=guarded(run))


def parse_malfunction(text: str):
    """T:ENGINE:ID[:VALUE[:RAMP_S]] -> (t_s, Command); UsageError naming what is wrong."""
    from ..malfunctions import Command
    parts = text.split(":")
    if not 3 <= len(parts) <= 5:
        raise UsageError(f"--malfunction {text}: expected T:ENGINE:ID[:VALUE[:RAMP_S]]")
    try:
        t = float(parts[0])
    except ValueError:
        raise UsageError(f"--malfunction {text}: time {parts[0]!r} is not a number") from None
    if not (t >= 0.0 and t < float("inf")):
        raise UsageError(f"--malfunction {text}: time {parts[0]} must be 0 or more")
    if parts[1] == "all":
        eng = -1
    else:
        try:
            eng = int(parts[1])
        except ValueError:
            raise UsageError(f"--malfunction {text}: engine {parts[1]!r}: a number from 0, or "
                             "all") from None
    nums = []
    for name, v in zip(("value", "ramp"), parts[3:]):
        try:
            nums.append(float(v))
        except ValueError:
            raise UsageError(f"--malfunction {text}: {name} {v!r} is not a number") from None
    value = nums[0] if nums else 1.0
    ramp = nums[1] if len(nums) > 1 else 0.0
    return t, Command("insert" if value != 0.0 else "clear", eng, parts[2], value, 0.0, ramp,
                      "command line")


class CsvSink(Sink):
    """Every ICD output of every `every`-th frame, from the engines' outputs themselves."""

    def __init__(self, stream, n_engines: int, every: int) -> None:
        self.stream = stream
        self.every = every
        self.writer = csv.writer(stream, lineterminator="\n")
        self.writer.writerow(["time_s"] + [p.format(i=i) for i in range(n_engines)
                                           for p, *_ in ENGINE_OUTPUTS + SYSTEM_OUTPUTS
                                           + (MALFUNCTION_COLUMN,)]
                             + list(AIRCRAFT_OUTPUTS) + ["fuel_total_lbs", DUCT[0]])

    def frame(self, flight) -> None:
        if flight.frames % self.every:
            return
        row = [flight.t_s]
        prop = flight.prop
        for i, (o, m, s) in enumerate(zip(prop.outs, prop.codes(), prop.systems)):
            row += engine_output_values(o, m)
            row += system_output_values(s)
            row.append(prop.bus.active_text(i))
        self.writer.writerow([fmt(v) for v in row + list(flight.aircraft()) + [prop.duct_psig]])

    def close(self) -> None:
        if self.stream is sys.stdout:
            self.stream.flush()
        else:
            self.stream.close()


class Progress:
    """On a terminal: the simulated time in place; elsewhere a line every few seconds."""

    def __init__(self, end_s: float | None) -> None:
        self.tty = sys.stderr.isatty()
        self.end_s = end_s
        self.next_wall = time.perf_counter() + PROGRESS_WALL_S
        self.shown = False
        self.first = True

    def __call__(self, flight) -> None:
        if self.first:              # how long the start took (loading, kernels from the cache)
            self.first = False
            from .. import STARTED
            print(f"  flying: first frame {time.perf_counter() - STARTED:.1f} s after the command",
                  file=sys.stderr, flush=True)
        if self.tty:
            if flight.frames % 1200 == 0:
                print(f"\r  t = {flight.t_s:7.1f} s", end="", file=sys.stderr, flush=True)
                self.shown = True
        elif time.perf_counter() >= self.next_wall:
            self.next_wall += PROGRESS_WALL_S
            of = f" of {self.end_s:.0f} s" if self.end_s else ""
            print(f"  t = {flight.t_s:.1f} s flown{of}", file=sys.stderr, flush=True)

    def done(self) -> None:
        if self.shown:
            print(file=sys.stderr)


def _check(args) -> None:
    """The options alone, before JSBSim is loaded."""
    for name, v in (("--every", args.every), ("--record-every", args.record_every)):
        if v < 1:
            raise UsageError(f"{name} {v}: must be 1 or more")
    if args.rerun and args.no_rerun:
        raise UsageError("--rerun and --no-rerun exclude each other")
    if args.instructor_key and not args.instructor:
        raise UsageError("--instructor-key goes with --instructor")
    if args.instructor:
        from ..instructor import LinkError, check_endpoint
        try:
            check_endpoint(args.instructor, args.instructor_key)
        except LinkError as exc:
            raise UsageError(f"--instructor {args.instructor}: {exc}") from None
    for name, value in (("--rerun", args.rerun), ("--csv", args.csv)):
        if not value or value == "-":
            continue
        path = Path(value)
        if path.is_dir():
            raise UsageError(f"{name} {value}: is a folder; give a file name")
        if not path.parent.is_dir():
            raise UsageError(f"{name} {value}: the folder {path.parent} does not exist")


def _csv_stdout():
    """A stream for the CSV on standard output that JSBSim's own console messages (its script
    events, printed by the C++ library on file descriptor 1) cannot mix into: they go to stderr
    for the flight. Returns (stream, restore)."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):     # not a real file (tests capture it)
        return sys.stdout, lambda: None
    sys.stdout.flush()
    original = os.dup(fd)
    stream = os.fdopen(os.dup(fd), "w", newline="")
    os.dup2(sys.stderr.fileno(), fd)

    def restore() -> None:
        os.dup2(original, fd)
        os.close(original)
    return stream, restore


def run(args) -> int:
    _check(args)
    warn = Warnings()
    slow = None
    if args.test_slow_after is not None:
        after, extra = args.test_slow_after, args.test_slow_us * 1e-6
        slow = lambda t: extra if t >= after else 0.0     # noqa: E731
    mfs = tuple(parse_malfunction(m) for m in args.malfunction)
    opts = FlightOptions(model=args.model, budget_ms=args.budget_ms, trim=args.trim,
                         realtime=args.realtime, slow_hook=slow,
                         report=lambda m: print(m, file=sys.stderr), warn=warn,
                         malfunctions=mfs, seed=args.seed, instructor=args.instructor,
                         instructor_key=args.instructor_key)
    try:
        model_choice(args.model, args.budget_ms)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    restore = lambda: None                                # noqa: E731
    stream = None
    if args.csv and args.csv != "-":
        try:
            stream = open(args.csv, "w", newline="")
        except OSError as exc:
            raise UsageError(f"--csv {args.csv}: cannot write: {exc.strerror}") from None
    elif args.csv == "-":
        stream, restore = _csv_stdout()
    try:
        return _fly(args, opts, stream)
    finally:
        restore()


def model_choice(model: str | None, budget_ms: float | None) -> None:
    """--model and --budget-ms together (the installation's choice applies when --model is not
    given): the propulsion's one rule."""
    if model is not None:
        check_model_choice(model, budget_ms)
    elif budget_ms is not None:
        raise ValueError("--budget-ms goes with --model auto only")


def _fly(args, opts: FlightOptions, stream) -> int:
    try:
        flight = Flight.open(Path(args.script), opts)
    except BaseException:
        if stream is not None and stream is not sys.stdout:
            stream.close()
        raise
    report = sys.stderr if args.csv == "-" else sys.stdout
    n = flight.prop.n
    if stream is not None:
        flight.add_sink(CsvSink(stream, n, args.every))
    slams = SlamLog(n)
    flight.add_sink(slams)
    flight.add_sink(EventPrinter())
    recorder = None
    if not args.no_rerun:
        from ..telemetry import RecordingSink
        path = Path(args.rerun) if args.rerun else logs_dir() / (
            time.strftime("%Y%m%d-%H%M%S") + f"_{flight.script.stem}.rrd")
        recorder = RecordingSink(path, n, every=args.record_every, live=args.rerun_live)
        flight.add_sink(recorder)
    if flight.link is not None:
        link = flight.link
        print(f"instructor station: listening on {link.url} (MAVLink 2, signing "
              f"{'on' if link.key is not None else 'off'}; python -m plugin instructor --connect "
              f"udpout:{link.host}:{link.port} ...)", file=sys.stderr, flush=True)
    progress = None if args.quiet else Progress(flight.end_s)
    restore_term = _terminate_as_interrupt()
    try:
        ended = flight.run(progress)
    finally:
        restore_term()
    if progress is not None:
        progress.done()
    if not args.quiet:
        for line in summary(flight, slams, interrupted=not ended):
            print(line, file=report)
    if recorder is not None and recorder.ok:
        print(f"recording: {recorder.path}", file=report)
    return 0 if ended else 130


def _terminate_as_interrupt():
    """SIGTERM (a station or a script stopping the flight) ends it as Ctrl-C does: the summary
    printed, the CSV and the recording closed, exit status 130."""
    import signal
    import threading

    def stop(signum, frame):
        raise KeyboardInterrupt
    if threading.current_thread() is not threading.main_thread():
        return lambda: None
    old = signal.signal(signal.SIGTERM, stop)
    return lambda: signal.signal(signal.SIGTERM, old)


class EventPrinter(Sink):
    """The propulsion's own events (model changes, starvation) and the instructor's commands
    said on stderr as they happen (the instructor's at most LINK_LINES_PER_S a second: a flood
    is counted, the recording keeps every one)."""

    LINK_LINES_PER_S = 10

    def __init__(self) -> None:
        self._second = -1
        self._lines = 0
        self._held = 0

    def frame(self, flight) -> None:
        for t, text in flight.propulsion_events:
            print(f"t = {t:.2f} s: {text}", file=sys.stderr)
        if flight.link_events:
            self._link(flight.link_events)

    def held_events(self, flight, events) -> None:
        self._link(events)

    def _link(self, events) -> None:
        if events:
            sec = int(time.monotonic())
            if sec != self._second:
                if self._held:
                    print(f"  ... and {self._held} more instructor events (in the recording)",
                          file=sys.stderr)
                self._second, self._lines, self._held = sec, 0, 0
            for t, text in events:
                if self._lines < self.LINK_LINES_PER_S:
                    print(f"t = {t:.2f} s: {text}", file=sys.stderr)
                    self._lines += 1
                else:
                    self._held += 1


def summary(flight, slams: SlamLog, interrupted: bool) -> list[str]:
    st = flight.cost_stats
    lines = [f"{flight.script.name}: {flight.t_s:.1f} s flown, {flight.frames} frames"
             + (" (interrupted)" if interrupted else "")]
    if st.n:
        med = {k: 1e6 * st.percentile_s(k, 50.0) for k in FrameCost._fields}
        lines.append(f"  engine work median {med['engines_s']:.0f} us, 99th percentile "
                     f"{1e6 * st.percentile_s('engines_s', 99.0):.0f} us per frame; frame median "
                     f"per layer: bridge {med['bridge_s']:.0f} us, engines {med['engines_s']:.0f}"
                     f" us, the rest {med['rest_s']:.0f} us, JSBSim {med['jsbsim_s']:.0f} us")
    vg, vc, h, psi, r, w, fuel = flight.aircraft()
    lines.append(f"  aircraft: altitude {h:.0f} ft, {vc:.0f} kt CAS, heading {psi:.0f} deg, "
                 f"fuel {fuel:.0f} lb")
    if flight.link is not None:
        lines.append(f"  instructor link {flight.link.url}: {flight.link.counters.text()}"
                     + (f"; link median {med['link_s']:.0f} us per frame" if st.n else ""))
    for i, o in enumerate(flight.prop.outs):
        s = flight.prop.systems[i]
        alerts = [alert_text(n) for n, on in zip(s.alerts._fields, s.alerts) if on]
        lines.append(f"  engine {i}: {o.phase} N1 {o.n1_pct:.1f} % N2 {o.n2_pct:.1f} % EGT "
                     f"{degR_to_degC(o.egt_degR):.0f} C, thrust {o.thrust_lbf:.0f} lbf, fuel used "
                     f"{flight.prop.burned_lbm[i]:.0f} lb; oil {s.oil.pressure_psid:.0f} psi "
                     f"{degR_to_degC(s.oil.temperature_degR):.0f} C {s.oil.quantity_qt:.1f} qt"
                     + (f"; reverser {s.reverser.position_norm:.2f}" if s.reverser is not None
                        and s.reverser.position_norm > 0.0 else "")
                     + (f"; alerts: {', '.join(alerts)}" if alerts else "")
                     + (f"; malfunctions: {flight.prop.bus.active_text(i)}"
                        if flight.prop.bus.active[i] else ""))
    return lines + slams.report()
