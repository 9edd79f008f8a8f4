"""The transfer-function model against the aerothermo engine it is generated from (steady grid,
slams, below idle, a model switch mid-slam) and both engines' update-rate consistency
(scripts/tf_report.py prints these same figures).

References: the aerothermo engine, with SAE AIR4548B's consistency aims (+-2 % steady, +-5 %
transient; plausibility.md) and 14 CFR Part 60 Appendix A 1.f's Ti/Tt tolerances; the tolerances
the tests hold the models to where AIR4548B names none (tests/test_tf.py, test_turbofan.py,
test_propulsion.py): each Result says which.
"""

from __future__ import annotations

import itertools

from ..interfaces import with_lever
from ..metrics import response_times
from . import Band, Plot, QtgTest, Result, Series
from .runs import fly, inputs_at

ENGINE = "cf6-class"
RATED_LBF = 58000.0
STEADY_TOL = 0.02             # AIR4548B: +-2 % steady
TRANSIENT_TOL = 0.05          # AIR4548B: +-5 % transient (of rated thrust, tests/test_tf.py)
TT_TOL, TI_TOL, TI_TOL_S = 0.10, 0.10, 0.25   # Part 60 1.f: Tt +-10 %, Ti +-10 % or +-0.25 s
GRID = list(itertools.product((0.0, 20000.0, 35000.0), (0.0, 0.5, 0.8), (0.0, 0.5, 1.0)))
QUICK_GRID = list(itertools.product((0.0, 35000.0), (0.0, 0.8), (0.0, 1.0)))
QUANTITIES = ("N1", "N2", "EGT", "fuel", "thrust")
SLAM_CONDITIONS = ((0.0, 0.0), (35000.0, 0.8))
SLAM_UP_S, SLAM_DOWN_S, SLAM_END_S = 1.0, 20.0, 40.0
RATES_HZ = (30, 60, 120, 240)
RATE_REF_HZ = 120
RATE_END_S = 30.0
# update rates: the aerothermo engine within 1 % of the reference trajectory's own thrust and
# speeds (tests/test_turbofan.py; tests/test_rate_consistency.py holds GEXX to the same 1 %), the
# TF model within 0.5 % of rated thrust and 0.5 % speed (tests/test_tf.py)
RATE_TOL = {"aerothermo": ("own", 0.01, 0.01), "tf": ("rated", 0.005, 0.5)}
SWITCH_TIMES_S = (2.5, 4.0, 22.0)
SWITCH_THRUST_TOL, SWITCH_SPEED_TOL = 0.01, 0.5   # tests/test_propulsion.py
SUB_DT_S = 0.02
AIR = "SAE AIR4548B consistency aims (plausibility.md)"


def running_models(ctx):
    """The running engines (idle and above): aerothermo, TF."""
    return (ctx.engine(ENGINE, "aerothermo").running_model,
            ctx.engine(ENGINE, "tf").running_model)


def condition(model, alt_ft: float, mach: float, lever: float = 0.0):
    return inputs_at(model, alt_ft, mach, lever)


# ------------------------------------------------------------------ steady grid
def steady_points(at, tf, grid=GRID) -> list[dict]:
    """Per grid point both models' steady N1, N2, EGT, fuel, thrust and the TF's relative
    deviation (thrust: of the larger of itself and a tenth of rated: at part power in flight net
    thrust is a small difference of gross thrust and ram drag)."""
    out = []
    for alt, mach, lev in grid:
        inp = condition(at, alt, mach, lev)
        _, a = at.initial_state(inp)
        _, b = tf.initial_state(inp)
        p = {"alt_ft": alt, "mach": mach, "throttle": lev}
        for k, x, y, den in (("N1", a.n1_pct, b.n1_pct, a.n1_pct),
                             ("N2", a.n2_pct, b.n2_pct, a.n2_pct),
                             ("EGT", a.t45_degR, b.t45_degR, a.t45_degR),
                             ("fuel", a.wf_pph, b.wf_pph, a.wf_pph),
                             ("thrust", a.thrust_lbf, b.thrust_lbf,
                              max(abs(a.thrust_lbf), 0.1 * RATED_LBF))):
            p[k] = (float(x), float(y), float((y - x) / den))
        out.append(p)
    return out


def worst_steady(points) -> dict:
    """Per quantity (largest |deviation|, alt, Mach, throttle)."""
    worst = {}
    for p in points:
        for k in QUANTITIES:
            e = abs(p[k][2])
            if e > worst.get(k, (-1.0,))[0]:
                worst[k] = (e, p["alt_ft"], p["mach"], p["throttle"])
    return worst


# ------------------------------------------------------------------ slams
def slam(model, inp, dt: float, until: float = SLAM_END_S):
    """[(t, thrust, N1, N2)]: idle, throttle 1 from SLAM_UP_S to SLAM_DOWN_S (step start times),
    row k at the end of step k (tests/test_tf.py's slam)."""
    s, _ = model.initial_state(with_lever(inp, 0.0))
    out = []
    for k in range(int(round(until / dt))):
        t = k * dt
        s, o = model.step(s, with_lever(inp, 1.0 if SLAM_UP_S <= t < SLAM_DOWN_S else 0.0), dt)
        out.append((round((k + 1) * dt, 6), float(o.thrust_lbf), float(o.n1_pct),
                    float(o.n2_pct)))
    return out


def part60_times(trace, t0: float, t_end: float, k: int = 1) -> tuple[float, float]:
    """Ti, Tt of series k (1 thrust, 2 N1) after a lever move at t0, interpolated."""
    return response_times(t0, [p for p in trace if t0 <= p[0] <= t_end], k, interpolate=True)


def slam_pair(at, tf, alt_ft: float, mach: float, until: float = SLAM_END_S) -> dict:
    inp = condition(at, alt_ft, mach)
    a, b = slam(at, inp, 1 / 120, until), slam(tf, inp, 1 / 120, until)
    times = {}
    for name, tr in (("aerothermo", a), ("tf", b)):
        for tag, t0, t1 in (("accel", SLAM_UP_S, SLAM_DOWN_S), ("decel", SLAM_DOWN_S, until)):
            for k, q in ((1, "thrust"), (2, "n1")):
                times[(name, tag, q)] = part60_times(tr, t0, t1, k)
    return {"alt_ft": alt_ft, "mach": mach, "aerothermo": a, "tf": b, "times": times,
            "max_dev_lbf": max(abs(x[1] - y[1]) for x, y in zip(a, b))}


# ------------------------------------------------------------------ update rates
def rate_traces(model, inp, rates=RATES_HZ, until: float = RATE_END_S) -> dict:
    return {hz: slam(model, inp, 1 / hz, until=until) for hz in rates}


def rate_deviation(traces: dict, ref_hz: int, hz: int, coarse_hz: int = min(RATES_HZ)) -> dict:
    """The trace at hz against the one at ref_hz at their common times: the largest thrust
    deviation (lbf, and relative to the reference's own thrust; the latter also at the frames
    of coarse_hz only, where the tests compare), N1 and N2 deviations (% points, and relative),
    and the deviation series [(t, thrust dev lbf, reference thrust lbf)]."""
    ref = {t: (f, n1, n2) for t, f, n1, n2 in traces[ref_hz]}
    dev = []
    m = {"thrust_lbf": 0.0, "thrust_rel": 0.0, "thrust_rel_coarse": 0.0, "n1_pct": 0.0,
         "n2_pct": 0.0, "speed_rel": 0.0}
    for t, f, n1, n2 in traces[hz]:
        if t not in ref:
            continue
        rf, r1, r2 = ref[t]
        dev.append((t, f - rf, rf))
        m["thrust_lbf"] = max(m["thrust_lbf"], abs(f - rf))
        m["thrust_rel"] = max(m["thrust_rel"], abs(f - rf) / abs(rf))
        if abs(t * coarse_hz - round(t * coarse_hz)) < 1e-4:
            m["thrust_rel_coarse"] = max(m["thrust_rel_coarse"], abs(f - rf) / abs(rf))
        m["n1_pct"] = max(m["n1_pct"], abs(n1 - r1))
        m["n2_pct"] = max(m["n2_pct"], abs(n2 - r2))
        m["speed_rel"] = max(m["speed_rel"], abs(n1 / r1 - 1.0), abs(n2 / r2 - 1.0))
    m["series"] = dev
    return m


def rate_within(model_name: str, m: dict) -> bool:
    kind, thrust_tol, speed_tol = RATE_TOL[model_name]
    if kind == "own":
        return m["thrust_rel"] <= thrust_tol and m["speed_rel"] <= speed_tol
    return m["thrust_lbf"] <= thrust_tol * RATED_LBF and m["n1_pct"] <= speed_tol \
        and m["n2_pct"] <= speed_tol


# ------------------------------------------------------------------ model switch mid-slam
def switch_figures(ctx, times=SWITCH_TIMES_S) -> list[dict]:
    """Sea level static, throttle 1 from 1 s to 20 s; at each time the engine's model is switched
    (aerothermo -> TF and back, state carried over: continue_from): the thrust change in the
    switch frame beyond the frame before's own change, and the speed changes."""
    full = {m: ctx.engine(ENGINE, m) for m in ("aerothermo", "tf")}
    inp = condition(full["aerothermo"].running_model, 0.0, 0.0)
    out = []
    for start, to in (("aerothermo", "tf"), ("tf", "aerothermo")):
        for t_sw in times:
            src, dst = full[start], full[to]
            s, o = src.initial_state(inp)
            t = 0.0
            while t < t_sw - 1e-9:
                cur = with_lever(inp, 1.0 if 1.0 <= t < 20.0 else 0.0)
                prev = o
                s, o = src.step(s, cur, 1 / 120)
                t += 1 / 120
            s = dst.continue_from(s, src, cur)
            s, o2 = dst.step(s, cur, 1 / 120)
            out.append({"from": start, "to": to, "t_s": t_sw,
                        "thrust_beyond_lbf": float(abs(o2.thrust_lbf - o.thrust_lbf)
                                                   - abs(o.thrust_lbf - prev.thrust_lbf)),
                        "n1_pct": float(abs(o2.n1_pct - o.n1_pct)),
                        "n2_pct": float(abs(o2.n2_pct - o.n2_pct))})
    return out


# ------------------------------------------------------------------ below idle
def _fly(m, alt, mach, running, events, until, dt=SUB_DT_S):
    """One engine from rest or running, throttle idle, through events (plugin/qtg/runs.py)."""
    return fly(m, inputs_at(m, alt, mach, 0.0, cutoff=not running), events, until, running,
               dt)


def _first(rows, pred):
    return next((t for t, o in rows if pred(t, o)), None)


# figure name: (tolerance kind, value, source): rel = fraction of the aerothermo figure,
# abs = in the figure's unit
SUBIDLE_TOL = {
    "ground start, starter on to idle (s)": ("rel", 0.10, "tests/test_tf.py"),
    "peak start EGT (degC)": ("abs", 30.0, "Part 60 start template, EGT +-30 C (plausibility.md)"),
    "rundown idle -> 5 % N2 (s)": ("rel", 0.15, "tests/test_tf.py"),
    "windmill 35000 ft M0.8: N1 (%)": ("rel", 0.10, "tests/test_tf.py"),
    "windmill 35000 ft M0.8: N2 (%)": ("rel", 0.10, "tests/test_tf.py"),
    "windmill 10000 ft M0.5: N1 (%)": ("rel", 0.10, "tests/test_tf.py"),
    "windmill 10000 ft M0.5: N2 (%)": ("rel", 0.10, "tests/test_tf.py"),
}


def subidle_figures(ctx, model: str, quick: bool = False) -> tuple[dict, dict]:
    """Below idle, the figures of one model (ground start, hung start, rundown, windmills,
    relight) and its outcomes (hung start hangs, relight reaches idle); quick: the windmill at
    10,000 ft M0.5 after 20 s only."""
    m = ctx.engine(ENGINE, model)
    r, ok = {}, {}
    if not quick:
        rows = _fly(m, 0, 0, False, [(0, dict(starter=True, ignition=True)),
                                     (10.0, dict(cutoff=False))], 90)
        r["ground start, starter on to idle (s)"] = _first(rows, lambda t, o: o.phase == "run")
        r["peak start EGT (degC)"] = max(o.egt_degR for _, o in rows) / 1.8 - 273.15
        rows = _fly(m, 0, 0, False, [(0, dict(starter=True, ignition=True, start_air_psia=28.0)),
                                     (10.0, dict(cutoff=False))], 90)
        r["hung start at 28 psia start air, N2 (%)"] = rows[-1][1].n2_pct
        ok["hung start hangs (N2 below 30 %, not in run)"] = bool(
            rows[-1][1].phase == "start" and rows[-1][1].n2_pct < 30.0)
        rows = _fly(m, 0, 0, True, [(1.0, dict(cutoff=True))], 100)
        t5 = _first(rows, lambda t, o: t > 1 and o.n2_pct < 5)
        r["rundown idle -> 5 % N2 (s)"] = None if t5 is None else t5 - 1
    for alt, mach in ((10000, 0.5),) if quick else ((35000, 0.8), (10000, 0.5)):
        o = _fly(m, alt, mach, True, [(0.5, dict(cutoff=True))], 20 if quick else 100)[-1][1]
        r[f"windmill {alt} ft M{mach}: N1 (%)"] = o.n1_pct
        r[f"windmill {alt} ft M{mach}: N2 (%)"] = o.n2_pct
    if not quick:
        rows = _fly(m, 20000, 0.75, True, [(0.5, dict(cutoff=True)),
                                           (60.5, dict(cutoff=False, ignition=True))], 120)
        t = _first(rows, lambda t, o: t > 60.5 and o.phase == "run")
        r["relight 20,000 ft M0.75, fuel on to idle (s)"] = None if t is None else t - 60.5
        ok["relight reaches idle"] = t is not None
    return {k: None if v is None else float(v) for k, v in r.items()}, ok


# ------------------------------------------------------------------ results
def _pct(x: float, nd: int = 2) -> float:
    return round(100.0 * x, nd)


def steady_result(ctx) -> Result:
    ctx.progress("TF against aerothermo: steady grid")
    at, tf = running_models(ctx)
    grid = QUICK_GRID if ctx.quick else GRID
    pts = steady_points(at, tf, grid)
    worst = worst_steady(pts)
    ok = all(w[0] <= STEADY_TOL for w in worst.values())
    idx = list(range(1, len(pts) + 1))
    plot = Plot("TF against aerothermo, steady grid: TF deviation per point",
                "grid point number (altitude, Mach, throttle: see results.json) -",
                "TF - aerothermo % (thrust: of max(|F|, 10 % rated))",
                [Series(k, idx, [100.0 * p[k][2] for p in pts], True) for k in QUANTITIES],
                [Band("AIR4548B +-2 % steady", -100.0 * STEADY_TOL, 100.0 * STEADY_TOL)])
    meas = {**{f"worst_{k}_dev_pct": _pct(w[0]) for k, w in worst.items()},
            "worst_at": {k: {"alt_ft": w[1], "mach": w[2], "throttle": w[3]}
                         for k, w in worst.items()},
            "points": [{"n": i, "alt_ft": p["alt_ft"], "mach": p["mach"],
                        "throttle": p["throttle"],
                        **{f"{k}_dev_pct": _pct(p[k][2]) for k in QUANTITIES},
                        "thrust_lbf": [round(p["thrust"][0], 1), round(p["thrust"][1], 1)]}
                       for i, p in zip(idx, pts)]}
    return Result(
        "tf-vs-aerothermo-steady", "TF against aerothermo: steady states over the envelope",
        f"ISA, {len(pts)} points: " + " x ".join(
            "/".join(f"{v:g}" for v in sorted({g[i] for g in grid}))
            for i in range(3)) + " (ft x Mach x throttle); running engines' steady states",
        meas, {f"worst_{k}_dev_pct": [0.0, 100.0 * STEADY_TOL] for k in QUANTITIES},
        "N1, N2, EGT, fuel flow within 2 % of the aerothermo engine's; net thrust within 2 % of "
        "the larger of its own and a tenth of rated thrust",
        AIR, "aerothermo", ok, [plot], "tf")


def _close(tf: float, at: float, frac: float, abs_s: float = 0.0) -> bool:
    return abs(tf - at) <= max(frac * abs(at), abs_s)


def _thin(trace, col: int, n: int = 600):
    step = max(1, len(trace) // n)
    return [p[0] for p in trace[::step]], [p[col] for p in trace[::step]]


def slams_result(ctx) -> Result:
    at, tf = running_models(ctx)
    plots, meas, ok, ti_tt_ok, worst = [], {}, True, True, 0.0
    for alt, mach in SLAM_CONDITIONS[:1] if ctx.quick else SLAM_CONDITIONS:
        ctx.progress(f"TF against aerothermo: slam {alt:g} ft M{mach:g}")
        r = slam_pair(at, tf, alt, mach)
        label = f"{alt:g} ft M{mach:g}"
        dev_ok = r["max_dev_lbf"] <= TRANSIENT_TOL * RATED_LBF
        c = {"max_thrust_dev_pct_of_rated": _pct(r["max_dev_lbf"] / RATED_LBF)}
        for tag in ("accel", "decel"):
            for q in ("thrust", "n1"):
                (ia, ta), (ib, tb) = r["times"][("aerothermo", tag, q)], r["times"][("tf", tag, q)]
                good = _close(tb, ta, TT_TOL) and _close(ib, ia, TI_TOL, TI_TOL_S)
                ti_tt_ok = ti_tt_ok and good
                c[f"{tag}_{q}"] = {"ti_s": [round(ia, 3), round(ib, 3)],
                                   "tt_s": [round(ta, 3), round(tb, 3)],
                                   "ti_dev_pct": round(100 * (ib / ia - 1), 1),
                                   "tt_dev_pct": round(100 * (tb / ta - 1), 1), "within": good}
        ok = ok and dev_ok
        worst = max(worst, r["max_dev_lbf"])
        meas[label] = c
        ta_, fa = _thin(r["aerothermo"], 1)
        tb_, fb = _thin(r["tf"], 1)
        plots.append(Plot(f"Slam idle -> max -> idle, {label}: net thrust", "time s",
                          "net thrust lbf", [Series("aerothermo", ta_, fa), Series("TF", tb_, fb)],
                          [Band("aerothermo +-5 % of rated thrust (AIR4548B transient)",
                                [f - TRANSIENT_TOL * RATED_LBF for f in fa],
                                [f + TRANSIENT_TOL * RATED_LBF for f in fa], ta_)]))
    meas = {"max_thrust_dev_pct_of_rated": _pct(worst / RATED_LBF), "ti_tt_within_part60":
            ti_tt_ok, **meas, "note": "Ti/Tt pairs: [aerothermo, TF]; interpolated between frames"}
    ok = ok and ti_tt_ok
    return Result(
        "tf-vs-aerothermo-slams", "TF against aerothermo: slams",
        "ISA, " + ("sea level static" if ctx.quick else "sea level static and 35,000 ft M0.8")
        + f"; throttle 0 -> 1 at {SLAM_UP_S:g} s -> 0 at {SLAM_DOWN_S:g} s, {SLAM_END_S:g} s at "
        "120 Hz; running engines",
        meas, {"max_thrust_dev_pct_of_rated": [0.0, 100.0 * TRANSIENT_TOL],
               "ti_tt_within_part60": True,
               "ti_tt": "the aerothermo engine's (first of each pair)"},
        "net thrust within 5 % of rated thrust at every instant (AIR4548B); Ti and Tt of thrust "
        "and N1 within Part 60 1.f's tolerances of the aerothermo engine's (Tt +-10 %, Ti +-10 % "
        "or +-0.25 s)",
        AIR + "; 14 CFR Part 60 Appendix A 1.f", "aerothermo", ok, plots, "tf")


def rates_result(ctx, model_name: str) -> Result:
    ctx.progress(f"update rates {model_name}")
    m = ctx.engine(ENGINE, model_name).running_model
    inp = condition(m, 0.0, 0.0)
    rates = (RATE_REF_HZ, 240) if ctx.quick else RATES_HZ
    until = 12.0 if ctx.quick else RATE_END_S
    traces = rate_traces(m, inp, rates, until)
    kind, thrust_tol, speed_tol = RATE_TOL[model_name]
    meas, ok = {}, True
    dev_plot = Plot(f"Update rates ({model_name}): thrust against the {RATE_REF_HZ} Hz run",
                    "time s", "thrust deviation % of rated")
    trace_plot = Plot(f"Update rates ({model_name}): net thrust", "time s", "net thrust lbf")
    for hz in rates:
        t, f = _thin(traces[hz], 1)
        trace_plot.series.append(Series(f"{hz} Hz", t, f))
        if hz == RATE_REF_HZ:
            continue
        d = rate_deviation(traces, RATE_REF_HZ, hz)
        good = rate_within(model_name, d)
        ok = ok and good
        meas[f"{hz} Hz"] = {"max_thrust_dev_pct_of_rated": round(100 * d["thrust_lbf"]
                                                                 / RATED_LBF, 3),
                            "max_thrust_dev_pct_of_own": round(100 * d["thrust_rel"], 3),
                            "max_thrust_dev_pct_of_own_at_30_Hz_frames":
                                round(100 * d["thrust_rel_coarse"], 3),
                            "max_n1_dev_pct": round(d["n1_pct"], 3),
                            "max_n2_dev_pct": round(d["n2_pct"], 3),
                            "max_speed_dev_pct_of_own": round(100 * d["speed_rel"], 3),
                            "within": good}
        ts, fs = _thin(d["series"], 1, 900)
        dev_plot.series.append(Series(f"{hz} Hz", ts, [100 * v / RATED_LBF for v in fs]))
    ref_t, ref_f = _thin(traces[RATE_REF_HZ], 1, 900)
    if kind == "own":
        lim = [100 * thrust_tol * abs(v) / RATED_LBF for v in ref_f]
        dev_plot.bands.append(Band("1 % of the reference's own thrust", [-v for v in lim], lim,
                                   ref_t))
        tol = ("within 1 % of the 120 Hz run's own net thrust, N1 and N2 at every common time "
               "(tests/test_turbofan.py; tests/test_rate_consistency.py: GEXX to the same 1 %)")
        ref = {"max_thrust_dev_pct_of_own": [0.0, 100 * thrust_tol],
               "max_speed_dev_pct_of_own": [0.0, 100 * speed_tol]}
    else:
        dev_plot.bands.append(Band("0.5 % of rated thrust", -100 * thrust_tol, 100 * thrust_tol))
        tol = ("within 0.5 % of rated thrust and 0.5 % N1, N2 of the 120 Hz run at every common "
               "time (tests/test_tf.py)")
        ref = {"max_thrust_dev_pct_of_rated": [0.0, 100 * thrust_tol],
               "max_n1_dev_pct": [0.0, speed_tol], "max_n2_dev_pct": [0.0, speed_tol]}
    trace_plot.bands.append(Band("reference: the 120 Hz run", ref_f, ref_f, ref_t))
    per_rate = list(meas.values())
    head = {k: max(v[k] for v in per_rate) for k in ("max_thrust_dev_pct_of_rated", *ref)}
    meas = {**head, **meas, "note": (
        "every common frame of each pair is compared (the tests compare at the 30 Hz frames "
        "only); steps longer than max_step_s (1/120 s) are split, so 30 and 60 Hz repeat the "
        "120 Hz run")}
    return Result(
        f"update-rate-consistency-{model_name}", "Update-rate consistency",
        f"sea level static, ISA; throttle 0 -> 1 at {SLAM_UP_S:g} s -> 0 at {SLAM_DOWN_S:g} s, "
        f"{until:g} s; engine steps at {', '.join(str(h) for h in rates)} Hz (steps longer than "
        "the engine's max_step_s are split) against the 120 Hz run",
        meas, ref, tol, "AIR4548B 3.5.2 (any host rate, 7 to 250 Hz); tolerances of the tests "
        "named", "aerothermo", ok, [dev_plot, trace_plot], model_name)


def switch_result(ctx) -> Result:
    ctx.progress("model switches mid-slam")
    figs = switch_figures(ctx, SWITCH_TIMES_S[:1] if ctx.quick else SWITCH_TIMES_S)
    ok = all(f["thrust_beyond_lbf"] <= SWITCH_THRUST_TOL * RATED_LBF
             and f["n1_pct"] <= SWITCH_SPEED_TOL and f["n2_pct"] <= SWITCH_SPEED_TOL
             for f in figs)
    thrust = Plot("Model switch mid-slam: thrust step in the switch frame", "switch time s",
                  "thrust change beyond the frame before's own, % of rated")
    speeds = Plot("Model switch mid-slam: speed steps in the switch frame", "switch time s",
                  "speed change in the switch frame %")
    for a, b in (("aerothermo", "tf"), ("tf", "aerothermo")):
        row = [f for f in figs if f["from"] == a]
        x = [f["t_s"] for f in row]
        thrust.series.append(Series(f"{a} -> {b}", x, [100 * f["thrust_beyond_lbf"] / RATED_LBF
                                                       for f in row], True))
        speeds.series.append(Series(f"{a} -> {b} N1", x, [f["n1_pct"] for f in row], True))
        speeds.series.append(Series(f"{a} -> {b} N2", x, [f["n2_pct"] for f in row], True))
    thrust.bands.append(Band("limit 1 % of rated", 100 * SWITCH_THRUST_TOL,
                             100 * SWITCH_THRUST_TOL))
    speeds.bands.append(Band("limit 0.5 %", SWITCH_SPEED_TOL, SWITCH_SPEED_TOL))
    meas = {"worst_thrust_beyond_pct_of_rated": round(max(100 * f["thrust_beyond_lbf"]
                                                          / RATED_LBF for f in figs), 3),
            "worst_speed_pct": round(max(max(f["n1_pct"], f["n2_pct"]) for f in figs), 3),
            "switches": [{**f, "thrust_beyond_pct_of_rated": round(100 * f["thrust_beyond_lbf"]
                                                                   / RATED_LBF, 3),
                          "thrust_beyond_lbf": round(f["thrust_beyond_lbf"], 1),
                          "n1_pct": round(f["n1_pct"], 3), "n2_pct": round(f["n2_pct"], 3)}
                         for f in figs]}
    return Result(
        "model-switch", "Bumpless switch between the models mid-slam",
        "sea level static, ISA; throttle 0 -> 1 at 1 s -> 0 at 20 s at 120 Hz; the engine's model "
        "switched (state carried over) at " + ", ".join(f"{t:g}" for t in
                                                         sorted({f['t_s'] for f in figs}))
        + " s, both ways",
        meas, {"worst_thrust_beyond_pct_of_rated": f"at most {100 * SWITCH_THRUST_TOL:g}",
               "worst_speed_pct": f"at most {SWITCH_SPEED_TOL:g}"},
        "in the switch frame net thrust changes by at most 1 % of rated beyond the frame before's "
        "own change, N1 and N2 by at most 0.5 % (tests/test_propulsion.py)",
        "the model in use before the switch; tests/test_propulsion.py", "aerothermo", ok,
        [thrust, speeds], None)


def subidle_result(ctx) -> Result:
    ctx.progress("TF against aerothermo below idle")
    a, ok_a = subidle_figures(ctx, "aerothermo", ctx.quick)
    b, ok_b = subidle_figures(ctx, "tf", ctx.quick)
    figs, ok, judged = {}, True, False
    xs, ys, bx, lo, hi = [], [], [], [], []
    for i, (k, va) in enumerate(a.items(), 1):
        vb = b[k]
        f = {"aerothermo": None if va is None else round(va, 2),
             "tf": None if vb is None else round(vb, 2)}
        tol = SUBIDLE_TOL.get(k)
        if va is not None and vb is not None:
            f["dev_pct"] = round(100 * (vb / va - 1), 1)
            xs.append(i)
            ys.append(100 * (vb / va - 1))
            if tol is not None:
                lim = 100 * tol[1] if tol[0] == "rel" else 100 * tol[1] / abs(va)
                bx += [i - 0.3, i + 0.3]
                lo += [-lim, -lim]
                hi += [lim, lim]
        if tol is not None and not ctx.quick:
            good = va is not None and vb is not None and (
                abs(vb - va) <= tol[1] * abs(va) if tol[0] == "rel" else abs(vb - va) <= tol[1])
            f["tolerance"] = f"+-{tol[1]:.0%}" if tol[0] == "rel" else f"+-{tol[1]:g}"
            f["within"] = good
            ok = ok and good
            judged = True
        figs[k] = f
    for k, v in ok_a.items():
        good = v and ok_b.get(k, False)
        figs[k] = {"aerothermo": v, "tf": ok_b.get(k), "within": good}
        ok = ok and good
        judged = True
    plot = Plot("TF against aerothermo below idle: difference per figure",
                "figure number (order of results.json) -", "TF / aerothermo - 1 %",
                [Series("TF against aerothermo", xs, ys, True)],
                [Band("tolerance per figure (10-15 %; EGT 30 C)", lo, hi, bx)])
    if ctx.quick:
        figs["note"] = "quick: shown, not judged"
    return Result(
        "tf-vs-aerothermo-subidle", "TF against aerothermo below idle",
        ("quick: the windmill at 10,000 ft M0.5 after 20 s, not judged" if ctx.quick else
         "ISA; ground start (starter and ignition at 0 s, fuel at 10 s, 90 s), the same with 28 "
         "psia start air (hung), rundown from idle, windmills at 35,000 ft M0.8 and 10,000 ft "
         "M0.5 (100 s), windmill relight at 20,000 ft M0.75 (fuel on 60 s after the cut); "
         f"full-range engines at {SUB_DT_S:g} s"),
        figs, {k: (f"+-{t[1]:.0%} of the aerothermo figure" if t[0] == "rel"
                   else f"+-{t[1]:g} of the aerothermo figure") for k, t in SUBIDLE_TOL.items()},
        "start time +-10 %, rundown +-15 %, windmill speeds +-10 % (tests/test_tf.py), peak "
        "start EGT +-30 C (Part 60 start template); the hung start hangs and the relight reaches "
        "idle in both",
        "the aerothermo low-speed gas path; tests/test_tf.py; plausibility.md", "aerothermo",
        ok if judged else None, [plot], "tf")


def _needs_tf(fn):
    def run(ctx) -> list[Result]:
        return [fn(ctx)] if "tf" in ctx.models else []
    return run


def run_rates(ctx) -> list[Result]:
    return [rates_result(ctx, m) for m in ctx.models]


def run_switch(ctx) -> list[Result]:
    return [switch_result(ctx)] if set(ctx.models) == {"aerothermo", "tf"} else []


TESTS = [QtgTest("tf-vs-aerothermo-steady", "TF against aerothermo: steady grid",
                 _needs_tf(steady_result)),
         QtgTest("tf-vs-aerothermo-slams", "TF against aerothermo: slams", _needs_tf(slams_result)),
         QtgTest("tf-vs-aerothermo-subidle", "TF against aerothermo below idle",
                 _needs_tf(subidle_result)),
         QtgTest("update-rate-consistency", "Update-rate consistency, 30 to 240 Hz", run_rates),
         QtgTest("model-switch", "Bumpless model switch mid-slam", run_switch)]
