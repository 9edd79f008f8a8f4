"""GEXX against Table A3, as a picture: writes logs/table_a3.svg (standard library only).

    .venv/bin/python scripts/plot_table_a3.py [OUT.svg]

Runs the engine command line through Table A2 (as tests/test_table_a3.py does) and draws, for six
quantities, the model's trace at every step (line) over the 104 printed rows of Table A3 (dots).
"""

from __future__ import annotations

import csv
import io
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from a3_harness import printed_rows  # noqa: E402

PANELS = [("XNH", "n_rpm", "speed, rpm"), ("P3", "p3_psia", "P3, psia"),
          ("W2", "w2_lbm_s", "airflow W2, lb/s"), ("ZWFM", "wf_pph", "fuel flow, pph"),
          ("ZA8", "a8_in2", "nozzle area A8, in2"), ("ZVSV2", "vsv_deg", "VSV, deg")]
W, H, PAD = 420, 230, 56


def run_model() -> list[dict]:
    cmd = [sys.executable, "-m", "plugin", "engine", "gexx", "--init", "time0", "--at", "0",
           "pla=100", "--at", "1.04", "pla=70", "--at", "10.02", "pla=100", "--until", "20.04",
           "--csv", "-"]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return list(csv.DictReader(io.StringIO(out)))


def panel(x0: float, y0: float, title: str, line: list[tuple[float, float]],
          dots: list[tuple[float, float]]) -> str:
    ys = [y for _, y in line] + [y for _, y in dots]
    lo, hi = min(ys), max(ys)
    span = (hi - lo) or 1.0
    lo, hi = lo - 0.05 * span, hi + 0.05 * span

    def px(t: float, y: float) -> tuple[float, float]:
        return (x0 + PAD + (W - PAD - 10) * t / 20.0,
                y0 + H - 30 - (H - 50) * (y - lo) / (hi - lo))

    pts = " ".join(f"{a:.1f},{b:.1f}" for a, b in (px(t, y) for t, y in line))
    parts = [f'<rect x="{x0 + PAD}" y="{y0 + 20}" width="{W - PAD - 10}" height="{H - 50}" '
             'fill="none" stroke="#999"/>',
             f'<text x="{x0 + PAD}" y="{y0 + 14}" font-size="13">{title}</text>',
             f'<polyline points="{pts}" fill="none" stroke="#1f77b4" stroke-width="1.2"/>']
    for t, y in dots:
        a, b = px(t, y)
        parts.append(f'<circle cx="{a:.1f}" cy="{b:.1f}" r="2.2" fill="#d62728"/>')
    for frac in (0.0, 0.5, 1.0):
        v = lo + frac * (hi - lo)
        _, b = px(0.0, v)
        parts.append(f'<text x="{x0 + PAD - 4}" y="{b + 4:.1f}" font-size="10" '
                     f'text-anchor="end">{v:.6g}</text>')
    for t in (0, 5, 10, 15, 20):
        a, _ = px(t, lo)
        parts.append(f'<text x="{a:.1f}" y="{y0 + H - 14}" font-size="10" '
                     f'text-anchor="middle">{t} s</text>')
    return "\n".join(parts)


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else ROOT / "logs" / "table_a3.svg"
    hist = run_model()
    rows = printed_rows(hist)
    with open(ROOT / "tests" / "data" / "table_a3.csv") as fh:
        ref = list(csv.DictReader(fh))
    dt = 0.02
    body = []
    for i, (a3, col, title) in enumerate(PANELS):
        # model rows at the seed's time labels (model time - dt, see a3_harness)
        line = [(float(r["time_s"]) - dt, float(r[col])) for r in hist[1:]]
        if col in ("n_rpm", "wf_pph", "a8_in2", "vsv_deg"):    # printed from the next row
            line = [(float(r["time_s"]) - 2 * dt, float(r[col])) for r in hist[2:]]
        dots = [(float(r["TIME"]), float(r[a3])) for r in ref]
        body.append(panel((i % 2) * W, (i // 2) * H, f"{title}: model (line), Table A3 (dots)",
                          [(t, y) for t, y in line if 0.0 <= t <= 20.0], dots))
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * W}" height="{3 * H + 24}" '
           f'font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>\n'
           + "\n".join(body)
           + f'\n<text x="10" y="{3 * H + 16}" font-size="11">GEXX (AIR4548B Appendix A) through '
           'Table A2: PLA 100, 70 from 1.02 s, 100 from 10 s; ' + f'{len(rows)} printed rows</text>'
           '</svg>\n')
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(svg)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
