"""The systems around the engines (issue 13) against their reference bands: one table, each figure
measured here with the plug-in's own commands (the engine command line runs the installed engine:
model, start air, autostart, reverser, oil, indications; the flights are real JSBSim runs).

    python scripts/systems_report.py            (about 3 minutes on a 2-core machine)

Bands: ../shared/reference/systems.md and plausibility.md, as issue 13 quotes them.
"""

from __future__ import annotations

import csv
import io
import sys
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from plugin.__main__ import main  # noqa: E402
from plugin.metrics import lag_time_constant_s  # noqa: E402

RATED_LBF = 57_900.0
TMP = Path(tempfile.mkdtemp(prefix="systems_report_"))
rows_out: list[tuple[str, str, str, str]] = []


def say(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run(*args) -> list[dict]:
    """python -m plugin ARGS --csv F in this process: the CSV's rows."""
    out = TMP / f"r{len(list(TMP.iterdir()))}.csv"
    o, e = io.StringIO(), io.StringIO()
    with redirect_stdout(o), redirect_stderr(e):
        rc = main([str(a) for a in args] + ["--csv", str(out)])
    if rc != 0:
        raise SystemExit(f"{' '.join(map(str, args))}: exit {rc}\n{e.getvalue()}")
    return list(csv.DictReader(out.open()))


def f(r: dict, k: str) -> float:
    return float(r[k])


def at(rows, t: float) -> dict:
    return next(r for r in rows if f(r, "time_s") >= t - 1e-9)


def band(name: str, value: float, lo: float, hi: float, fmt: str = "{:.1f}", unit: str = "",
         where: str = "") -> None:
    ok = lo <= value <= hi
    rows_out.append((name, fmt.format(value) + unit, f"{lo:g}..{hi:g}{unit}",
                     ("PASS" if ok else "MISS") + (f" ({where})" if where else "")))


def check(name: str, value: str, target: str, ok: bool, where: str = "") -> None:
    rows_out.append((name, value, target, ("PASS" if ok else "MISS")
                     + (f" ({where})" if where else "")))


def lag_s(rows, true_key: str, ind_key: str, t0: float) -> float:
    """A sensor's time constant from the transient after t0 (plugin.metrics)."""
    sel = [r for r in rows if f(r, "time_s") >= t0]
    return lag_time_constant_s([f(r, "time_s") for r in sel], [f(r, true_key) for r in sel],
                               [f(r, ind_key) for r in sel])


ENG = ("engine", "cf6-class")


def oil() -> None:
    say("oil: idle, take-off, cold-soaked warm-up, climb, cruise, windmill ...")
    r = run(*ENG, "--at", "0", "throttle=0", "--until", "1")[-1]
    band("oil pressure, ground idle, standard day", f(r, "oil_pressure_psi"), 15, 45, unit=" psi")
    r = run(*ENG, "--at", "0", "throttle=1", "--until", "1")[-1]
    band("oil pressure, take-off", f(r, "oil_pressure_psi"), 55, 110, unit=" psi")
    cold = run(*ENG, "--disa-degR", "-45", "--init", "off", "--dt", "0.05",
               "--at", "0", "starter=1", "ignition=1", "--at", "14", "cutoff=0",
               "--at", "75", "starter=0", "ignition=0", "--at", "675", "throttle=1",
               "--at", "975", "throttle=0.75", "--until", "2175", "--every", "20")
    t_idle = next(f(r, "time_s") for r in cold if r["phase"] == "run")
    r10 = at(cold, t_idle + 600.0)
    band("oil temperature 10 min after a start at OAT -10 C (soaked)",
         f(r10, "oil_temperature_degC"), 40, 160, unit=" C")
    r1 = at(cold, t_idle + 60.0)
    check("  and 1 min after it (a warm-up of minutes, not instant)",
          f"{f(r1, 'oil_temperature_degC'):.1f} C", "< 40 C", f(r1, "oil_temperature_degC") < 40)
    hot = max(f(r, "oil_temperature_degC") for r in cold if f(r, "time_s") >= 675)
    band("oil temperature max, 5 min take-off then 20 min climb power", hot, -60, 160,
         unit=" C")
    q0, qi = f(cold[0], "oil_quantity_qt"), f(at(cold, t_idle + 60.0), "oil_quantity_qt")
    band("oil quantity drop after start (gulping)", q0 - qi, 2, 6, unit=" qt")
    down = run(*ENG, "--at", "0", "throttle=0", "--at", "10", "cutoff=1", "--until", "310",
               "--every", "60", "--dt", "0.05")
    band("oil quantity recovered 5 min after shutdown (of the drop)",
         100.0 * (f(down[-1], "oil_quantity_qt") - f(down[0], "oil_quantity_qt")) / (q0 - qi),
         70, 130, fmt="{:.0f}", unit=" %")
    cr = run(*ENG, "--alt-ft", "35000", "--mach", "0.8", "--at", "0", "throttle=0.88",
             "--until", "1800", "--dt", "0.05", "--every", "200")
    band("oil temperature settled in cruise, FL350 M0.80", f(cr[-1], "oil_temperature_degC"),
         70, 130, unit=" C", where=f"N1 {f(cr[-1], 'n1_pct'):.1f} %")
    wm = run(*ENG, "--alt-ft", "35000", "--mach", "0.8", "--at", "0", "throttle=0",
             "--at", "5", "cutoff=1", "--until", "300", "--dt", "0.05", "--every", "100")
    band("oil pressure windmilling, FL350 M0.80", f(wm[-1], "oil_pressure_psi"), 0.01, 200,
         unit=" psi", where=f"N2 {f(wm[-1], 'n2_pct'):.1f} %")


def reverser() -> None:
    say("reverser: timing, force at 100-130 kt, interlocks ...")
    rows = run(*ENG, "--mach", "0.1815", "--on-ground", "1", "--at", "0", "throttle=0",
               "--at", "1", "reverser=1", "--at", "12", "reverser=0", "--until", "20")
    t_dep = next(f(r, "time_s") for r in rows if f(r, "reverser_pos") > 0.95)
    band("reverser deploy time (command to deployed)", t_dep - 1.0, 1.5, 2.5, fmt="{:.2f}",
         unit=" s")
    t_st = next(f(r, "time_s") for r in rows if f(r, "time_s") > 12 and f(r, "reverser_pos") == 0.0)
    band("reverser stow time (command to stowed and locked)", t_st - 12.0, 1.5, 2.5,
         fmt="{:.2f}", unit=" s")
    transit = [r for r in rows if 0.0 < f(r, "reverser_pos") < 0.95]
    amber = sum(f(r, "alert_reverser_unlocked") for r in transit) / len(transit)
    green = f(at(rows, 6.0), "alert_reverser_deployed")
    check("amber in transit (share of the transit's frames; alerts sampled at 20 Hz), green "
          "deployed", f"amber {100 * amber:.0f} %, green {green:g}", ">= 95 %, 1",
          amber >= 0.95 and green == 1.0)
    for kt in (100, 120, 130):
        m = kt * 1.68781 / 1116.45
        r = run(*ENG, "--mach", f"{m:.4f}", "--on-ground", "1", "--at", "0", "throttle=0",
                "--at", "0.1", "reverser=1", "--until", "14")[-1]
        band(f"maximum reverse net force at {kt} kt, of rated take-off thrust",
             -100.0 * f(r, "thrust_lbf") / RATED_LBF, 15, 50, fmt="{:.1f}", unit=" %",
             where=f"N1 {f(r, 'n1_pct'):.1f} %")
    air = run(*ENG, "--alt-ft", "2000", "--mach", "0.25", "--on-ground", "0", "--at", "0",
              "throttle=0", "--at", "1", "reverser=1", "--until", "6")
    check("reverser commanded in the air", f"position {max(f(r, 'reverser_pos') for r in air):g}",
          "stays stowed", max(f(r, "reverser_pos") for r in air) == 0.0)


def start_air() -> None:
    say("start air: APU, no air, cross-bleed, duty cycle ...")
    r = run(*ENG, "--init", "off", "--until", "1")[0]
    band("duct pressure, APU bleed at sea level, before start", f(r, "duct_pressure_psig"),
         32, 47, unit=" psig")
    r = run(*ENG, "--init", "off", "--at", "0", "apu_bleed=0", "starter=1", "--until", "30",
            "--every", "120")[-1]
    check("no duct pressure: N2 after 30 s with the starter on", f"{f(r, 'n2_pct'):g} %", "0 %",
          f(r, "n2_pct") == 0.0)
    long = run(*ENG, "--init", "off", "--at", "0", "starter=1", "--until", "420",
               "--dt", "0.05", "--every", "20")
    t_trip = next((f(r, "time_s") for r in long if f(r, "starter_duty_exceeded") == 1.0), None)
    peak = max(f(r, "n2_pct") for r in long)
    check("continuous dry cranking: the duty-cycle limit trips (5 min on is the extended limit)",
          f"trips at {t_trip:.0f} s; crank N2 then {f(long[-1], 'n2_pct'):.1f} % "
          f"(peak {peak:.1f} %)" if t_trip else "no trip", "trips after 300 s",
          t_trip is not None and t_trip >= 240.0)
    seq = run(*ENG, "--init", "off", "--dt", "0.05", "--every", "20",
              "--at", "0", "starter=1", "ignition=1", "--at", "12", "cutoff=0",
              "--at", "60", "starter=0", "--at", "70", "cutoff=1",
              "--at", "130", "starter=1", "--at", "142", "cutoff=0",
              "--at", "190", "starter=0", "--at", "200", "cutoff=1",
              "--at", "260", "starter=1", "--at", "272", "cutoff=0", "--until", "330")
    t_run = [f(r, "time_s") for r, q in zip(seq[1:], seq) if r["phase"] == "run"
             and q["phase"] != "run"]
    trips = max(f(r, "starter_duty_exceeded") for r in seq)
    check("three normal starts, 70 s apart (1 min on / 1 min off)",
          f"{len(t_run)} reached idle, trip {trips:g}", "3, no trip",
          len(t_run) == 3 and trips == 0.0)


def flights() -> None:
    say("flights: rejected take-off with and without reverse, cross-bleed starts ...")
    sys.path.insert(0, str(ROOT / "tests"))
    from test_systems_flights import stop_distance_ft, time_to, col, eng
    plain = run("fly", ROOT / "scripts" / "b747p_rejected_takeoff.xml", "--no-rerun")
    rev = run("fly", ROOT / "scripts" / "b747p_rejected_takeoff_reverse.xml", "--no-rerun")
    d0, t0 = stop_distance_ft(plain)
    d1, t1 = stop_distance_ft(rev)
    check("rejected take-off from 120 kt, maximum brakes: stop distance",
          f"{d1:.0f} ft / {t1:.1f} s with reverse, {d0:.0f} ft / {t0:.1f} s without",
          "shorter with reverse", d1 < d0, where=f"{100 * (1 - d1 / d0):.1f} % shorter")
    xb = run("fly", ROOT / "scripts" / "b747p_crossbleed_start.xml", "--no-rerun")
    text = (ROOT / "scripts" / "b747p_crossbleed_start.xml").read_text()
    weak = TMP / "weak.xml"
    weak.write_text(text.replace('name="fcs/throttle-cmd-norm[3]" value="0.45"',
                                 'name="fcs/throttle-cmd-norm[3]" value="0"')
                    .replace("propulsion/engine[2]/n2 ge 20", "propulsion/engine[2]/n2 ge 16"))
    xw = run("fly", weak, "--no-rerun")
    ts = time_to(col(xb, "time_s"), col(xb, eng(2, "n2")), 55.0) - 8.0
    tw = time_to(col(xw, "time_s"), col(xw, eng(2, "n2")), 55.0) - 8.0
    check("cross-bleed start to 55 % N2: donor advanced vs at idle",
          f"{ts:.1f} s vs {tw:.1f} s", "slower from an idle donor", tw > ts)


def autostart_and_indications() -> None:
    say("autostart, sensor lags ...")
    rows = run(*ENG, "--init", "off", "--at", "0", "autostart=1", "cutoff=0", "starter=1",
               "--until", "90", "--every", "12")
    t_run = next((f(r, "time_s") for r in rows if r["phase"] == "run"), None)
    fault = max(f(r, "alert_autostart_fault") for r in rows)
    check("autostart on the ground (APU): reaches idle without intervention",
          f"idle at {t_run} s, fault {fault:g}", "idle, no fault", t_run is not None
          and fault == 0.0)
    slam = run(*ENG, "--at", "0", "throttle=0", "--at", "2", "throttle=1", "--until", "25",
               "--every", "2")
    for r in slam:
        r["egt_degC"] = f(r, "egt_degR") / 1.8 - 273.15
    band("indicated EGT lag in a slam (time constant)",
         lag_s(slam, "egt_degC", "ind_egt_degC", 2.0), 0.5, 3.0, fmt="{:.2f}", unit=" s")
    band("indicated fuel flow lag in a slam (time constant)",
         lag_s(slam, "fuel_flow_pph", "ind_fuel_flow_pph", 2.0), 1.5, 2.5, fmt="{:.2f}",
         unit=" s")


def cost() -> None:
    say("cost of the systems (bench's figure) ...")
    from plugin.cli.bench import systems_cost
    c = systems_cost(4000, 5)
    band("systems and indications of four engines, per frame", c["systems_us"], 0, 40,
         fmt="{:.1f}", unit=" us", where="median of 5 repeats; python -m plugin bench")


def main_report() -> int:
    for part in (oil, reverser, start_air, autostart_and_indications, flights, cost):
        part()
    w = [max(len(r[k]) for r in rows_out) for k in range(3)]
    print(f"{'figure':<{w[0]}}  {'measured':<{w[1]}}  {'band':<{w[2]}}  verdict")
    for r in rows_out:
        print(f"{r[0]:<{w[0]}}  {r[1]:<{w[1]}}  {r[2]:<{w[2]}}  {r[3]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main_report())
