"""`python -m plugin engine`: run one engine alone (the seed's RTM program, generalised)."""

from __future__ import annotations

import csv
import math
import sys
import time

from ..atmosphere import flight_condition
from ..bridge import SYSTEM_OUTPUTS, system_output_values
from ..engines import load_engine, systems_folder
from ..propulsion import check_model_choice
from ..interfaces import EngineInputs, engine_inputs, outputs, with_command, with_lever
from ..malfunctions import MODEL_ENTRIES, load_bus
from ..rig import MF_PREFIX, Event, Rig, mf_command
from ..systems.reverser import load_reverser
from ..units import T_SL_DEGR, P_SL_PSIA, degR_to_degC
from .common import UsageError, Warnings, fmt, guarded

# Columns every engine writes; each model adds its own (model.extra_columns, output attributes).
COMMON_COLUMNS = ("time_s", "pla", "throttle_norm", "phase", "n1_pct", "n2_pct", "thrust_lbf",
                  "fuel_flow_pph", "egt_degR", "tsfc_lbm_lbf_h", "p2_psia", "t2_degR",
                  "pamb_psia")
KEYS = ("pla", "throttle", "bleed", "offtake", "cutoff", "starter", "ignition", "start_air_psia",
        "reverser", "autostart", "apu_bleed", "ground_air", "fire_handle", "fire_bottles")
SWITCHES = ("cutoff", "starter", "ignition", "autostart", "apu_bleed", "ground_air",
            "fire_handle")
# the systems' columns: the ICD's names (plugin/bridge.py SYSTEM_OUTPUTS), '-' written '_',
# indicated values as ind_<name>, alerts as alert_<name>; then the duct
_RENAMES = {"reverser_position_norm": "reverser_pos", "ind_vibration_n1": "vib_n1",
            "ind_vibration_n2": "vib_n2"}


def _column(prop: str) -> str:
    tail = prop.split("]/", 1)[1].replace("-", "_")
    name = tail.replace("indicated/", "ind_").replace("alert/", "alert_")
    return _RENAMES.get(name, name)


SYSTEM_COLUMNS = tuple(_column(t[0]) for t in SYSTEM_OUTPUTS) + (
    "duct_pressure_psig", "starter_temp_degC", "starter_duty_exceeded")
MIN_TSFC_THRUST_LBF = 1.0      # below this net thrust TSFC means nothing: nan in the CSV, "-" said


def add_parser(sub) -> None:
    ap = sub.add_parser("engine", help="run one engine alone and write its time history",
                        description=__doc__)
    ap.add_argument("engine", metavar="ENGINE",
                    help="a folder name under engines/ (e.g. gexx) or a path to an engine folder")
    ap.add_argument("--model", choices=("aerothermo", "tf", "auto"), default="aerothermo",
                    help="aerothermo (default), tf (transfer-function), or auto: the model whose "
                         "step, measured on this host at the start, fits --budget-ms with 50 %% "
                         "margin (aerothermo if it does)")
    ap.add_argument("--budget-ms", type=float, dest="budget_ms",
                    help="time allowed per engine step, with --model auto")
    ap.add_argument("--alt-ft", type=float)
    ap.add_argument("--mach", type=float)
    ap.add_argument("--disa-degR", type=float, dest="disa_degR")
    ap.add_argument("--p2-psia", type=float, dest="p2_psia")
    ap.add_argument("--t2-degR", type=float, dest="t2_degR")
    ap.add_argument("--pamb-psia", type=float, dest="pamb_psia")
    ap.add_argument("--init", choices=("running", "off", "time0"), default="running",
                    help="running: balanced steady state at the first lever position; "
                         "time0: the seed's own one-pass TIME0 balance (GEXX, sea level); "
                         "off: engine at rest at the engine-face temperature, fuel lever at "
                         "cutoff (keys starter, ignition, cutoff=0, start_air_psia start it)")
    ap.add_argument("--on-ground", type=int, choices=(0, 1), dest="on_ground",
                    help="1: on the ground (ground idle; the reverser may deploy, a ground cart "
                         "connects at rest); 0: in the air (flight idle); default 1 at Mach 0, "
                         "else 0")
    ap.add_argument("--approach", type=int, choices=(0, 1), default=0,
                    help="1: the airplane selects approach idle (landing flaps or gear down)")
    ap.add_argument("--dt", type=float, help="engine step in s (default: the engine's native step)")
    ap.add_argument("--until", type=float, default=0.0, help="end time in s (default 0)")
    ap.add_argument("--at", nargs="+", action="append", default=[], metavar="T KEY=VALUE",
                    help="from the first step starting at or after T - dt/2, set KEY (repeatable)")
    ap.add_argument("--every", type=int, default=1, help="write every Nth step")
    ap.add_argument("--csv", metavar="PATH|-", help="write the time history as CSV")
    ap.set_defaults(func=guarded(run))


def parse_events(groups: list[list[str]]) -> list[Event]:
    events = []
    for g in groups:
        try:
            t = float(g[0])
        except ValueError:
            raise UsageError(f"--at {' '.join(g)}: '{g[0]}' is not a time in seconds") from None
        if not (math.isfinite(t) and t >= 0.0):
            raise UsageError(f"--at {g[0]}: the time must be a finite number of seconds >= 0")
        if len(g) < 2:
            raise UsageError(f"--at {g[0]}: give at least one KEY=VALUE")
        for kv in g[1:]:
            key, sep, val = kv.partition("=")
            if not sep or (key not in KEYS and not key.startswith(MF_PREFIX)):
                raise UsageError(f"--at {g[0]}: '{kv}' is not KEY=VALUE with KEY one of "
                                 + ", ".join(KEYS) + ", mf.<malfunction id>")
            try:
                v = float(val)
            except ValueError:
                raise UsageError(f"--at {g[0]}: value of '{key}' is not a number: '{val}'") from None
            if not math.isfinite(v):
                raise UsageError(f"--at {g[0]}: value of '{key}' must be finite")
            events.append(Event(t, key, v))
    return sorted(events, key=lambda e: e.time_s)   # stable: same-time keys keep their order


def ambient_inputs(args, model) -> tuple[EngineInputs, str]:
    direct = [args.p2_psia, args.t2_degR, args.pamb_psia]
    flight = [args.alt_ft, args.mach, args.disa_degR]
    if any(v is not None for v in direct):
        if any(v is not None for v in flight):
            raise UsageError("give either --alt-ft/--mach/--disa-degR or "
                             "--p2-psia/--t2-degR/--pamb-psia, not both")
        p2 = P_SL_PSIA if args.p2_psia is None else args.p2_psia
        t2 = T_SL_DEGR if args.t2_degR is None else args.t2_degR
        pamb = P_SL_PSIA if args.pamb_psia is None else args.pamb_psia
        for name, v in (("--p2-psia", p2), ("--t2-degR", t2), ("--pamb-psia", pamb)):
            if not (math.isfinite(v) and v > 0):
                raise UsageError(f"{name} must be a positive number, got {v}")
        return engine_inputs(0.0, p2, t2, pamb, 0.0), \
            f"P2 {p2:.3f} psia, T2 {t2:.2f} degR, Pamb {pamb:.3f} psia"
    try:
        fc = flight_condition(args.alt_ft or 0.0, args.mach or 0.0, args.disa_degR or 0.0,
                              model.p.inlet_recovery)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    return engine_inputs(0.0, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach), \
        (f"{fc.alt_ft:g} ft, M{fc.mach:g}, ISA{fc.disa_degR:+g} degR: P2 {fc.p2_psia:.3f} psia, "
         f"T2 {fc.t2_degR:.2f} degR, Pamb {fc.pamb_psia:.3f} psia")


def columns(model) -> tuple[str, ...]:
    return COMMON_COLUMNS + tuple(model.extra_columns) + SYSTEM_COLUMNS + ("malfunctions",)


def row(model, t: float, inp: EngineInputs, o, sysout, duct_psig: float,
        malfunctions: str = "") -> list:
    """One CSV row: the common outputs, the model's own detail columns, then the systems', then
    the active malfunctions."""
    lever = inp.command.lever
    fc = inp.flight
    return [t, lever, model.throttle_from_lever(lever), o.phase, o.n1_pct, o.n2_pct,
            o.thrust_lbf, o.fuel_flow_pph, o.egt_degR, tsfc(o), fc.p2_psia, fc.t2_degR,
            fc.pamb_psia] + [getattr(o.detail, c) for c in model.extra_columns] \
        + list(system_output_values(sysout)) + [
            duct_psig, degR_to_degC(sysout.valve.starter_temp_degR),
            1.0 if sysout.valve.duty_exceeded else 0.0, malfunctions]


def tsfc(o) -> float:
    """Fuel flow per net thrust, lb/(lbf h); nan where the net thrust is not positive."""
    return o.fuel_flow_pph / o.thrust_lbf if o.thrust_lbf > MIN_TSFC_THRUST_LBF else float("nan")


def run(args) -> int:
    warn = Warnings()
    try:
        check_model_choice(args.model, args.budget_ms)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    model = load_engine(args.engine, model="aerothermo" if args.model == "auto" else args.model)
    dt = model.p.native_dt_s if args.dt is None else args.dt
    if not (math.isfinite(dt) and 1e-4 <= dt <= 0.1):
        raise UsageError(f"--dt {dt}: must be between 0.0001 and 0.1 s")
    if not (math.isfinite(args.until) and 0 <= args.until <= 1e6):
        raise UsageError(f"--until {args.until}: must be between 0 and 1e6 s")
    if args.every < 1:
        raise UsageError(f"--every {args.every}: must be 1 or more")
    low_speed = model.capabilities.low_speed   # the engine has its regimes below idle
    if args.init == "off" and not low_speed:
        raise UsageError(f"--init off: {model.p.name} has no low-speed data (lowspeed.toml): "
                         "an engine at rest needs its start, windmill and rundown regimes")
    events = parse_events(args.at)
    has_reverser = load_reverser(systems_folder(args.engine)) is not None
    for ev in events:
        if ev.key == "offtake" and not model.capabilities.offtake:
            raise UsageError(f"--at {ev.time_s:g} offtake: {model.p.name} has no shaft power "
                             "offtake input (its accessory load is fixed)")
        if ev.key in SWITCHES and ev.value not in (0.0, 1.0):
            raise UsageError(f"--at {ev.time_s:g} {ev.key}={ev.value:g}: a switch is 0 or 1")
        if ev.key == "reverser" and ev.value != 0.0 and not has_reverser:
            raise UsageError(f"--at {ev.time_s:g} reverser={ev.value:g}: {model.p.name} has no "
                             "thrust reverser (no reverser.toml)")
        if ev.key == "autostart" and ev.value != 0.0 and not low_speed:
            raise UsageError(f"--at {ev.time_s:g} autostart=1: {model.p.name} has no "
                             "low-speed data (lowspeed.toml): no start to run")
        if ev.key == "fire_bottles" and ev.value not in (0.0, 1.0, 2.0):
            raise UsageError(f"--at {ev.time_s:g} fire_bottles={ev.value:g}: 0, 1 or 2 bottles "
                             "discharged")
        if ev.key == "reverser" and not 0.0 <= ev.value <= 1.0:
            raise UsageError(f"--at {ev.time_s:g} reverser={ev.value:g}: the reverser command "
                             "is 0 (stowed) to 1 (maximum reverse)")
        if ev.key == "start_air_psia" and not 0.0 <= ev.value <= 200.0:
            raise UsageError(f"--at {ev.time_s:g} start_air_psia={ev.value:g}: the start-air "
                             "duct pressure must be between 0 and 200 psia")
        if ev.key in ("cutoff", "starter", "start_air_psia") and ev.value != 0.0 \
                and not low_speed:
            raise UsageError(f"--at {ev.time_s:g} {ev.key}={ev.value:g}: {model.p.name} has no "
                             "low-speed data (lowspeed.toml): no start, shutdown or windmill")
    _check_malfunctions(args, events)
    base, where = ambient_inputs(args, model)
    if args.model == "auto":
        from ..propulsion import Propulsion
        try:
            prop = Propulsion([args.engine], None, "auto", args.budget_ms,
                              report=lambda m: print(m, file=sys.stderr))
            prop.inputs[0] = clamp(model, with_lever(base, model.lever_default), warn)
            prop.calibrate(dt)
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        model = prop.engine(0)
    # at rest the fuel lever is at cutoff until an event opens it
    # an engine at rest starts with its lever at idle (a start to take-off power is asked for by
    # an event), a running one at its default lever
    lever0 = model.lever_range[0] if args.init == "off" else model.lever_default
    on_ground = (base.flight.mach == 0.0) if args.on_ground is None else bool(args.on_ground)
    inp = with_command(base, lever=lever0, cutoff=args.init == "off", on_ground=on_ground,
                       approach=bool(args.approach))
    inst = Rig(args.engine, model, on_ground)
    # events at or before the first step's start set the initial condition
    pending = list(events)
    while pending and pending[0].time_s - dt / 2 <= 0.0:
        ev = pending.pop(0)
        inp = inst.event(model, inp, ev, warn)
    inp = clamp(model, inp, warn)
    try:
        if args.init == "time0":
            if not model.capabilities.time0:
                raise UsageError("--init time0: only the GEXX engine has the seed's TIME0 balance")
            if abs(inp.flight.p2_psia - P_SL_PSIA) > 0.01 \
                    or abs(inp.flight.t2_degR - T_SL_DEGR) > 0.1:
                warn("--init time0 uses the seed's sea-level static guess tables; away from sea "
                     "level it starts off balance (use --init running)")
            state, d = model.time0_state(inp)
        else:
            state, d = model.initial_state(inp, running=args.init != "off")
        out = outputs(d)
        inst.start(out, inp, running=args.init != "off")
    except (RuntimeError, ValueError, ZeroDivisionError, OverflowError) as exc:
        raise UsageError(f"no steady state at this condition: {exc}") from None

    n_steps = int(math.floor(args.until / dt + 1e-9))
    if n_steps > 10_000_000:
        raise UsageError(f"--until {args.until:g} at --dt {dt:g} is {n_steps} steps; "
                         "at most 10,000,000 per run")
    late = [e for e in pending if e.time_s - dt / 2 > (n_steps - 1) * dt + 1e-12]
    if late:
        warn(f"{len(late)} --at event(s) at or after {late[0].time_s:g} s fall after the last "
             f"step (--until {args.until:g}) and are not applied")
    sink = None
    writer = None
    if args.csv:
        try:
            sink = sys.stdout if args.csv == "-" else open(args.csv, "w", newline="")
        except OSError as exc:
            raise UsageError(f"--csv {args.csv}: cannot write: {exc.strerror}") from None
        writer = csv.writer(sink, lineterminator="\n")
        writer.writerow(columns(model))
        writer.writerow([fmt(v) for v in row(model, 0.0, inp, out, inst.state.out,
                                             inst.duct_psig)])
    report = sys.stderr if args.csv == "-" else sys.stdout
    first = out
    peak_n = out.n1_pct
    wall0 = time.perf_counter()
    progress_every = max(1, n_steps // 20) if n_steps >= 50000 else 0
    for k in range(1, n_steps + 1):
        t_start = (k - 1) * dt
        changed = False
        while pending and pending[0].time_s - dt / 2 <= t_start + 1e-12:
            ev = pending.pop(0)
            new = inst.event(model, inp, ev, warn)
            changed = changed or new is not inp
            inp = new
        if changed:
            inp = clamp(model, inp, warn)
        state, out, sysout, used = inst.step(model, state, inp, dt)
        peak_n = max(peak_n, out.n1_pct)
        if writer is not None and k % args.every == 0:
            writer.writerow([fmt(v) for v in row(model, k * dt, used, out, sysout,
                                                 inst.duct_psig, inst.bus.active_text(0))])
        if progress_every and k % progress_every == 0:
            print(f"  {100 * k // n_steps:3d} %  t = {k * dt:.1f} s", file=sys.stderr)
    wall = time.perf_counter() - wall0
    if sink is not None and sink is not sys.stdout:
        sink.close()
    summary(report, model, where, dt, n_steps, wall, first, out, peak_n, args.csv)
    return 0


def _check_malfunctions(args, events: list[Event]) -> None:
    """Every mf.<id> key names an entry this engine has, with a value it takes; the TF model
    does not carry malfunctions that act on the engine model."""
    mf = [e for e in events if e.key.startswith(MF_PREFIX)]
    if not mf:
        return
    bus = load_bus([args.engine], {args.engine: systems_folder(args.engine)})
    for ev in mf:
        try:
            bus.check(mf_command(ev))
        except ValueError as exc:
            raise UsageError(f"--at {ev.time_s:g} {ev.key}={ev.value:g}: {exc}") from None
        mid = ev.key[len(MF_PREFIX):]
        if args.model == "tf" and mid in MODEL_ENTRIES and ev.value != 0.0:
            raise UsageError(f"--at {ev.time_s:g} {ev.key}: {mid} acts on the engine model; the "
                             "TF model does not carry it (in flight the propulsion moves such "
                             "an engine to its aerothermo model): use --model aerothermo")


def clamp(model, inp: EngineInputs, warn) -> EngineInputs:
    out, msgs = model.clamp_inputs(inp)
    for m in msgs:
        warn(m)
    return out


def summary(fh, model, where, dt, n_steps, wall, first, last, peak_n, csv_path) -> None:
    def line(label, o):
        sfc = tsfc(o)
        sfc_text = f"TSFC {sfc:.3f} lb/(lbf h)" if sfc == sfc else "TSFC - (net thrust <= 0)"
        speeds = (f"N {o.n1_pct:6.2f} %" if model.spools == 1
                  else f"N1 {o.n1_pct:6.2f} %  N2 {o.n2_pct:6.2f} %")
        return (f"  {label:<8} {speeds}  thrust {o.thrust_lbf:8.1f} lbf  "
                f"fuel {o.fuel_flow_pph:7.1f} pph  {sfc_text}  "
                f"EGT {degR_to_degC(o.egt_degR):6.1f} C  P3 {o.p3_psia:6.2f} psia")
    print(f"{model.p.name}: {where}", file=fh)
    print(f"  {n_steps} steps of {dt:g} s in {wall:.2f} s wall"
          + (f" ({1e6 * wall / n_steps:.0f} us/step)" if n_steps else ""), file=fh)
    print(line("initial", first), file=fh)
    if n_steps:
        print(line("final", last), file=fh)
        print(f"  peak N{'' if model.spools == 1 else '1'} {peak_n:.2f} %", file=fh)
    if csv_path and csv_path != "-":
        print(f"  time history: {csv_path}", file=fh)
