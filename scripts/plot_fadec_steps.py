"""Lever steps of the cf6-class EEC as a picture: writes logs/fadec_steps.svg (standard library
only).

    .venv/bin/python scripts/plot_fadec_steps.py [--before CSV] [OUT.svg]

Four panels (N1, N2, EGT, net thrust) of the step the FADEC issue (16) quoted: 10,000 ft / M0.45,
throttle idle at 0 s, 0.75 at 5 s, 40 s flown, as `python -m plugin engine cf6-class --alt-ft
10000 --mach 0.45 --at 0 throttle=0 --at 5 throttle=0.75 --until 40 --csv FILE` writes it.
Now (blue) is flown here; --before draws a CSV of the same command from an earlier version in
orange (the closing note of issue 16 made one from the commit before it), each trace with its
own steady values as dotted lines. The lever's meaning changed in between: 0.75 asked corrected
N1 80 % before, and asks 94 % now (between idle and the climb rating, ratings.toml).
"""

from __future__ import annotations

import csv
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from plugin.svg import PANEL_H as H, PANEL_W as W, panel, panels_svg  # noqa: E402

COLOURS = {"now": "#1f77b4", "before": "#ff7f0e"}
COMMAND = ["engine", "cf6-class", "--alt-ft", "10000", "--mach", "0.45", "--at", "0",
           "throttle=0", "--at", "5", "throttle=0.75", "--until", "40", "--every", "6"]
FIELDS = [("n1_pct", "N1", "%"), ("n2_pct", "N2", "%"), ("egt_degR", "EGT", "degC"),
          ("thrust_lbf", "net thrust", "lbf")]


def read(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def value(row: dict, field: str, unit: str) -> float:
    v = float(row[field])
    return v / 1.8 - 273.15 if unit == "degC" else v


def main(argv: list[str]) -> int:
    before = None
    if argv[:1] == ["--before"]:
        if len(argv) < 2:
            print("error: --before needs a CSV file", file=sys.stderr)
            return 2
        before, argv = Path(argv[1]), argv[2:]
        if not before.is_file():
            print(f"error: {before}: no such file", file=sys.stderr)
            return 2
    out = Path(argv[0]) if argv else ROOT / "logs" / "fadec_steps.svg"
    with tempfile.TemporaryDirectory() as tmp:
        now_csv = Path(tmp) / "now.csv"
        subprocess.run([sys.executable, "-m", "plugin", *COMMAND, "--csv", str(now_csv)],
                       cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        runs = {"now": read(now_csv)}
    if before is not None:
        runs["before"] = read(before)
    body = []
    for i, (field, title, unit) in enumerate(FIELDS):
        lines = {k: [(float(r["time_s"]), value(r, field, unit)) for r in rows]
                 for k, rows in runs.items()}
        dots = [(t, line[-1][1]) for line in lines.values() for t, _ in line[::20]]
        t_end = max(line[-1][0] for line in lines.values())
        body.append(panel((i % 2) * W, (i // 2) * H, f"10,000 ft M0.45, idle -> 0.75: {title}",
                          t_end, lines, COLOURS, dots=dots, unit=unit))
    caption = (f'cf6-class EEC: now (<tspan fill="{COLOURS["now"]}">blue</tspan>)'
               + (f', before issue 16 (<tspan fill="{COLOURS["before"]}">orange</tspan>)'
                  if before is not None else "")
               + '; dots: each run\'s final (steady) value')
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(panels_svg(body, 2, 2, caption))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
