"""Issue 5 figures: the cf6-class transfer-function model against its aerothermo engine (steady
grid, slams with Part 60 times, update rates), the thrust and speed changes at a mid-slam model
switch, and below idle (start, hung start, rundown, windmill, relight). A printer of the QTG
report's computations (plugin/qtg/consistency.py; `python -m plugin qtg` shows them with their
tolerances). Run:
python scripts/tf_report.py"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from plugin.qtg import Context                            # noqa: E402
from plugin.qtg import consistency as c                   # noqa: E402


def main() -> None:
    ctx = Context()
    at, tf = c.running_models(ctx)
    worst = c.worst_steady(c.steady_points(at, tf, c.GRID))
    print(f"steady grid ({len(c.GRID)} points), worst relative errors:")
    for k, v in worst.items():
        print(f"  {k:6s} {100 * v[0]:.2f} % at {v[1]:g} ft M{v[2]:g} throttle {v[3]:g}")
    for alt, mach in c.SLAM_CONDITIONS:
        r = c.slam_pair(at, tf, alt, mach)
        dev = 100 * r["max_dev_lbf"] / c.RATED_LBF
        print(f"slams {alt:g} ft M{mach:g}: thrust within {dev:.1f} % of rated")
        for name in ("accel", "decel"):
            (ia, ta), (ib, tb) = r["times"][("aerothermo", name, "thrust")], \
                r["times"][("tf", name, "thrust")]
            print(f"  {name}: Ti {ia:.2f} -> {ib:.2f} s ({100 * (ib / ia - 1):+.0f} %), "
                  f"Tt {ta:.2f} -> {tb:.2f} s ({100 * (tb / ta - 1):+.0f} %)")
    traces = c.rate_traces(tf, c.condition(at, 0.0, 0.0), (30, 60, 120, 240))
    for hz in (30, 60, 120):
        dev = c.rate_deviation(traces, 240, hz)["thrust_lbf"]
        print(f"update rate {hz} Hz against 240 Hz: thrust within {100 * dev / c.RATED_LBF:.2f} % "
              "of rated")
    sw = c.switch_figures(ctx)
    worst_f = max(0.0, *(f["thrust_beyond_lbf"] for f in sw))
    worst_n = max(max(f["n1_pct"], f["n2_pct"]) for f in sw)
    print(f"mid-slam switches ({len(sw)}): thrust change beyond the frame's own "
          f"{100 * worst_f / c.RATED_LBF:.2f} % of rated, speeds {worst_n:.2f} % in the switch "
          "frame")
    print("below idle, aerothermo -> TF:")
    res = {m: c.subidle_figures(ctx, m)[0] for m in ("aerothermo", "tf")}
    for k, a in res["aerothermo"].items():
        b = res["tf"][k]
        print(f"  {k}: {a:.1f} -> {b:.1f} ({100 * (b / a - 1):+.1f} %)")


if __name__ == "__main__":
    main()
