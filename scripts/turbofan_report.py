"""Steady-state table and slam response times of the cf6-class turbofan, as the issue reports them.

    .venv/bin/python scripts/turbofan_report.py

Grid: 0 / 20,000 / 35,000 ft x M0 / 0.5 / 0.8 x throttle 0 / 0.5 / 1, plus ISA -20 and +20 degR
at sea-level static take-off; then a slam idle -> take-off -> idle at sea level with the 14 CFR
Part 60 times Ti and Tt (lever movement to 10 % and to 90 % of the response) for N1 and thrust.
A printer of the QTG report's computations (plugin/qtg/grid.py; `python -m plugin qtg` shows
them against the public figures).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from plugin.qtg import Context  # noqa: E402
from plugin.qtg import grid  # noqa: E402


def main() -> int:
    m = Context().engine(grid.ENGINE)
    print("| alt ft | Mach | ISA dev degR | throttle | thrust lbf | TSFC lb/(lbf h) | N1 % | N2 % "
          "| EGT C | BPR | fuel pph |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for p in grid.steady_grid(m, grid.CASES):
        print(f"| {p['alt_ft']:.0f} | {p['mach']:.1f} | {p['disa_degR']:+.0f} | "
              f"{p['throttle']:.1f} | {p['thrust_lbf']:.0f} | {p['tsfc']:.3f} | {p['n1_pct']:.1f} "
              f"| {p['n2_pct']:.1f} | {p['egt_degC']:.0f} | {p['bpr']:.2f} | "
              f"{p['fuel_flow_pph']:.0f} |")
    tm = grid.slam_times(grid.slam(m))
    print(f"\nslam idle -> take-off at {grid.SLAM_UP_S:g} s, sea level static, dt "
          f"{m.p.native_dt_s:.5f} s: 95 % of take-off thrust after {tm['t95_thrust_s']:.2f} s")
    for name, q in (("thrust", "thrust"), ("N1", "n1")):
        print(f"  {name:6} acceleration Ti {tm[f'accel_ti_{q}_s']:.2f} s Tt "
              f"{tm[f'accel_tt_{q}_s']:.2f} s | deceleration Ti {tm[f'decel_ti_{q}_s']:.2f} s "
              f"Tt {tm[f'decel_tt_{q}_s']:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
