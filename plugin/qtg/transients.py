"""14 CFR Part 60 Appendix A 1.f.1 (acceleration, approach idle to go-around) and 1.f.2
(deceleration from take-off): Ti and Tt of N1 and thrust, for each engine model.

References: the aerothermo engine against 14 CFR 33.73 (from 15 % or less to 95 % of take-off
thrust in 5 s or less; plausibility.md); Part 60's own tolerances (+-10 % of Tt, +-10 % of Ti or
+-0.25 s) need flight-test data, which we do not have, so for the aerothermo model Ti and Tt are
shown and, for the deceleration, judged by nothing (no public figure found). The TF model is held
to the aerothermo model: Part 60's Ti/Tt tolerances and AIR4548B's +-5 % transient agreement
(thrust within 5 % of take-off thrust and N1 within 5 % at every instant).
"""

from __future__ import annotations

from ..metrics import response_times
from . import Band, Plot, QtgTest, Result, Series
from .runs import fly, inputs_at

ENGINE = "cf6-class"
SLAM_AT_S = 1.0
TT_TOL_FRAC = 0.10            # Part 60 1.f: +-10 % of Tt
TI_TOL_FRAC, TI_TOL_S = 0.10, 0.25   # +-10 % of Ti or +-0.25 s
TRANSIENT_TOL_FRAC = 0.05     # AIR4548B: +-5 % transient
FAR_33_73_S = 5.0
P60 = "14 CFR Part 60 Appendix A 1.f.1/1.f.2 (plausibility.md)"
CASES = {
    # id, title, condition text, (alt ft, Mach), lever before -> after, run length s
    "part60-1f1-accel": ("Acceleration, approach idle to go-around (Part 60 1.f.1)",
                         "1,500 ft, M0.25 (about 165 KCAS), ISA, approach idle selected (landing "
                         "flaps); throttle idle -> 1 (TO/GA) at 1 s",
                         (1500.0, 0.25), (0.0, 1.0), 16.0),
    "part60-1f2-decel": ("Deceleration from take-off (Part 60 1.f.2)",
                         "sea level static, ISA; throttle 1 (take-off) -> idle at 1 s",
                         (0.0, 0.0), (1.0, 0.0), 21.0),
}


def _run(ctx, model: str, case: str):
    _, _, (alt, mach), (lo, hi), until = CASES[case]
    eng = ctx.engine(ENGINE, model)
    rows = fly(eng, inputs_at(eng, alt, mach, lo, approach=case == "part60-1f1-accel"),
               [(SLAM_AT_S, dict(lever=hi))], until)
    return rows


def _times(rows) -> dict:
    pts = [(t, o.thrust_lbf, o.n1_pct) for t, o in rows if t >= SLAM_AT_S - 1e-9]
    pts = [(SLAM_AT_S, rows[0][1].thrust_lbf, rows[0][1].n1_pct)] + pts
    out = {}
    for k, name in ((1, "thrust"), (2, "n1")):
        ti, tt = response_times(SLAM_AT_S, pts, k)
        out[f"ti_{name}_s"], out[f"tt_{name}_s"] = round(ti, 3), round(tt, 3)
    return out


def _t95(rows, rated_lbf: float) -> float | None:
    return next((t - SLAM_AT_S for t, o in rows
                 if t >= SLAM_AT_S and o.thrust_lbf >= 0.95 * rated_lbf), None)


def _plots(case: str, runs: dict, rated_lbf: float, band_around=None) -> list[Plot]:
    title = CASES[case][0]
    thrust = Plot(f"{title}: net thrust", "time s", "net thrust lbf")
    n1 = Plot(f"{title}: N1", "time s", "N1 %")
    for model, rows in runs.items():
        t = [r[0] for r in rows]
        thrust.series.append(Series(model, t, [o.thrust_lbf for _, o in rows]))
        n1.series.append(Series(model, t, [o.n1_pct for _, o in rows]))
    if band_around is not None:          # +-5 % of take-off thrust around the aerothermo trace
        t = [r[0] for r in band_around]
        f = [o.thrust_lbf for _, o in band_around]
        thrust.bands.append(Band("aerothermo +-5 % of take-off thrust",
                                 [v - TRANSIENT_TOL_FRAC * rated_lbf for v in f],
                                 [v + TRANSIENT_TOL_FRAC * rated_lbf for v in f], t))
        n = [o.n1_pct for _, o in band_around]      # and +-5 % of the aerothermo N1
        n1.bands.append(Band("aerothermo N1 +-5 %", [v * (1 - TRANSIENT_TOL_FRAC) for v in n],
                             [v * (1 + TRANSIENT_TOL_FRAC) for v in n], t))
    elif case == "part60-1f1-accel":
        thrust.bands.append(Band("95 % of take-off thrust (14 CFR 33.73: within 5 s)",
                                 0.95 * rated_lbf, 0.95 * rated_lbf))
    return [thrust, n1]


def _full_power_lbf(ctx, case: str) -> float:
    """The aerothermo engine's steady thrust at full throttle at the case's flight condition
    (take-off, or go-around thrust in flight): the 100 % of 33.73 and of the +-5 % band."""
    alt, mach = CASES[case][2]
    eng = ctx.engine(ENGINE, "aerothermo")
    _, d = eng.initial_state(inputs_at(eng, alt, mach, 1.0))
    return d.thrust_lbf


def _close(tf: float, at: float, frac: float, abs_s: float = 0.0) -> bool:
    return abs(tf - at) <= max(frac * abs(at), abs_s)


def run(ctx) -> list[Result]:
    out = []
    for case, (title, cond, _, _, _) in CASES.items():
        ctx.progress(case)
        at_rows = _run(ctx, "aerothermo", case)
        rated = _full_power_lbf(ctx, case)
        at = _times(at_rows)
        if "aerothermo" in ctx.models:
            meas = dict(at)
            if case == "part60-1f1-accel":
                t95 = _t95(at_rows, rated)
                meas["t95_thrust_s"] = None if t95 is None else round(t95, 3)
                out.append(Result(
                    f"{case}-aerothermo", title, cond, meas,
                    {"t95_thrust_s": [0.0, FAR_33_73_S]}, "95 % of take-off thrust within 5 s",
                    "14 CFR 33.73 (plausibility.md); Ti/Tt shown: Part 60's +-10 % needs flight "
                    "test data", "regulatory", t95 is not None and t95 <= FAR_33_73_S,
                    _plots(case, {"aerothermo": at_rows}, rated), "aerothermo"))
            else:
                out.append(Result(
                    f"{case}-aerothermo", title, cond, meas, {}, "none: no public deceleration "
                    "time found", P60 + "; no public CF6 deceleration figure", "none", None,
                    _plots(case, {"aerothermo": at_rows}, rated), "aerothermo"))
        if "tf" in ctx.models:
            tf_rows = _run(ctx, "tf", case)
            tf = _times(tf_rows)
            pairs = list(zip(at_rows, tf_rows))
            dev = max(abs(a.thrust_lbf - b.thrust_lbf) for (_, a), (_, b) in pairs)
            dev_n1 = max(abs(b.n1_pct / a.n1_pct - 1.0) for (_, a), (_, b) in pairs)
            meas = dict(tf, max_thrust_dev_pct_of_rated=round(100.0 * dev / rated, 2),
                        max_n1_dev_pct=round(100.0 * dev_n1, 2))
            ok = all(_close(tf[f"tt_{n}_s"], at[f"tt_{n}_s"], TT_TOL_FRAC)
                     and _close(tf[f"ti_{n}_s"], at[f"ti_{n}_s"], TI_TOL_FRAC, TI_TOL_S)
                     for n in ("thrust", "n1")) and dev <= TRANSIENT_TOL_FRAC * rated \
                and dev_n1 <= TRANSIENT_TOL_FRAC
            ref = dict(at, max_thrust_dev_pct_of_rated=[0.0, 100.0 * TRANSIENT_TOL_FRAC],
                       max_n1_dev_pct=[0.0, 100.0 * TRANSIENT_TOL_FRAC])
            out.append(Result(
                f"{case}-tf", title, cond, meas, ref,
                "Tt +-10 %, Ti +-10 % or +-0.25 s of the aerothermo engine's (Part 60 1.f); "
                "thrust within 5 % of take-off thrust and N1 within 5 % at every instant "
                "(AIR4548B)",
                P60 + "; SAE AIR4548B transient agreement", "aerothermo", ok,
                _plots(case, {"aerothermo": at_rows, "tf": tf_rows}, rated, band_around=at_rows),
                "tf"))
    return out


TESTS = [QtgTest("part60-1f", "Part 60 1.f.1 / 1.f.2 engine acceleration and deceleration", run)]
