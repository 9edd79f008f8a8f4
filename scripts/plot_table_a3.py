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
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
from a3_harness import printed_rows  # noqa: E402

from plugin.svg import PANEL_H as H, PANEL_W as W, panel, panels_svg  # noqa: E402

PANELS = [("XNH", "n_rpm", "speed, rpm"), ("P3", "p3_psia", "P3, psia"),
          ("W2", "w2_lbm_s", "airflow W2, lb/s"), ("ZWFM", "wf_pph", "fuel flow, pph"),
          ("ZA8", "a8_in2", "nozzle area A8, in2"), ("ZVSV2", "vsv_deg", "VSV, deg")]


def run_model() -> list[dict]:
    cmd = [sys.executable, "-m", "plugin", "engine", "gexx", "--init", "time0", "--at", "0",
           "pla=100", "--at", "1.04", "pla=70", "--at", "10.02", "pla=100", "--until", "20.04",
           "--csv", "-"]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return list(csv.DictReader(io.StringIO(out)))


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
                          20.0, {"model": [(t, y) for t, y in line if 0.0 <= t <= 20.0]},
                          {"model": "#1f77b4"}, dots))
    svg = panels_svg(body, 2, 3, "GEXX (AIR4548B Appendix A) through Table A2: PLA 100, 70 from "
                     f"1.02 s, 100 from 10 s; {len(rows)} printed rows")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(svg)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
