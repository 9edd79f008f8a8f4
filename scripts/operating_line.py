"""The steady operating line of a turbofan for its EEC's N2 demand (control.toml alt_mach,
alt_n1c_pct, alt_n2c_pct): corrected N2 against corrected N1 at a few flight conditions, solved
from the engine's own steady states with the lever asking each corrected N1 directly (no ratings)
and the idle governors and minimum-fuel limits out of the way, so that the line runs on below idle.

    .venv/bin/python scripts/operating_line.py [ENGINE]        # prints the TOML block

Run it again after any change of the engine's maps or design, and paste the block into
control.toml (tests/test_fadec.py checks that the table matches the engine within 0.3 % N2).
"""

from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from plugin.atmosphere import flight_condition  # noqa: E402
from plugin.engines import load_engine  # noqa: E402
from plugin.interfaces import engine_inputs  # noqa: E402
from plugin.units import T_SL_DEGR  # noqa: E402

# (Mach, altitude ft): where each line is solved (altitude moves the line by less than 0.1 %)
CONDITIONS = ((0.0, 0.0), (0.3, 0.0), (0.5, 20000.0), (0.8, 35000.0))
N1C_PCT = tuple(range(20, 115, 5))
N1C_LO, N1C_HI = 10.0, 120.0
EXTRAPOLATE_BELOW_PCT = 40.0           # lower points that do not solve are extrapolated           # the generator's lever: corrected N1 from 10 to 120 %


def line_model(engine: str = "cf6-class"):
    at = load_engine(engine).running_model
    c = at.p.control
    zero = tuple(0.0 for _ in c.flight_idle_n2_pct)
    c = replace(c, ratings=None, n1c_idle_pct=N1C_LO, n1c_max_pct=N1C_HI, n2_min_pct=0.0,
                flight_idle_n2_pct=zero, approach_idle_n2_pct=zero, wf_min_pph=0.1 * c.wf_min_pph,
                ru_decel=tuple(0.3 * v for v in c.ru_decel))
    return type(at)(replace(at.p, control=c))


def line(m, mach: float, alt_ft: float) -> list[float]:
    fc = flight_condition(alt_ft, mach, 0.0, m.p.inlet_recovery)
    rt = math.sqrt(fc.t2_degR / T_SL_DEGR)
    out = []
    for n1c in reversed(N1C_PCT):                  # from the top: continuation downwards
        lever = (n1c - N1C_LO) / (N1C_HI - N1C_LO)
        inp = engine_inputs(lever, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach)
        try:
            _, o = m.initial_state(inp)
            got = 100.0 * o.n1_rpm / m.p.n1_design_rpm / rt
        except RuntimeError:
            got = math.nan
        if not abs(got - n1c) <= 0.05 and n1c <= EXTRAPOLATE_BELOW_PCT and len(out) >= 2:
            # far below idle in an airstream (the fan windmills faster, or no steady state):
            # the line continued linearly; the EEC's idle governs long before
            out.append(2.0 * out[-1] - out[-2])
            continue
        if not abs(got - n1c) <= 0.05:
            raise RuntimeError(f"M{mach} {alt_ft:g} ft: N1c {n1c} % asked, {got:.2f} % solved "
                               "(a limiter governs)")
        out.append(100.0 * o.n2_rpm / m.p.n2_design_rpm / rt)
    return out[::-1]


def main(argv: list[str]) -> int:
    m = line_model(argv[0] if argv else "cf6-class")
    print("alt_mach = [" + ", ".join(f"{c[0]:g}" for c in CONDITIONS) + "]")
    n1 = [f"{v:.1f}" for v in N1C_PCT]
    print("alt_n1c_pct = [" + ", ".join(n1[:10]) + ",")
    print("               " + ", ".join(n1[10:]) + "]")
    print("alt_n2c_pct = [")
    for mach, alt in CONDITIONS:
        vals = [f"{v:.3f}" for v in line(m, mach, alt)]
        print(f"    # M{mach:g}, {alt:,.0f} ft")
        print("    " + ", ".join(vals[:10]) + ",")
        print("    " + ", ".join(vals[10:]) + ",")
    print("]")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
