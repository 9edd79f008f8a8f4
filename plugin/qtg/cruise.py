"""14 CFR Part 60 Appendix A 1.d.3, cruise snapshot: N1, fuel flow and TSFC at the thrust a 747-400
needs in long-range cruise, against the public cruise figures.

The references (ratings.md section 3): the 747-400F FCOM long-range-cruise table (CF6-80C2B1F,
N1 and fuel flow per engine, [V]), the thrust per engine derived there from a drag polar fitted to
those tables ([I]), TSFC 0.55-0.56 at LRC ([I], same section) and 0.56-0.58 for the CF6-80C2
class (plausibility.md). Part 60's tolerances: +-5 % N1, +-5 % fuel flow. The engine is set to the
derived thrust (throttle found on its steady states), then N1 and fuel flow are compared.
"""

from __future__ import annotations

from . import Band, Plot, QtgTest, Result, Series
from .runs import inputs_at

ENGINE = "cf6-class"
TOL_FRAC = 0.05
TSFC_BAND = (0.55, 0.58)      # ratings.md 3.3 (LRC, [I]) to plausibility.md (CF6-80C2 class)
# (label, altitude ft, Mach, thrust per engine lbf [I], N1 % [V], fuel flow pph per engine [V])
POINTS = (
    ("FL350 600 klb", 35000.0, 0.845, 9000.0, 89.5, 4963.0),
    ("FL310 720 klb", 31000.0, 0.844, 10800.0, 90.9, 6025.0),
)
SOURCE = ("747-400F FCOM PI.21.2 long-range cruise via ratings.md 3.1 (N1, fuel flow [V]); thrust "
          "per engine from the polar of ratings.md 3.3 [I]; TSFC band ratings.md 3.3 and "
          "plausibility.md; tolerances 14 CFR Part 60 1.d.3")


def throttle_for(eng, alt: float, mach: float, thrust_lbf: float) -> float | None:
    """Throttle whose steady state gives thrust_lbf there (bisection), None if out of reach."""
    def thrust(thr: float) -> float:
        return eng.initial_state(inputs_at(eng, alt, mach, eng.lever_from_throttle(thr)))[1] \
            .thrust_lbf
    lo, hi = 0.0, 1.0
    if not thrust(lo) <= thrust_lbf <= thrust(hi):
        return None
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if thrust(mid) < thrust_lbf else (lo, mid)
    return 0.5 * (lo + hi)


def run(ctx) -> list[Result]:
    out = []
    for model in ctx.models:
        eng = ctx.engine(ENGINE, model)
        meas, ref, ok = {}, {}, True
        rows = []
        for label, alt, mach, thrust, n1_ref, ff_ref in (POINTS[:1] if ctx.quick else POINTS):
            ctx.progress(f"cruise {label} {model}")
            thr = throttle_for(eng, alt, mach, thrust)
            if thr is None:
                meas[label] = {"throttle": None, "note": f"{thrust:.0f} lbf out of reach"}
                ok = False
                continue
            _, d = eng.initial_state(inputs_at(eng, alt, mach, eng.lever_from_throttle(thr)))
            tsfc = d.fuel_flow_pph / d.thrust_lbf
            meas[label] = {"throttle": round(thr, 4), "thrust_lbf": round(d.thrust_lbf, 1),
                           "n1_pct": round(d.n1_pct, 2), "fuel_flow_pph": round(d.fuel_flow_pph, 1),
                           "tsfc": round(tsfc, 4)}
            ref[label] = {"thrust_lbf": thrust, "n1_pct": n1_ref, "fuel_flow_pph": ff_ref,
                          "tsfc": list(TSFC_BAND)}
            ok &= abs(d.n1_pct - n1_ref) <= TOL_FRAC * n1_ref
            ok &= abs(d.fuel_flow_pph - ff_ref) <= TOL_FRAC * ff_ref
            ok &= TSFC_BAND[0] <= tsfc <= TSFC_BAND[1]
            rows.append((len(rows) + 1, d.n1_pct, n1_ref, d.fuel_flow_pph, ff_ref, tsfc))
        out.append(Result(
            f"part60-1d3-cruise-{model}", "Cruise snapshot (Part 60 1.d.3)",
            "; ".join(f"{lb}: {a:,.0f} ft M{m}, ISA, {f:,.0f} lbf per engine" for lb, a, m, f, _, _
                      in (POINTS[:1] if ctx.quick else POINTS)),
            meas, ref, "N1 +-5 %, fuel flow +-5 % (Part 60 1.d.3); TSFC within the public band",
            SOURCE, "public", ok, _plots(rows), model))
    return out


def _plots(rows) -> list[Plot]:
    x = [r[0] for r in rows]
    plots = []
    for title, unit, k_meas, k_ref, tol in (("N1", "%", 1, 2, TOL_FRAC),
                                            ("fuel flow", "pph", 3, 4, TOL_FRAC)):
        ref = [r[k_ref] for r in rows]
        plots.append(Plot(f"Cruise {title}: measured and FCOM +-5 %", "cruise point (1: FL350, "
                          "2: FL310)", f"{title} {unit}",
                          [Series("measured", x, [r[k_meas] for r in rows], points=True)],
                          [Band("FCOM +-5 %", [v * (1 - tol) for v in ref],
                                [v * (1 + tol) for v in ref], x)]))
    plots.append(Plot("Cruise TSFC", "cruise point (1: FL350, 2: FL310)", "TSFC lb/(lbf h)",
                      [Series("measured", x, [r[5] for r in rows], points=True)],
                      [Band("public band", TSFC_BAND[0], TSFC_BAND[1])]))
    return plots


TESTS = [QtgTest("part60-1d3", "Part 60 1.d.3 cruise snapshot", run)]
