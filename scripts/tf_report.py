"""Issue 5 figures: the cf6-class transfer-function model against its aerothermo engine (steady
grid, slams with Part 60 times, update rates), the thrust and speed changes at a mid-slam model
switch, and below idle (start, hung start, rundown, windmill, relight). Run:
python scripts/tf_report.py"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from plugin.atmosphere import flight_condition          # noqa: E402
from plugin.engines import load_engine                   # noqa: E402
from plugin.interfaces import engine_inputs, with_command, with_lever  # noqa: E402
from plugin.tf.model import load_tf                      # noqa: E402

RATED = 58000.0


def cond(at, alt, mach, lever=0.0):
    fc = flight_condition(alt, mach, 0.0, at.p.inlet_recovery)
    return engine_inputs(lever, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach)


def main() -> None:
    from test_tf import part60_times, slam
    at = load_engine("cf6-class").running_model
    tf = load_tf(ROOT / "engines" / "cf6-class", at)
    worst = {}
    for alt in (0.0, 20000.0, 35000.0):
        for mach in (0.0, 0.5, 0.8):
            for lev in (0.0, 0.5, 1.0):
                inp = cond(at, alt, mach, lev)
                _, a = at.initial_state(inp)
                _, b = tf.initial_state(inp)
                for k, x, y, den in (("N1", a.n1_pct, b.n1_pct, a.n1_pct),
                                     ("N2", a.n2_pct, b.n2_pct, a.n2_pct),
                                     ("EGT", a.t45_degR, b.t45_degR, a.t45_degR),
                                     ("fuel", a.wf_pph, b.wf_pph, a.wf_pph),
                                     ("thrust", a.thrust_lbf, b.thrust_lbf,
                                      max(abs(a.thrust_lbf), 0.1 * RATED))):
                    e = abs(y - x) / den
                    if e > worst.get(k, (0.0,))[0]:
                        worst[k] = (e, alt, mach, lev)
    print("steady grid (27 points), worst relative errors:")
    for k, v in worst.items():
        print(f"  {k:6s} {100 * v[0]:.2f} % at {v[1]:g} ft M{v[2]:g} throttle {v[3]:g}")
    for alt, mach in ((0.0, 0.0), (35000.0, 0.8)):
        inp = cond(at, alt, mach)
        a, b = slam(at, inp, 1 / 120), slam(tf, inp, 1 / 120)
        err = max(abs(x[1] - y[1]) for x, y in zip(a, b))
        print(f"slams {alt:g} ft M{mach:g}: thrust within {100 * err / RATED:.1f} % of rated")
        for name, t0, t1 in (("accel", 1.0, 20.0), ("decel", 20.0, 40.0)):
            (ia, ta), (ib, tb) = part60_times(a, t0, t1), part60_times(b, t0, t1)
            print(f"  {name}: Ti {ia:.2f} -> {ib:.2f} s ({100 * (ib / ia - 1):+.0f} %), "
                  f"Tt {ta:.2f} -> {tb:.2f} s ({100 * (tb / ta - 1):+.0f} %)")
    inp = cond(at, 0.0, 0.0)
    ref = {t: f for t, f, _, _ in slam(tf, inp, 1 / 240, until=30.0)}
    for hz in (30, 60, 120):
        dev = max(abs(f - ref[t]) for t, f, _, _ in slam(tf, inp, 1 / hz, until=30.0) if t in ref)
        print(f"update rate {hz} Hz against 240 Hz: thrust within {100 * dev / RATED:.2f} % of rated")
    worst_f = worst_n = 0.0
    full = {m: load_engine("cf6-class", model=m) for m in ("aerothermo", "tf")}
    for start, to in (("aerothermo", "tf"), ("tf", "aerothermo")):
        for t_sw in (2.5, 4.0, 22.0):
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
            worst_f = max(worst_f, abs(o2.thrust_lbf - o.thrust_lbf) - abs(o.thrust_lbf
                                                                          - prev.thrust_lbf))
            worst_n = max(worst_n, abs(o2.n1_pct - o.n1_pct), abs(o2.n2_pct - o.n2_pct))
    print(f"mid-slam switches (6): thrust change beyond the frame's own {100 * worst_f / RATED:.2f} "
          f"% of rated, speeds {worst_n:.2f} % in the switch frame")
    regimes()


def _apply(inp, kv):
    """inp with the commands of kv and its start-air pressure (start_air_psia)."""
    kv = dict(kv)
    if "start_air_psia" in kv:
        inp = inp._replace(supply=inp.supply._replace(start_air_psia=kv.pop("start_air_psia")))
    return with_command(inp, **kv)


def _fly(m, alt, mach, running, events, until, dt=0.02):
    fc = flight_condition(alt, mach, 0.0, m.p.inlet_recovery)
    inp = engine_inputs(0.0, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach,
                        cutoff=not running)
    for te, kv in events:
        if te == 0:
            inp = _apply(inp, kv)
    s, o = m.initial_state(inp, running=running)
    rows = [(0.0, o)]
    for k in range(1, int(round(until / dt)) + 1):
        t = (k - 1) * dt
        for te, kv in events:
            if te > 0 and te - dt / 2 <= t < te + dt / 2:
                inp = _apply(inp, kv)
        s, o = m.step(s, inp, dt)
        rows.append((k * dt, o))
    return rows


def regimes() -> None:
    """Below idle: the TF engine's table-based torque integration against the aerothermo engine's
    low-speed gas path (the same transitions around both)."""
    print("below idle, aerothermo -> TF:")
    res = {}
    for model in ("aerothermo", "tf"):
        m = load_engine("cf6-class", model=model)
        r = {}
        rows = _fly(m, 0, 0, False, [(0, dict(starter=True, ignition=True)),
                                     (10.0, dict(cutoff=False))], 90)
        r["ground start, starter on to idle (s)"] = next(t for t, o in rows if o.phase == "run")
        r["peak start EGT (degC)"] = max(o.egt_degR for _, o in rows) / 1.8 - 273.15
        rows = _fly(m, 0, 0, False, [(0, dict(starter=True, ignition=True, start_air_psia=28.0)),
                                     (10.0, dict(cutoff=False))], 90)
        r["hung start at 28 psia start air, N2 (%)"] = rows[-1][1].n2_pct
        rows = _fly(m, 0, 0, True, [(1.0, dict(cutoff=True))], 100)
        r["rundown idle -> 5 % N2 (s)"] = next(t for t, o in rows if t > 1 and o.n2_pct < 5) - 1
        for alt, mach in ((35000, 0.8), (10000, 0.5)):
            o = _fly(m, alt, mach, True, [(0.5, dict(cutoff=True))], 100)[-1][1]
            r[f"windmill {alt} ft M{mach}: N1 (%)"] = o.n1_pct
            r[f"windmill {alt} ft M{mach}: N2 (%)"] = o.n2_pct
        rows = _fly(m, 20000, 0.75, True, [(0.5, dict(cutoff=True)),
                                           (60.5, dict(cutoff=False, ignition=True))], 120)
        r["relight 20,000 ft M0.75, fuel on to idle (s)"] = next(
            t for t, o in rows if t > 60.5 and o.phase == "run") - 60.5
        res[model] = r
    for k, a in res["aerothermo"].items():
        b = res["tf"][k]
        print(f"  {k}: {a:.1f} -> {b:.1f} ({100 * (b / a - 1):+.1f} %)")


if __name__ == "__main__":
    main()
