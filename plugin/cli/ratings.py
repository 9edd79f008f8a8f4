"""`python -m plugin ratings ENGINE`: a FADEC turbofan's thrust ratings and what its thrust lever
asks at a flight condition: each rating's N1 (the manufacturer's %N1 and the model's), the lever
positions of its schedule, and the steady engine there (N1, N2, EGT, thrust, fuel flow), with
its idles (ground, flight, approach)."""

from __future__ import annotations

import math

from ..atmosphere import flight_condition, pressure_altitude_ft
from ..control.ratings import RATINGS
from ..engines import load_engine
from ..interfaces import engine_inputs
from ..units import T_SL_DEGR, degR_to_degC
from .common import UsageError, guarded


def add_parser(sub) -> None:
    ap = sub.add_parser("ratings", help="thrust ratings and the lever of a FADEC turbofan",
                        description=__doc__)
    ap.add_argument("engine", metavar="ENGINE", help="engine name or folder (a turbofan with "
                    "ratings.toml)")
    ap.add_argument("--alt-ft", type=float, default=0.0)
    ap.add_argument("--mach", type=float, default=0.0)
    ap.add_argument("--disa-degR", type=float, default=0.0, dest="disa_degR",
                    help="ISA deviation, degR (ISA+40 C is 72)")
    ap.add_argument("--no-steady", action="store_true",
                    help="the schedules only, without solving the engine's steady states")
    ap.set_defaults(func=guarded(run))


def run(args) -> int:
    eng = load_engine(args.engine)
    at = eng.running_model
    c = getattr(at.p, "control", None)
    r = getattr(c, "ratings", None)
    if r is None:
        raise UsageError(f"{args.engine}: no thrust ratings (a turbofan with ratings.toml has "
                         "them)")
    try:
        fc = flight_condition(args.alt_ft, args.mach, args.disa_degR, at.p.inlet_recovery)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    alt = pressure_altitude_ft(fc.pamb_psia)
    rt = math.sqrt(fc.t2_degR / T_SL_DEGR)
    print(f"{at.p.name}: {args.alt_ft:g} ft, M{args.mach:g}, ISA{args.disa_degR:+g} degR "
          f"(TAT {degR_to_degC(fc.t2_degR):.1f} C)")
    print("rating        N1 %   (FCOM %N1)   N1c %")
    for name in RATINGS:
        n1c = r.n1c_pct(name, fc.t2_degR, alt)
        print(f"  {name:<10} {n1c * rt:6.1f}   ({n1c * rt / r.n1_scale:6.1f})    {n1c:6.1f}")

    def inputs(lever, **kw):
        return engine_inputs(lever, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach,
                             **kw)
    print("lever   asks N1 %" + ("" if args.no_steady else
                                 "   N1 %    N2 %   EGT C   thrust lbf   fuel pph"))
    names = {0.0: "idle", r.lever_climb: "climb", r.lever_continuous: "continuous",
             r.lever_takeoff: "take-off / go-around", 1.0: "forward stop"}
    for lever, n1c in c.ratings.lever_points(c.n1c_idle_pct, fc.t2_degR, alt):
        line = f"  {lever:4.2f}  {n1c * rt:8.1f}"
        if not args.no_steady:
            try:
                _, o = at.initial_state(inputs(lever, on_ground=args.mach == 0.0))
            except (RuntimeError, ValueError) as exc:
                raise UsageError(f"no steady state at lever {lever:g}: {exc}") from None
            line += (f"  {o.n1_pct:7.1f} {o.n2_pct:7.1f} {degR_to_degC(o.t45_degR):7.0f} "
                     f"{o.thrust_lbf:12.0f} {o.wf_pph:10.0f}")
        print(line + f"   {names.get(lever, '')}")
    print("idle        N2 %")
    for name, kw in (("ground", dict(on_ground=True)), ("flight", dict(on_ground=False)),
                     ("approach", dict(on_ground=False, approach=True))):
        print(f"  {name:<9} {c.idle_n2_pct(inputs(0.0, **kw)):6.1f}")
    return 0
