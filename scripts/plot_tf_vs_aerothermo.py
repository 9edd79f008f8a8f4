"""The cf6-class transfer-function model against its aerothermo engine, as a picture: writes
logs/tf_vs_aerothermo.svg (standard library only).

    .venv/bin/python scripts/plot_tf_vs_aerothermo.py [OUT.svg]

Six panels, the aerothermo engine (blue) and the TF engine (orange) on the same inputs: thrust,
N1 and N2 through an idle -> maximum -> idle slam at sea-level static (throttle up at 1 s, down at
20 s), thrust through the same slam at 35,000 ft / M0.80, and N2 and EGT through a ground start
(starter and ignition at 0 s, fuel at 10 s: below idle the TF engine integrates torques on its
tables). The numbers behind it: scripts/tf_report.py.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from plugin.atmosphere import flight_condition      # noqa: E402
from plugin.engines import load_engine               # noqa: E402
from plugin.interfaces import EngineInputs, engine_inputs, with_command, with_lever  # noqa: E402
from plugin.svg import PANEL_H as H, PANEL_W as W, panel, panels_svg  # noqa: E402

COLOURS = {"aerothermo": "#1f77b4", "tf": "#ff7f0e"}


def condition(m, alt_ft: float, mach: float, **kw) -> EngineInputs:
    fc = flight_condition(alt_ft, mach, 0.0, m.p.inlet_recovery)
    return engine_inputs(0.0, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach, **kw)


def slam(m, alt_ft: float, mach: float, dt: float = 1 / 60, until: float = 40.0):
    inp = condition(m, alt_ft, mach)
    s, _ = m.initial_state(inp)
    rows = []
    for k in range(int(round(until / dt))):
        t = k * dt
        s, o = m.step(s, with_lever(inp, 1.0 if 1.0 <= t < 20.0 else 0.0), dt)
        rows.append(((k + 1) * dt, o))
    return rows


def ground_start(m, dt: float = 0.05, until: float = 70.0):
    inp = condition(m, 0.0, 0.0, cutoff=True, starter=True, ignition=True)
    s, _ = m.initial_state(inp, running=False)
    rows = []
    for k in range(int(round(until / dt))):
        if k * dt >= 10.0:
            inp = with_command(inp, cutoff=False)
        s, o = m.step(s, inp, dt)
        rows.append(((k + 1) * dt, o))
    return rows


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else ROOT / "logs" / "tf_vs_aerothermo.svg"
    runs = {}
    for model in ("aerothermo", "tf"):
        m = load_engine("cf6-class", model=model)
        runs[model] = (slam(m, 0.0, 0.0), slam(m, 35000.0, 0.8), ground_start(m))
    specs = [(0, "thrust_lbf", "SLS slam: net thrust", "lbf"),
             (0, "n1_pct", "SLS slam: N1", "%"),
             (0, "n2_pct", "SLS slam: N2", "%"),
             (1, "thrust_lbf", "35,000 ft M0.80 slam: net thrust", "lbf"),
             (2, "n2_pct", "ground start: N2", "%"),
             (2, "egt_degR", "ground start: EGT", "degC")]
    body = []
    for i, (run, field, title, unit) in enumerate(specs):
        lines = {}
        for model, traces in runs.items():
            rows = traces[run]
            conv = (lambda v: v / 1.8 - 273.15) if unit == "degC" else (lambda v: v)
            lines[model] = [(t, conv(getattr(o, field))) for t, o in rows]
        t_end = runs["aerothermo"][run][-1][0]
        body.append(panel((i % 2) * W, (i // 2) * H, title, t_end, lines, COLOURS, unit=unit))
    svg = panels_svg(body, 2, 3, 'cf6-class: aerothermo engine (<tspan '
                     f'fill="{COLOURS["aerothermo"]}">blue</tspan>), transfer-function engine '
                     f'(<tspan fill="{COLOURS["tf"]}">orange</tspan>), same inputs')
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(svg)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
