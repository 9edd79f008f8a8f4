"""The cf6-class turbofan's steady grid against the public CF6-80C2-class figures, and the
sea-level slam idle -> take-off -> idle against 14 CFR 33.73 (scripts/turbofan_report.py prints
these same figures).

Grid: 0 / 20,000 / 35,000 ft x M0 / 0.5 / 0.8 x throttle 0 / 0.5 / 1, plus ISA -20 and +20 degR
at sea-level static take-off. Public figures (../shared/reference/plausibility.md, "CF6-80C2-class
turbofan", and "EGT"): take-off thrust 52,000-63,000 lbf, take-off TSFC 0.32-0.35, BPR about
5.15, OPR about 30, take-off mass flow about 1,765 lb/s, cruise TSFC 0.56-0.58, about 3.2 C of
EGT per C of OAT at constant take-off thrust (flat rated to 30-32 C).
"""

from __future__ import annotations

import itertools
import math

from ..interfaces import outputs, with_lever
from ..metrics import response_times
from . import Band, Plot, QtgTest, Result, Series, within
from .runs import degC, inputs_at

ENGINE = "cf6-class"
RATED_LBF = 58000.0           # the engine's take-off rating (design point; JSBSim's B747 engine)
GRID = list(itertools.product((0.0, 20000.0, 35000.0), (0.0, 0.5, 0.8), (0.0, 0.5, 1.0)))
CASES = [(a, m, 0.0, t) for a, m, t in GRID] + [(0.0, 0.0, -20.0, 1.0), (0.0, 0.0, 20.0, 1.0)]
QUICK_CASES = [(0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), (35000.0, 0.8, 0.0, 1.0),
               (0.0, 0.0, -20.0, 1.0), (0.0, 0.0, 20.0, 1.0)]
CRUISE = (35000.0, 0.8, 0.85)  # cruise: 85 % of the maximum thrust there (tests/test_turbofan.py)
# public figures (plausibility.md) and the tolerances on "about" figures: those the engine's
# design point is held to in tests/test_turbofan.py
TAKEOFF_THRUST_LBF = (52000.0, 63000.0)
TAKEOFF_TSFC = (0.32, 0.35)
CRUISE_TSFC = (0.56, 0.58)
BPR, BPR_TOL = 5.15, 0.2
OPR, OPR_TOL = 30.0, 1.0
W2_LBM_S, W2_TOL_FRAC = 1765.0, 0.03
EGT_PER_OAT, EGT_PER_OAT_TOL = 3.2, 0.5     # "about 3.2": our +-0.5 C/C
SOURCE = ("plausibility.md, CF6-80C2-class turbofan (JSBSim's engine file header and type "
          "data) and EGT")
# the slam: throttle 1 from 1 s to 15 s, 30 s in all; 14 CFR 33.73: from 15 % or less to 95 % of
# take-off thrust in 5 s or less
SLAM_UP_S, SLAM_DOWN_S, SLAM_END_S = 1.0, 15.0, 30.0
FAR_33_73_S, FAR_33_73_FROM, FAR_33_73_TO = 5.0, 0.15, 0.95


# ------------------------------------------------------------------ the computations
def steady_point(eng, alt_ft: float, mach: float, disa_degR: float, throttle: float) -> dict:
    """The steady state at a grid point (raw figures; TSFC nan below 1 lbf of thrust)."""
    _, d = eng.initial_state(inputs_at(eng, alt_ft, mach, eng.lever_from_throttle(throttle),
                                       disa_degR))
    o = outputs(d)
    f = float(o.thrust_lbf)
    return {"alt_ft": alt_ft, "mach": mach, "disa_degR": disa_degR, "throttle": throttle,
            "thrust_lbf": f, "tsfc": float(o.fuel_flow_pph) / f if f > 1.0 else math.nan,
            "n1_pct": float(o.n1_pct), "n2_pct": float(o.n2_pct),
            "egt_degC": degC(float(o.egt_degR)), "fuel_flow_pph": float(o.fuel_flow_pph),
            "bpr": float(getattr(d, "bpr", math.nan)), "opr": float(getattr(d, "opr", math.nan)),
            "w2_lbm_s": float(getattr(d, "w2_lbm_s", math.nan))}


def steady_grid(eng, cases=CASES) -> list[dict]:
    return [steady_point(eng, *c) for c in cases]


def cruise_point(eng, iterations: int = 25) -> dict:
    """At 35,000 ft M0.8 the throttle giving 85 % of the maximum (throttle 1) thrust there
    (bisection on the lever), and its steady point."""
    alt, mach, frac = CRUISE
    top = steady_point(eng, alt, mach, 0.0, 1.0)
    lo, hi = 0.3, 1.0
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        p = steady_point(eng, alt, mach, 0.0, mid)
        lo, hi = (mid, hi) if p["thrust_lbf"] < frac * top["thrust_lbf"] else (lo, mid)
    return p


def slam(eng) -> list[tuple[float, float, float]]:
    """(t, thrust lbf, N1 %) at the engine's native step: sea level static, flight idle (14 CFR
    33.73(b) starts from the minimum flight idle lever position), throttle 1 at SLAM_UP_S, idle
    again at SLAM_DOWN_S; row k at the end of step k."""
    dt = eng.p.native_dt_s
    inp0 = inputs_at(eng, 0.0, 0.0, eng.lever_from_throttle(0.0), on_ground=False)
    s, d = eng.initial_state(inp0)
    rows = [(0.0, float(d.thrust_lbf), float(d.n1_pct))]
    up, down = eng.lever_from_throttle(1.0), eng.lever_from_throttle(0.0)
    for k in range(1, int(round(SLAM_END_S / dt)) + 1):
        t0 = (k - 1) * dt
        lever = up if SLAM_UP_S - dt / 2 <= t0 < SLAM_DOWN_S - dt / 2 else down
        s, d = eng.step(s, with_lever(inp0, lever), dt)
        rows.append((k * dt, float(d.thrust_lbf), float(d.n1_pct)))
    return rows


def _window(rows, t0: float, t_end: float):
    """The rows from the last one before t0 to the last one before t_end."""
    before = max(i for i, r in enumerate(rows) if r[0] < t0)
    return [r for r in rows[before:] if r[0] < t_end]


def slam_times(rows) -> dict:
    """Part 60 Ti, Tt (metrics.response_times) of thrust and N1 for both slams, and the 33.73
    time: from the lever movement to 95 % of take-off thrust."""
    acc = _window(rows, SLAM_UP_S, SLAM_DOWN_S)
    dec = _window(rows, SLAM_DOWN_S, math.inf)
    out = {}
    for k, name in ((1, "thrust"), (2, "n1")):
        for tag, pts, t0 in (("accel", acc, SLAM_UP_S), ("decel", dec, SLAM_DOWN_S)):
            ti, tt = response_times(t0, pts, k)
            out[f"{tag}_ti_{name}_s"], out[f"{tag}_tt_{name}_s"] = ti, tt
    t95 = next((t for t, f, _ in rows if t > SLAM_UP_S and f >= FAR_33_73_TO * RATED_LBF), None)
    out["t95_thrust_s"] = None if t95 is None else t95 - SLAM_UP_S
    out["idle_thrust_pct_of_rated"] = 100.0 * rows[0][1] / RATED_LBF
    return out


# ------------------------------------------------------------------ results
def _r(v, nd):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else round(v, nd)


def _row_record(p: dict) -> dict:
    return {"alt_ft": p["alt_ft"], "mach": p["mach"], "disa_degR": p["disa_degR"],
            "throttle": round(p["throttle"], 4), "thrust_lbf": _r(p["thrust_lbf"], 0),
            "tsfc": _r(p["tsfc"], 4), "n1_pct": _r(p["n1_pct"], 2), "n2_pct": _r(p["n2_pct"], 2),
            "egt_degC": _r(p["egt_degC"], 1), "fuel_flow_pph": _r(p["fuel_flow_pph"], 0),
            "bpr": _r(p["bpr"], 3), "opr": _r(p["opr"], 2), "w2_lbm_s": _r(p["w2_lbm_s"], 1)}


def _find(rows, alt, mach, disa, thr):
    return next((p for p in rows if (p["alt_ft"], p["mach"], p["disa_degR"], p["throttle"])
                 == (alt, mach, disa, thr)), None)


def grid_result(ctx, model: str) -> Result:
    eng = ctx.engine(ENGINE, model)
    ctx.progress(f"turbofan grid {model}")
    rows = steady_grid(eng, QUICK_CASES if ctx.quick else CASES)
    cruise = cruise_point(eng, 12 if ctx.quick else 25)
    to = _find(rows, 0.0, 0.0, 0.0, 1.0)
    cold, hot = _find(rows, 0.0, 0.0, -20.0, 1.0), _find(rows, 0.0, 0.0, 20.0, 1.0)
    figures = {}            # name: (measured, reference [lo, hi], passed)

    def judge(name, value, lo, hi, nd):
        if value is None or not math.isfinite(value):
            return                                 # this model does not compute it
        figures[name] = (round(value, nd), [lo, hi], within(value, lo, hi))
    judge("sls_takeoff_thrust_lbf", to["thrust_lbf"], *TAKEOFF_THRUST_LBF, 0)
    judge("sls_takeoff_tsfc", to["tsfc"], *TAKEOFF_TSFC, 4)
    judge("sls_takeoff_bpr", to["bpr"], BPR - BPR_TOL, BPR + BPR_TOL, 3)
    judge("sls_takeoff_opr", to["opr"], OPR - OPR_TOL, OPR + OPR_TOL, 2)
    judge("sls_takeoff_w2_lbm_s", to["w2_lbm_s"], W2_LBM_S * (1 - W2_TOL_FRAC),
          W2_LBM_S * (1 + W2_TOL_FRAC), 1)
    judge("cruise_35000ft_m080_tsfc", cruise["tsfc"], *CRUISE_TSFC, 4)
    egt_per_oat = (hot["egt_degC"] - cold["egt_degC"]) / ((hot["disa_degR"]
                                                           - cold["disa_degR"]) / 1.8)
    judge("egt_per_oat_at_takeoff_C_per_C", egt_per_oat, EGT_PER_OAT - EGT_PER_OAT_TOL,
          EGT_PER_OAT + EGT_PER_OAT_TOL, 2)
    top = _find(rows, 35000.0, 0.8, 0.0, 1.0)
    failed = [k for k, v in figures.items() if not v[2]]
    meas = {k: v[0] for k, v in figures.items()}
    meas.update({"failed": failed,
                 "takeoff_thrust_isa_m20_p20_lbf": [_r(cold["thrust_lbf"], 0),
                                                    _r(hot["thrust_lbf"], 0)],
                 "cruise_point": _row_record(cruise),
                 "max_thrust_35000ft_m080_tsfc": _r(top["tsfc"], 4),
                 "grid": [_row_record(p) for p in rows]})
    ref = {k: v[1] for k, v in figures.items()}
    return Result(
        f"turbofan-grid-{model}", "Turbofan steady grid against the public CF6-80C2-class figures",
        "steady states, ISA: " + ("5 points (quick)" if ctx.quick else
                                  "0 / 20,000 / 35,000 ft x M0 / 0.5 / 0.8 x throttle 0 / 0.5 / 1, "
                                  "and ISA -20 / +20 degR at sea-level static take-off")
        + "; cruise: 35,000 ft M0.8 at 85 % of the thrust of throttle 1 there",
        meas, ref,
        "each figure inside its public band; 'about' figures: BPR +-0.2, OPR +-1, mass flow +-3 % "
        "(the design-point tolerances of tests/test_turbofan.py), EGT per OAT +-0.5 C/C (ours)",
        SOURCE, "public", not failed, _grid_plots(model, rows, cruise), model)


def _grid_plots(model: str, rows: list[dict], cruise: dict) -> list[Plot]:
    thrust = Plot(f"Net thrust over the grid ({model})", "throttle -", "net thrust lbf")
    tsfc = Plot(f"TSFC over the grid, thrust above 5 % of rated ({model})", "throttle -",
                "TSFC lb/(lbf h)")
    for alt, mach in sorted({(p["alt_ft"], p["mach"]) for p in rows if p["disa_degR"] == 0.0}):
        row = sorted((p for p in rows if (p["alt_ft"], p["mach"], p["disa_degR"])
                      == (alt, mach, 0.0)), key=lambda p: p["throttle"])
        name = f"{alt:,.0f} ft M{mach:g}"
        x = [p["throttle"] for p in row]
        thrust.series.append(Series(name, x, [p["thrust_lbf"] for p in row]))
        tsfc.series.append(Series(name, x, [p["tsfc"] if p["thrust_lbf"] >= 0.05 * RATED_LBF
                                            else math.nan for p in row], True))
    for disa in (-20.0, 20.0):
        p = _find(rows, 0.0, 0.0, disa, 1.0)
        thrust.series.append(Series(f"SLS ISA {disa:+.0f} degR", [1.0], [p["thrust_lbf"]], True))
        tsfc.series.append(Series(f"SLS ISA {disa:+.0f} degR", [1.0], [p["tsfc"]], True))
    tsfc.series.append(Series("35,000 ft M0.8 cruise (85 % of max thrust)",
                              [cruise["throttle"]], [cruise["tsfc"]], True))
    thrust.bands.append(Band("take-off thrust 52,000-63,000 lbf (SLS, public)",
                             *TAKEOFF_THRUST_LBF, [0.9, 1.0]))
    tsfc.bands.append(Band("take-off TSFC 0.32-0.35 (SLS, public)", *TAKEOFF_TSFC, [0.9, 1.0]))
    tsfc.bands.append(Band("cruise TSFC 0.56-0.58 (public)", *CRUISE_TSFC,
                           [cruise["throttle"] - 0.05, cruise["throttle"] + 0.05]))
    return [thrust, tsfc]


def slam_result(ctx, model: str) -> Result:
    eng = ctx.engine(ENGINE, model)
    ctx.progress(f"slam sea level {model}")
    rows = slam(eng)
    tm = slam_times(rows)
    t95 = tm["t95_thrust_s"]
    ok = t95 is not None and t95 <= FAR_33_73_S \
        and tm["idle_thrust_pct_of_rated"] <= 100.0 * FAR_33_73_FROM
    first = ("t95_thrust_s", "idle_thrust_pct_of_rated")
    meas = {k: _r(tm[k], 3) for k in (*first, *(k for k in tm if k not in first))}
    t = [r[0] for r in rows]
    step = max(1, len(rows) // 600)
    ts = t[::step]
    f = Plot(f"Slam idle -> take-off -> idle, sea level static ({model})", "time s",
             "net thrust lbf", [Series("net thrust", ts, [r[1] for r in rows[::step]])],
             [Band("95 % of take-off thrust (14 CFR 33.73: within 5 s of the lever)",
                   FAR_33_73_TO * RATED_LBF, FAR_33_73_TO * RATED_LBF),
              Band("15 % of take-off thrust (33.73: start at or below)",
                   FAR_33_73_FROM * RATED_LBF, FAR_33_73_FROM * RATED_LBF)])
    acc = _window(rows, SLAM_UP_S, SLAM_DOWN_S)
    n0, n1 = acc[0][2], acc[-1][2]
    n = Plot(f"Slam: N1 ({model})", "time s", "N1 %",
             [Series("N1", ts, [r[2] for r in rows[::step]])],
             [Band("10 % and 90 % of the acceleration's N1 change (Part 60 Ti, Tt levels)",
                   n0 + 0.1 * (n1 - n0), n0 + 0.9 * (n1 - n0))])
    return Result(
        f"slam-sls-{model}", "Slam idle -> take-off -> idle at sea level (14 CFR 33.73)",
        f"sea level static, ISA; throttle 0 -> 1 at {SLAM_UP_S:g} s -> 0 at {SLAM_DOWN_S:g} s, "
        f"{SLAM_END_S:g} s at the engine's native step; take-off thrust {RATED_LBF:,.0f} lbf",
        meas, {"t95_thrust_s": [0.0, FAR_33_73_S],
               "idle_thrust_pct_of_rated": [0.0, 100.0 * FAR_33_73_FROM]},
        "from 15 % or less to 95 % of take-off thrust in 5 s or less; Part 60 Ti, Tt shown (their "
        "+-10 % needs flight-test data)",
        "14 CFR 33.73 (plausibility.md); 14 CFR Part 60 Appendix A 1.f Ti/Tt definitions",
        "regulatory", ok, [f, n], model)


def run_grid(ctx) -> list[Result]:
    return [grid_result(ctx, m) for m in ctx.models]


def run_slam(ctx) -> list[Result]:
    return [slam_result(ctx, m) for m in ctx.models]


TESTS = [QtgTest("turbofan-grid", "Turbofan steady grid against the public figures", run_grid),
         QtgTest("slam-sls", "Sea-level slam: 14 CFR 33.73 and Part 60 Ti/Tt", run_slam)]
