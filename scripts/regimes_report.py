"""Sub-idle figures of gexx and cf6-class: ground start, rundown, windmill and relight, computed by
the validation report's code (plugin/qtg/start.py, plugin/qtg/runs.py), the same engine models the
command line uses. Run: python scripts/regimes_report.py"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from plugin.engines import load_engine  # noqa: E402
from plugin.qtg.runs import degC, first_time, fly, inputs_at  # noqa: E402
from plugin.qtg.start import ground_start, rundown_s  # noqa: E402


def main() -> int:
    for name in ("gexx", "cf6-class"):
        m = load_engine(name)
        _, f = ground_start(m, 120.0, fuel_at_n2_pct=None, fuel_at_s=10.0)
        print(f"{name}: light-off {f['light_up_after_fuel_s']:.1f} s after fuel; cut-out "
              f"{f['starter_cutout_s']:.1f} s; stable idle {f['stable_idle_after_starter_s']:.1f} s"
              f" after starter on (N2 {f['idle_n2_pct']:.1f} %); peak start EGT "
              f"{f['peak_egt_C']:.0f} C (idle {f['idle_egt_C']:.0f} C, limit "
              f"{degC(m.data.start_egt_limit_degR):.0f} C)")
        print(f"  rundown idle -> 5 % N2: {rundown_s(m):.1f} s")
        lo = m.lever_range[0]
        for alt, mach in ((35000, 0.8), (10000, 0.5), (10000, 0.95)):
            inp = inputs_at(m, alt, mach, lo)
            o = fly(m, inp, [(0.5, dict(cutoff=True))], 120.0, dt_s=0.02)[-1][1]
            nref = (50 * mach if mach <= 0.4 else 20 + 33 * (mach - 0.4)) \
                * math.sqrt(inp.flight.t2_degR / 518.67)
            print(f"  windmill {alt} ft M{mach}: N1 {o.n1_pct:.1f} % N2 {o.n2_pct:.1f} % (referred "
                  f"relation {nref:.1f} %, band {0.6 * nref:.1f}-{1.4 * nref:.1f}); thrust "
                  f"{o.thrust_lbf:.0f} lbf")
            # the same engine shut down at rest in the airstream: it breaks away and windmills
            r = fly(m, inputs_at(m, alt, mach, lo, cutoff=True), [], 120.0, running=False,
                    dt_s=0.02)[-1][1]
            print(f"    from rest: N1 {r.n1_pct:.1f} % N2 {r.n2_pct:.1f} % after 120 s; thrust "
                  f"{r.thrust_lbf:.0f} lbf")
        for alt, mach, st in ((20000, 0.75, False), (35000, 0.45, False), (15000, 0.45, True)):
            ev = [(0.5, dict(cutoff=True)), (60.5, dict(cutoff=False, ignition=True, starter=st))]
            rows = fly(m, inputs_at(m, alt, mach, lo), ev, 150.5, dt_s=0.02)
            lit = first_time(rows, lambda o: o.lit, 60.5 + 1e-9)
            run_t = first_time(rows, lambda o: o.phase == "run", 60.5 + 1e-9)
            print(f"  relight {alt} ft M{mach}{' starter' if st else ''}: "
                  + (f"light-off {lit - 60.5:.1f} s, idle {run_t - 60.5:.1f} s after fuel"
                     if run_t else "no relight"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
