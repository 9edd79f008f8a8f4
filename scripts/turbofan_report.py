"""Steady-state table and slam response times of the cf6-class turbofan, as the issue reports them.

    .venv/bin/python scripts/turbofan_report.py

Grid: 0 / 20,000 / 35,000 ft x M0 / 0.5 / 0.8 x throttle 0 / 0.5 / 1, plus ISA -20 and +20 degR
at sea-level static take-off; then a slam idle -> take-off -> idle at sea level with the 14 CFR
Part 60 times Ti and Tt (lever movement to 10 % and to 90 % of the response) for N1 and thrust.
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from plugin.atmosphere import flight_condition  # noqa: E402
from plugin.engines import load_engine  # noqa: E402
from plugin.interfaces import engine_inputs, with_lever  # noqa: E402


def inputs(model, alt, mach, thr, disa=0.0):
    fc = flight_condition(alt, mach, disa, model.p.inlet_recovery)
    return engine_inputs(thr, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach)


def times(t, y, t0):
    y0, y1 = y[t < t0][-1], y[-1]
    frac = (y - y0) / (y1 - y0)
    a = t >= t0
    return t[a][np.argmax(frac[a] >= 0.1)] - t0, t[a][np.argmax(frac[a] >= 0.9)] - t0


def main() -> int:
    m = load_engine("cf6-class")
    print("| alt ft | Mach | ISA dev degR | throttle | thrust lbf | TSFC lb/(lbf h) | N1 % | N2 % "
          "| EGT C | BPR | fuel pph |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    cases = [(a, mc, 0.0, t) for a, mc, t in itertools.product((0.0, 20000.0, 35000.0),
                                                               (0.0, 0.5, 0.8), (0.0, 0.5, 1.0))]
    cases += [(0.0, 0.0, -20.0, 1.0), (0.0, 0.0, 20.0, 1.0)]
    for alt, mach, disa, thr in cases:
        _, o = m.initial_state(inputs(m, alt, mach, thr, disa))
        tsfc = o.wf_pph / o.thrust_lbf if o.thrust_lbf > 1.0 else float("nan")
        print(f"| {alt:.0f} | {mach:.1f} | {disa:+.0f} | {thr:.1f} | {o.thrust_lbf:.0f} | "
              f"{tsfc:.3f} | {o.n1_pct:.1f} | {o.n2_pct:.1f} | {o.egt_degR / 1.8 - 273.15:.0f} | "
              f"{o.bpr:.2f} | {o.wf_pph:.0f} |")
    dt = m.p.native_dt_s
    inp0 = inputs(m, 0.0, 0.0, 0.0)
    s, _ = m.initial_state(inp0)
    rows = []
    for k in range(1, int(round(30.0 / dt)) + 1):
        t0 = (k - 1) * dt
        lever = 1.0 if 1.0 - dt / 2 <= t0 < 15.0 - dt / 2 else 0.0
        s, o = m.step(s, with_lever(inp0, lever), dt)
        rows.append((k * dt, o.thrust_lbf, o.n1_pct))
    r = np.array(rows)
    acc, dec = r[r[:, 0] < 15.0], r[r[:, 0] >= 14.0]
    t95 = r[np.argmax(r[:, 1] >= 0.95 * 58000.0), 0] - 1.0
    print(f"\nslam idle -> take-off at 1 s, sea level static, dt {dt:.5f} s: "
          f"95 % of take-off thrust after {t95:.2f} s")
    for name, col in (("thrust", 1), ("N1", 2)):
        ti, tt = times(acc[:, 0], acc[:, col], 1.0)
        di, dtt = times(dec[:, 0], dec[:, col], 15.0)
        print(f"  {name:6} acceleration Ti {ti:.2f} s Tt {tt:.2f} s | deceleration Ti {di:.2f} s "
              f"Tt {dtt:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
