"""The systems around the engines as pictures (standard library only): flies the cold-soaked start
and the rejected take-offs with and without reverse and writes

    logs/systems_cold_start.svg   engine 3 of b747p_cold_soak_start: N2, EGT true and indicated,
                                  oil temperature, pressure and quantity, ground speed
    logs/systems_rto.svg          b747p_rejected_takeoff(_reverse): ground speed and distance
                                  with and without reverse, engine 0's net thrust, reverser
                                  position, N1, EGT true and indicated

    .venv/bin/python scripts/plot_systems.py [OUT_DIR]      (about 2 minutes)
"""

from __future__ import annotations

import csv
import io
import sys
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from plugin.__main__ import main                    # noqa: E402
from plugin.svg import PANEL_H as H, PANEL_W as W, panel, panels_svg  # noqa: E402

BLUE, ORANGE, GREY = "#1f77b4", "#ff7f0e", "#7f7f7f"


def fly(script: str, *args: str, every: int = 6) -> list[dict]:
    print(f"flying {script} ...", file=sys.stderr, flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "f.csv"
        with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()):
            rc = main(["fly", str(ROOT / "scripts" / script), "--no-rerun", "--csv", str(out),
                       "--every", str(every), *args])
        if rc != 0:
            raise SystemExit(f"{script}: fly exited {rc}")
        return list(csv.DictReader(out.open()))


def series(rows, key, scale=1.0, t0=0.0):
    return [(float(r["time_s"]) - t0, scale * float(r[key])) for r in rows
            if float(r["time_s"]) >= t0]


def distance(rows, t0):
    d, out, last = 0.0, [], None
    for r in rows:
        t, v = float(r["time_s"]), float(r["velocities/vg-fps"])
        if t < t0:
            continue
        if last is not None:
            d += 0.5 * (v + last[1]) * (t - last[0])
        out.append((t - t0, d))
        last = (t, v)
    return out


def write(path: Path, spec, t_end: float, colours: dict, caption: str) -> Path:
    """Six panels (title, {name: line}, unit) in two columns, one SVG file."""
    body = [panel((k % 2) * W, (k // 2) * H, title, t_end, lines, colours, unit=unit)
            for k, (title, lines, unit) in enumerate(spec)]
    path.write_text(panels_svg(body, 2, 3, caption))
    return path


def cold_start(out_dir: Path) -> Path:
    rows = fly("b747p_cold_soak_start.xml", every=60)       # 2 Hz over 10 minutes
    e = "propulsion/engine[3]/"
    t_end = float(rows[-1]["time_s"])
    spec = [("N2 %", {"N2": series(rows, e + "n2")}, "%"),
            ("EGT: true (blue), indicated (orange)",
             {"true": series(rows, e + "egt-degC"), "ind": series(rows, e + "indicated/egt-degC")},
             "C"),
            ("oil temperature: true, indicated", {
                "true": series(rows, e + "oil-temperature-degC"),
                "ind": series(rows, e + "indicated/oil-temperature-degC")}, "C"),
            ("oil pressure", {"true": series(rows, e + "oil-pressure-psi")}, "psi"),
            ("oil quantity: true, indicated", {
                "true": series(rows, e + "oil-quantity-qt"),
                "ind": series(rows, e + "indicated/oil-quantity-qt")}, "qt"),
            ("ground speed", {"true": series(rows, "velocities/vg-fps", 0.592484)}, "kt")]
    return write(out_dir / "systems_cold_start.svg", spec, t_end,
                 {"N2": BLUE, "true": BLUE, "ind": ORANGE},
                 "b747p_cold_soak_start, engine 3 (started first): OAT -10 C, engines started 3, "
                 "2, 1, 0, take-off power once every engine's indicated oil temperature reads "
                 "40 C")


def rto(out_dir: Path) -> Path:
    plain = fly("b747p_rejected_takeoff.xml")
    rev = fly("b747p_rejected_takeoff_reverse.xml")
    vc = [float(r["velocities/vc-kts"]) for r in rev]
    t_abort = float(rev[vc.index(max(vc))]["time_s"])          # the abort at 120 kt
    t0 = t_abort - 2.0
    t_end = 16.0
    e = "propulsion/engine[0]/"

    def cut(line):
        return [(t, y) for t, y in line if t <= t_end]
    spec = [("ground speed: with reverse (blue), without (grey)", {
                "rev": cut(series(rev, "velocities/vg-fps", 0.592484, t0)),
                "plain": cut(series(plain, "velocities/vg-fps", 0.592484, t0))}, "kt"),
            ("distance from 2 s before the abort", {
                "rev": cut(distance(rev, t0)), "plain": cut(distance(plain, t0))}, "ft"),
            ("engine 0 net thrust", {"rev": cut(series(rev, e + "thrust-lbs", 1.0, t0)),
                                      "plain": cut(series(plain, e + "thrust-lbs", 1.0, t0))},
             "lbf"),
            ("engine 0 reverser position", {
                "rev": cut(series(rev, e + "reverser-position-norm", 1.0, t0))}, ""),
            ("engine 0 N1", {"rev": cut(series(rev, e + "n1", 1.0, t0)),
                             "plain": cut(series(plain, e + "n1", 1.0, t0))}, "%"),
            ("engine 0 EGT with reverse: true (blue), indicated (orange)", {
                "rev": cut(series(rev, e + "egt-degC", 1.0, t0)),
                "ind": cut(series(rev, e + "indicated/egt-degC", 1.0, t0))}, "C")]
    return write(out_dir / "systems_rto.svg", spec, t_end,
                 {"rev": BLUE, "plain": GREY, "ind": ORANGE},
                 "rejected take-off at 120 kt, maximum brakes: with maximum reverse "
                 "(b747p_rejected_takeoff_reverse) and without (b747p_rejected_takeoff); time from "
                 "2 s before the abort")


if __name__ == "__main__":
    out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "logs"
    out_dir.mkdir(parents=True, exist_ok=True)
    for p in (cold_start(out_dir), rto(out_dir)):
        print(p)
