"""Generate the malfunction definition document docs/MALFUNCTIONS.md (14 CFR Part 60 App. A,
Table A3D item 12: per malfunction, how the instruments and the airframe vibration behave).

From the catalogue (engines/malfunctions.toml) and the cf6-class magnitudes, and from
measurements: each entry is inserted on the cf6-class engine on its rig (plugin/rig.py, the same
installed engine, systems and malfunction bus the aircraft flies) at a stated condition, and its
signature measured: the change of EGT, N1, N2, fuel flow, vibration, oil pressure, temperature
and quantity and net thrust, and how fast each changes.

    python scripts/malfunction_doc.py            # about a minute; writes docs/MALFUNCTIONS.md
    python scripts/malfunction_doc.py --check    # exit 1 if the document is out of date

tests/test_malfunction_doc.py keeps the document and the catalogue in step (the catalogue's hash
and every entry's text).
"""

from __future__ import annotations

import hashlib
import math
import sys
import time
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from plugin.engines import load_engine  # noqa: E402
from plugin.malfunctions import SENSOR_MODES, load_catalogue, value_text  # noqa: E402
from plugin.paths import engines_dir  # noqa: E402
from plugin.rig import CONDITIONS, Event, run_at  # noqa: E402
from plugin.units import degR_to_degC  # noqa: E402

DOC = ROOT / "docs" / "MALFUNCTIONS.md"
ENGINE = "cf6-class"
DT_S = 0.05                     # the engine data bus period: every sample of the indications
T_INSERT_S = 5.0


class Case(NamedTuple):
    """How an entry is shown: condition, value, extra events (t, key, value), window after the
    insertion, and what the document says of the case."""
    condition: str
    value: float = 1.0
    events: tuple = ()
    window_s: float = 30.0
    insert_s: float = T_INSERT_S
    note: str = ""


SLAM = ((T_INSERT_S + 2.0, "throttle", 1.0),)
# every catalogue entry's case (the test checks that each has one)
CASES = {
    "fan-damage": Case("take-off"),
    "hpc-deterioration": Case("take-off", note="at the same lever (the EEC holds N1)"),
    "hpt-deterioration": Case("take-off"),
    "lpt-deterioration": Case("take-off"),
    "compressor-stall": Case("take-off", 0.8, window_s=15.0,
                             note="severity 0.8: locked in (lever at take-off throughout)"),
    "severe-damage": Case("take-off", window_s=15.0),
    "n1-seizure": Case("cruise"),
    "n2-seizure": Case("cruise"),
    "flameout": Case("cruise"),
    "rollback": Case("cruise", window_s=60.0),
    "fuel-flow-fluctuation": Case("cruise", window_s=20.0),
    "fuel-pump-failure": Case("take-off"),
    "fuel-leak": Case("cruise", window_s=20.0,
                      note="the engine is unaffected: the leak shows in the tank's quantity"),
    "hot-start": Case("start", insert_s=0.0, window_s=90.0, note="manual start, no abort"),
    "hung-start": Case("start", insert_s=0.0, window_s=90.0),
    "no-light-off": Case("start", insert_s=0.0, window_s=40.0),
    "starter-failure": Case("start", insert_s=0.0, window_s=40.0),
    "start-valve-stuck-open": Case("start", insert_s=0.0, window_s=120.0),
    "tailpipe-fire": Case("start", insert_s=0.0, window_s=60.0),
    "oil-leak": Case("climb", window_s=420.0, note="engine left running"),
    "oil-pump-failure": Case("climb", window_s=60.0),
    "oil-filter-clog": Case("climb", window_s=60.0),
    "bearing-failure": Case("climb", window_s=300.0, note="engine left running"),
    "reverser-fails-to-deploy": Case("ground-idle", events=((T_INSERT_S + 1.0, "reverser", 1.0),),
                                     window_s=15.0, note="reverse selected 1 s after"),
    "reverser-fails-to-stow": Case("ground-idle", events=((1.0, "reverser", 1.0),
                                                          (T_INSERT_S + 1.0, "reverser", 0.0)),
                                   window_s=15.0,
                                   note="deployed at 1 s; stow selected 1 s after insertion"),
    "reverser-uncommanded-deploy": Case("climb", window_s=20.0),
    "engine-fire": Case("cruise", window_s=40.0, note="no crew action"),
    "fire-loop-fault": Case("cruise", 2.0, window_s=20.0, note="both loops: a false warning"),
    "eec-alternate-mode": Case("cruise"),
    "vsv-off-schedule": Case("ground-idle", events=SLAM, window_s=20.0,
                             note="a slam from ground idle to take-off 2 s after insertion"),
    "bleed-valve-stuck": Case("take-off", events=((T_INSERT_S + 2.0, "throttle", 0.0),),
                              window_s=20.0, note="a chop from take-off to idle 2 s after"),
}
for _sid in ("sensor-n1", "sensor-n2", "sensor-egt", "sensor-fuel-flow", "sensor-oil-pressure",
             "sensor-oil-temperature"):
    CASES[_sid] = Case("ground-idle", 2.0, events=SLAM, window_s=20.0,
                       note="mode 2 (stuck), then a slam to take-off 2 s after")
for _sid in ("sensor-oil-quantity", "sensor-vibration"):    # they hardly move in a slam
    CASES[_sid] = Case("take-off", 3.0, window_s=10.0, note="mode 3 (garbage)")


class Channel(NamedTuple):
    name: str
    unit: str
    get: object                   # (Sample) -> float
    threshold: float              # a change smaller than this is "no change"


def _vib(s):
    i = s.systems.indicated
    return max(i.vibration_n1, i.vibration_n2)


TRUE = (
    Channel("EGT", "C", lambda s: degR_to_degC(s.out.egt_degR), 5.0),
    Channel("N1", "%", lambda s: s.out.n1_pct, 0.5),
    Channel("N2", "%", lambda s: s.out.n2_pct, 0.5),
    Channel("fuel flow", "pph", lambda s: s.out.fuel_flow_pph, 50.0),
    Channel("vibration", "units", _vib, 0.2),
    Channel("oil pressure", "psi", lambda s: s.systems.oil.pressure_psid, 2.0),
    Channel("oil temperature", "C", lambda s: degR_to_degC(s.systems.oil.temperature_degR), 2.0),
    Channel("oil quantity", "qt", lambda s: s.systems.oil.quantity_qt, 0.5),
    Channel("thrust", "lbf", lambda s: s.out.thrust_lbf, 300.0),
)
INDICATED = {  # a sensor entry: what the cockpit shows less the truth
    "sensor-n1": Channel("N1 indicated - true", "%",
                         lambda s: s.systems.indicated.n1_pct - s.out.n1_pct, 0.5),
    "sensor-n2": Channel("N2 indicated - true", "%",
                         lambda s: s.systems.indicated.n2_pct - s.out.n2_pct, 0.5),
    "sensor-egt": Channel("EGT indicated - true", "C",
                          lambda s: s.systems.indicated.egt_degR - s.out.egt_degR, 5.0),
    "sensor-fuel-flow": Channel("fuel flow indicated - true", "pph",
                                lambda s: s.systems.indicated.fuel_flow_pph
                                - s.out.fuel_flow_pph, 50.0),
    "sensor-oil-pressure": Channel("oil pressure indicated - true", "psi",
                                   lambda s: s.systems.indicated.oil_pressure_psid
                                   - s.systems.oil.pressure_psid, 2.0),
    "sensor-oil-temperature": Channel("oil temperature indicated - true", "C",
                                      lambda s: s.systems.indicated.oil_temperature_degR
                                      - s.systems.oil.temperature_degR, 2.0),
    "sensor-oil-quantity": Channel("oil quantity indicated - true", "qt",
                                   lambda s: s.systems.indicated.oil_quantity_qt
                                   - s.systems.oil.quantity_qt, 0.5),
    "sensor-vibration": Channel("vibration indicated - AVM", "units", _vib, 0.2),
}


def catalogue_hash() -> str:
    """sha256 of the catalogue and of every engine's magnitudes file (what the document is
    generated from; the test compares it)."""
    h = hashlib.sha256()
    files = [engines_dir() / "malfunctions.toml"] + sorted(engines_dir().glob("*/malfunctions.toml"))
    for f in files:
        h.update(f.relative_to(engines_dir()).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def signature(samples, t_ins: float, ch: Channel):
    """(before, peak change, change at the end, time from insertion to 63 % of the peak change)
    of one channel."""
    before = [ch.get(s) for s in samples if t_ins - 1.0 <= s.t_s <= t_ins]
    ref = sum(before) / len(before) if before else ch.get(samples[0])
    after = [(s.t_s, ch.get(s) - ref) for s in samples if s.t_s > t_ins]
    if not after:
        return ref, 0.0, 0.0, math.nan
    peak = max(after, key=lambda p: abs(p[1]))[1]
    end = after[-1][1]
    t63 = next((t - t_ins for t, d in after if abs(d) >= 0.63 * abs(peak)), math.nan)
    return ref, peak, end, t63


def new_alerts(samples, t_ins: float, reference=None) -> str:
    """The EICAS alerts that came on after the insertion (and not in the reference run), with
    the time from the insertion."""
    from plugin.systems.indications import alert_text
    before = set()
    for s in samples:
        if s.t_s <= t_ins:
            before |= {n for n, on in zip(s.systems.alerts._fields, s.systems.alerts) if on}
    if reference is not None:
        for s in reference:
            before |= {n for n, on in zip(s.systems.alerts._fields, s.systems.alerts) if on}
    seen = {}
    for s in samples:
        if s.t_s > t_ins:
            for n, on in zip(s.systems.alerts._fields, s.systems.alerts):
                if on and n not in before and n not in seen:
                    seen[n] = s.t_s - t_ins
    return ", ".join(f"{alert_text(n)} {t:.1f} s" for n, t in seen.items()) or "-"


def cell(peak: float, end: float, t63: float, ch: Channel) -> str:
    if abs(peak) < ch.threshold and abs(end) < ch.threshold:
        return "-"
    nd = 0 if ch.unit in ("C", "pph", "lbf") else 1
    txt = f"{peak:+.{nd}f}"
    if abs(end - peak) >= ch.threshold and abs(end) < 0.8 * abs(peak):
        txt += f" (end {end:+.{nd}f})"
    return txt + f" in {t63:.1f} s"


def measure(mid: str, case: Case, model, initial: dict):
    c = CONDITIONS[case.condition]
    events = [Event(case.insert_s, f"mf.{mid}", case.value)] + \
        [Event(t, k, v) for t, k, v in case.events]
    if c.name not in initial:
        from plugin.rig import condition_inputs
        inp = condition_inputs(model, c)
        initial[c.name] = model.initial_state(model.clamp_inputs(inp)[0], running=c.running)
    samples, evs = run_at(ENGINE, model, c, events, case.insert_s + case.window_s, DT_S,
                          initial=initial[c.name])
    ref_t = case.insert_s if case.insert_s > 0 else 0.0
    if (case.insert_s == 0.0 or case.events) and mid not in INDICATED:
        # a start or a manoeuvre: against the same flown without the malfunction
        normal, _ = run_at(ENGINE, model, c, [e for e in events[1:]],
                           case.insert_s + case.window_s, DT_S, initial=initial[c.name])
        sig = {"alerts": new_alerts(samples, ref_t, normal)}
        for ch in TRUE:
            d = [ch.get(a) - ch.get(b) for a, b in zip(samples, normal)]
            k = max(range(len(d)), key=lambda j: abs(d[j]))
            t63 = next((samples[j].t_s for j in range(len(d)) if abs(d[j]) >= 0.63 * abs(d[k])),
                       math.nan)
            sig[ch.name] = cell(d[k], d[-1], t63, ch)
        return sig, evs, samples
    chans = (INDICATED[mid],) if mid in INDICATED else TRUE
    sig = {"alerts": new_alerts(samples, ref_t)}
    for ch in chans:
        _, peak, end, t63 = signature(samples, ref_t, ch)
        sig[ch.name] = cell(peak, end, t63, ch)
    return sig, evs, samples


def write(results: dict, cat, took_s: float) -> str:
    lines = [
        "# Malfunction definition document",
        "",
        "Generated by `python scripts/malfunction_doc.py` from the catalogue "
        "(`engines/malfunctions.toml`), the cf6-class magnitudes "
        "(`engines/cf6-class/malfunctions.toml`) and measurements on the cf6-class engine's rig "
        "(`plugin/rig.py`: the installed engine, its systems and the malfunction bus the aircraft "
        "flies), standard day, engine data bus rate "
        f"({DT_S:g} s). Do not edit by hand: `tests/test_malfunction_doc.py` keeps it in step.",
        "",
        f"catalogue: {catalogue_hash()}",
        "",
        "14 CFR Part 60 App. A Table A3D item 12 asks, per malfunction, how the engine instruments "
        "and the airframe vibration behave. Each entry below is inserted at its stated "
        "condition at the severity stated (1: the worst the catalogue offers), and its "
        "signature measured: the largest change of each trace from its value before the "
        "insertion, the change at the end of the window where it differs, and the time from "
        "the insertion to 63 % of the largest change. For the start entries and those shown in "
        "a manoeuvre (a slam, a chop, a reverser selection) the change is against the same "
        "flown without the malfunction; for the sensors, what the "
        "cockpit shows less the truth. The alerts are the EICAS messages that came on, with "
        "the time from the insertion. '-' is no change. Vibration is the larger of the N1 and "
        "N2 AVM readings (units, 5 the gauge's top); the airframe vibration cue follows it.",
        "",
        "## Signatures",
        "",
        "| entry | condition | " + " | ".join(f"{c.name} ({c.unit})" for c in TRUE)
        + " | alerts |",
        "|---" * (3 + len(TRUE)) + "|",
    ]
    for e in cat.entries:
        sig, _, _ = results[e.id]
        case = CASES[e.id]
        if e.id in INDICATED:
            ch = INDICATED[e.id]
            cells = [f"{ch.name}: {sig[ch.name]} {ch.unit}"] + [""] * (len(TRUE) - 1)
        else:
            cells = [sig[c.name] for c in TRUE]
        lines.append(f"| `{e.id}` | {case.condition}, {value_text(e, case.value)} | "
                     + " | ".join(cells) + f" | {sig['alerts']} |")
    lines += ["", "## Entries", ""]
    for e in cat.entries:
        sig, evs, _ = results[e.id]
        case = CASES[e.id]
        c = CONDITIONS[case.condition]
        lines += [
            f"### {e.index}. `{e.id}` ({e.system})",
            "",
            f"- kind: {e.kind}"
            + (" (modes: " + ", ".join(f"{k} {n}" for k, n in SENSOR_MODES.items()) + ")"
               if e.kind == "sensor" else ""),
            f"- acts on: {e.acts_on}",
            f"- indications: {e.indications}",
            f"- listed by: {', '.join(e.listed_by)}",
            f"- measured at: {c.name}; {value_text(e, case.value)} at {case.insert_s:g} s"
            + (f"; {case.note}" if case.note else "") + f"; window {case.window_s:g} s",
        ]
        events = [f"{t:.1f} s: {txt.split(': ', 1)[1]}" for t, txt in evs
                  if "inserted" not in txt]
        if events:
            lines.append("- events: " + "; ".join(events[:6])
                         + (f" (and {len(events) - 6} more)" if len(events) > 6 else ""))
        lines.append("")
    lines.append(f"Measured in {took_s:.0f} s on {_machine()}.")
    return "\n".join(lines) + "\n"


def _machine() -> str:
    import platform
    return f"{platform.machine()}, Python {platform.python_version()}"


def main(argv: list[str]) -> int:
    check = "--check" in argv
    if check:
        text = DOC.read_text() if DOC.is_file() else ""
        ok = f"catalogue: {catalogue_hash()}" in text
        print("docs/MALFUNCTIONS.md is " + ("up to date" if ok else
                                            "out of date: python scripts/malfunction_doc.py"))
        return 0 if ok else 1
    cat = load_catalogue()
    missing = [e.id for e in cat.entries if e.id not in CASES]
    if missing:
        print(f"no case for {', '.join(missing)}", file=sys.stderr)
        return 2
    model = load_engine(ENGINE)
    initial: dict = {}
    results = {}
    t0 = time.perf_counter()
    for k, e in enumerate(cat.entries):
        print(f"  [{k + 1}/{len(cat.entries)}] {e.id} ...", file=sys.stderr, flush=True)
        results[e.id] = measure(e.id, CASES[e.id], model, initial)
    DOC.write_text(write(results, cat, time.perf_counter() - t0))
    print(f"wrote {DOC} ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
