"""`python -m plugin instructor ...`: the instructor station's client, over MAVLink (the link
itself is plugin/instructor.py; the flight opens its end with `fly --instructor`).

    list                                  the malfunction catalogue, fetched over the link
    inject ENGINE ID [VALUE] [--delay S] [--ramp S]
    clear ENGINE [ID]                     one entry, or every entry of the engine
    freeze | continue                     the instructor's freeze of simulation time
    status                                the four engines' indications once
    watch [--seconds S]                   a live table of them

ENGINE is numbered 1..4 as on the link (0: all). Exit status: 0 when the command was accepted,
1 when it was refused (DENIED, UNSUPPORTED...), 2 when no answer came (or bad usage).
"""

from __future__ import annotations

import sys
import time

from .common import UsageError, guarded

ALERT_SHORT = ("ENG FAIL", "OIL P", "OIL T", "FILTER", "REV UNLK", "REV", "STARTER", "EGT",
               "AUTOSTART", "FIRE", "LOOP", "CHIP")      # ENGINE_ALERT bits, as a table says them
PHASE_NAMES = ("off", "crank", "lightoff", "start", "run", "windmill", "rundown")
NO_ANSWER, REFUSED = 2, 1


def add_parser(sub) -> None:
    ap = sub.add_parser("instructor", help="the instructor station: inject and clear "
                                           "malfunctions, freeze, watch the engines (MAVLink)")
    ap.add_argument("--connect", default="udpout:127.0.0.1:14560", metavar="URL",
                    help="the flight's endpoint (default udpout:127.0.0.1:14560)")
    ap.add_argument("--key", metavar="FILE",
                    help="sign with the key of this passphrase file (as the flight's "
                         "--instructor-key)")
    ap.add_argument("--timeout", type=float, default=3.0, metavar="S",
                    help="give up on an answer after S seconds (default 3; exit status 2)")
    cmds = ap.add_subparsers(dest="what", required=True)
    cmds.add_parser("list", help="the malfunction catalogue (index, id, system, kind)")
    p = cmds.add_parser("inject", help="insert a malfunction")
    p.add_argument("engine", metavar="ENGINE", help="1..4, or 0 for all")
    p.add_argument("id", metavar="ID", help="catalogue id (see list)")
    p.add_argument("value", metavar="VALUE", nargs="?", default="1",
                   help="severity 0..1, sensor mode 1..7 or loops 1..2 (default 1)")
    p.add_argument("--delay", default="0", metavar="S", help="onset delay, s")
    p.add_argument("--ramp", default="0", metavar="S", help="ramp time of the severity, s")
    p = cmds.add_parser("clear", help="clear one malfunction, or all of the engine")
    p.add_argument("engine", metavar="ENGINE", help="1..4, or 0 for all")
    p.add_argument("id", metavar="ID", nargs="?", help="catalogue id (none: every entry)")
    cmds.add_parser("freeze", help="freeze simulation time (the link stays alive)")
    cmds.add_parser("continue", help="continue after a freeze")
    cmds.add_parser("status", help="the engines' indications, alerts and malfunctions once")
    p = cmds.add_parser("watch", help="a live table of the engines (Ctrl-C ends it)")
    p.add_argument("--seconds", type=float, default=None, metavar="S",
                   help="stop after S seconds")
    ap.set_defaults(func=guarded(run))


def _number(name: str, text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise UsageError(f"{name} {text!r}: not a number") from None
    return v


def _engine(text: str) -> int:
    v = _number("ENGINE", text)
    if v != int(v) or v < 0:
        raise UsageError(f"ENGINE {text}: 1..4, or 0 for all")
    return int(v)


def run(args) -> int:
    from ..instructor import LinkError, Client, load_key
    if not args.timeout > 0:
        raise UsageError(f"--timeout {args.timeout}: must be above 0")
    try:
        key = load_key(args.key) if args.key else None
        client = Client(args.connect, key)
    except LinkError as exc:
        raise UsageError(str(exc)) from None
    try:
        client.heartbeat()
        return _WHAT[args.what](client, args)
    except KeyboardInterrupt:
        return 0 if args.what == "watch" else 130
    finally:
        client.close()


def _said(ack, what: str) -> int:
    from ..instructor import ACCEPTED
    if ack is None:
        print(f"{what}: no answer (is the flight running with --instructor, at this address, "
              "with the same key?)", file=sys.stderr)
        return NO_ANSWER
    extra = f" ({ack.text})" if ack.text else ""
    reason = f", reason {ack.param2}" if ack.result != ACCEPTED and ack.param2 else ""
    print(f"{what}: {ack.name}{reason}{extra}; answered in {1e3 * ack.round_trip_s:.1f} ms")
    return 0 if ack.result == ACCEPTED else REFUSED


def _catalogue(client, args):
    cat = client.catalogue(args.timeout)
    if cat is None:
        print("no catalogue came over the link (is the flight running with --instructor?)",
              file=sys.stderr)
    return cat


def _index(client, args, mid: str):
    cat = _catalogue(client, args)
    if cat is None:
        return None, None
    ids = [e.id for e in cat]
    if mid not in ids:
        raise UsageError(f"malfunction {mid!r} is not in the flight's catalogue (python -m plugin "
                         "instructor list)")
    return ids.index(mid), cat


def do_list(client, args) -> int:
    cat = _catalogue(client, args)
    if cat is None:
        return NO_ANSWER
    kinds = {0: "severity 0..1", 1: "sensor mode 1..7", 2: "loops 1..2"}
    print(f"{'index':>5}  {'id':<28} {'system':<11} {'value':<17} engines")
    for e in cat:
        engines = ",".join(str(k + 1) for k in range(8) if e.engines >> k & 1)
        print(f"{e.index:>5}  {e.id:<28} {e.system:<11} {kinds.get(e.kind, e.kind):<17} {engines}")
    return 0


def do_inject(client, args) -> int:
    from ..instructor import CMD_ENGINE_MALFUNCTION
    eng = _engine(args.engine)
    value, delay, ramp = (_number(n, t) for n, t in (("VALUE", args.value), ("--delay", args.delay),
                                                     ("--ramp", args.ramp)))
    k, _cat = _index(client, args, args.id)
    if k is None:
        return NO_ANSWER
    ack = client.command(CMD_ENGINE_MALFUNCTION, (eng, k, 1, value, delay, ramp), args.timeout)
    return _said(ack, f"inject {args.id} {value:g} on engine {eng or 'all'}")


def do_clear(client, args) -> int:
    from ..instructor import CMD_ENGINE_MALFUNCTION
    eng = _engine(args.engine)
    if args.id is None:
        ack = client.command(CMD_ENGINE_MALFUNCTION, (eng, 0, 2), args.timeout)
        return _said(ack, f"clear every malfunction of engine {eng or 'all'}")
    k, _cat = _index(client, args, args.id)
    if k is None:
        return NO_ANSWER
    ack = client.command(CMD_ENGINE_MALFUNCTION, (eng, k, 0), args.timeout)
    return _said(ack, f"clear {args.id} on engine {eng or 'all'}")


def do_freeze(client, args) -> int:
    from ..instructor import CMD_DO_PAUSE_CONTINUE
    return _said(client.command(CMD_DO_PAUSE_CONTINUE, (0,), args.timeout), "freeze")


def do_continue(client, args) -> int:
    from ..instructor import CMD_DO_PAUSE_CONTINUE
    return _said(client.command(CMD_DO_PAUSE_CONTINUE, (1,), args.timeout), "continue")


def _table(rows: dict, names: list | None) -> list[str]:
    head = (f"{'ENG':<4}{'phase':<9}{'N1 %':>6}{'N2 %':>7}{'EGT C':>7}{'FF pph':>8}{'OIL psi':>8}"
            f"{'OIL C':>7}{'OIL qt':>7}{'VIB1':>6}{'VIB2':>6}  alerts; malfunctions")
    out = [head]
    for inst in sorted(rows):
        m = rows[inst]
        alerts = [ALERT_SHORT[k] for k in range(len(ALERT_SHORT)) if m.alerts >> k & 1]
        mask = m.malfunctions
        mfs = [names[k] if names and k < len(names) else str(k) for k in range(64)
               if mask >> k & 1]
        phase = PHASE_NAMES[m.phase] if m.phase < len(PHASE_NAMES) else str(m.phase)
        out.append(f"{inst:<4}{phase:<9}{m.n1:6.1f}{m.n2:7.1f}{m.egt:7.0f}{m.fuel_flow:8.0f}"
                   f"{m.oil_pressure:8.0f}{m.oil_temperature:7.0f}{m.oil_quantity:7.1f}"
                   f"{m.vibration_n1:6.1f}{m.vibration_n2:6.1f}  {' '.join(alerts) or '-'}; "
                   f"{' '.join(mfs) or '-'}")
    return out


def do_status(client, args) -> int:
    from ..instructor import CMD_REQUEST_MESSAGE, MSG_ENGINE_INDICATION
    cat = _catalogue(client, args)
    if cat is None:
        return NO_ANSWER
    ack = client.command(CMD_REQUEST_MESSAGE, (MSG_ENGINE_INDICATION, 0), args.timeout)
    if ack is None:
        return _said(ack, "status")
    rows: dict = {}
    end = time.monotonic() + 1.0
    while time.monotonic() < end and len(rows) < 4:
        msgs = list(client.inbox) + client.poll(0.1)
        client.inbox.clear()
        for m in msgs:
            if m.get_type() == "ENGINE_INDICATION":
                rows[m.instance] = m
    if not rows:
        return _said(None, "status")
    t = max(m.time_boot_ms for m in rows.values()) / 1000.0
    print(f"t = {t:.2f} s")
    for line in _table(rows, [e.id for e in cat]):
        print(line)
    return 0


def do_watch(client, args) -> int:
    cat = _catalogue(client, args)
    if cat is None:
        return NO_ANSWER
    names = [e.id for e in cat]
    tty = sys.stdout.isatty()
    rows: dict = {}
    texts_seen = 0
    end = time.monotonic() + args.seconds if args.seconds is not None else float("inf")
    next_hb = next_draw = time.monotonic()
    heard = False
    while time.monotonic() < end:
        for m in list(client.inbox) + client.poll(0.05):
            if m.get_type() == "ENGINE_INDICATION":
                rows[m.instance] = m
                heard = True
        client.inbox.clear()
        now = time.monotonic()
        if now >= next_hb:                    # stay a peer of the endpoint (it streams to us)
            client.heartbeat()
            next_hb = now + 1.0
        if rows and now >= next_draw:
            next_draw = now + 0.5
            t = max(m.time_boot_ms for m in rows.values()) / 1000.0
            lines = [f"t = {t:.2f} s"] + _table(rows, names)
            new = client.statustexts[texts_seen:]
            texts_seen = len(client.statustexts)
            if tty:
                sys.stdout.write("\x1b[H\x1b[2J" + "\n".join(lines) + "\n"
                                 + "\n".join(client.statustexts[-5:]) + "\n")
            else:
                print("\n".join(lines + new), flush=True)
    return 0 if heard else NO_ANSWER


_WHAT = {"list": do_list, "inject": do_inject, "clear": do_clear, "freeze": do_freeze,
         "continue": do_continue, "status": do_status, "watch": do_watch}
