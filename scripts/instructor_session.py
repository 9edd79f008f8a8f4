"""A scripted instructor session, recorded: flies scripts/b747p_instructor_session.xml in real
time with the instructor station open, and from a station on the link (plugin.instructor.Client)
at set simulation times: a nacelle fire on engine 3, INJECT_FAILURE OFF (a flameout) on engine 2,
a freeze of 3 s, the fire and the flameout cleared, then an HPC deterioration ramped in on engine
1. Prints each command's answer and round trip, and the recording's path (events and traces:
open it with python -m plugin view FILE).

    .venv/bin/python scripts/instructor_session.py [--out logs/instructor_session.rrd] [--until 75]
"""

from __future__ import annotations

import argparse
import re
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from plugin import instructor as ins  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "logs" / "instructor_session.rrd"))
    ap.add_argument("--until", type=float, default=75.0, help="simulation time to stop at, s")
    args = ap.parse_args()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fly = subprocess.Popen([sys.executable, "-m", "plugin", "fly",
                            str(ROOT / "scripts" / "b747p_instructor_session.xml"),
                            "--instructor", "udpin:127.0.0.1:0", "--realtime", "--rerun",
                            args.out], cwd=ROOT, stderr=subprocess.PIPE, text=True)
    port = None
    for line in fly.stderr:
        m = re.search(r"listening on udpin:127\.0\.0\.1:(\d+)", line)
        if m:
            port = int(m.group(1))
            break
    if port is None:
        print("the flight did not open its endpoint", file=sys.stderr)
        return 2
    c = ins.Client(f"udpout:127.0.0.1:{port}")
    c.heartbeat()
    cat = [e.id for e in c.catalogue()]
    plan = [(10.0, "engine-fire on engine 3", ins.CMD_ENGINE_MALFUNCTION,
             (3, cat.index("engine-fire"), 1, 1.0, 0, 0)),
            (15.0, "INJECT_FAILURE OFF on engine 2", ins.CMD_INJECT_FAILURE, (101, 1, 2)),
            (25.0, "freeze", ins.CMD_DO_PAUSE_CONTINUE, (0,)),
            (25.0, "continue (after 3 s)", ins.CMD_DO_PAUSE_CONTINUE, (1,)),
            (35.0, "clear engine 3", ins.CMD_ENGINE_MALFUNCTION, (3, 0, 2)),
            (40.0, "INJECT_FAILURE OK on engine 2 (clear)", ins.CMD_INJECT_FAILURE, (101, 0, 2)),
            (45.0, "hpc-deterioration 0.8 on engine 1, ramp 15 s", ins.CMD_ENGINE_MALFUNCTION,
             (1, cat.index("hpc-deterioration"), 1, 0.8, 0, 15))]
    t_sim, rts, hb = 0.0, [], time.monotonic()
    while t_sim < args.until and fly.poll() is None:
        for m in c.poll(0.1):
            if m.get_type() == "ENGINE_INDICATION":
                t_sim = m.time_boot_ms / 1000.0
        if time.monotonic() - hb > 1.0:
            c.heartbeat()
            hb = time.monotonic()
        while plan and t_sim >= plan[0][0]:
            _, what, cmd, params = plan.pop(0)
            if what.startswith("continue"):
                time.sleep(3.0)
            ack = c.command(cmd, params)
            if ack is not None:
                rts.append(ack.round_trip_s)
            print(f"t = {t_sim:5.1f} s  {what}: "
                  + (f"{ack.name} in {1e3 * ack.round_trip_s:.1f} ms" if ack else "no answer"),
                  flush=True)
    for text in c.statustexts:
        print(f"  STATUSTEXT {text}")
    fly.send_signal(signal.SIGINT)
    fly.wait(timeout=60)
    if rts:
        print(f"ACK round trips: median {1e3 * statistics.median(rts):.1f} ms, max "
              f"{1e3 * max(rts):.1f} ms over {len(rts)} commands")
    print(f"recording: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
