"""Whole-aircraft tests flown in JSBSim, each beside the stock JSBSim B747 flying the same runscript
with its own four table engines (a peer: shown beside ours, no pass or fail).

- 14 CFR Part 60 Appendix A 1.b.5, engine failure on take-off: scripts/b747p_engine_cut_v1.xml,
  engine 0 cut at 140 kt, right rudder 1.5 s later; heading, bank and sideslip after the cut.
- 1.e.1, stopping without reverse thrust: scripts/b747p_rejected_takeoff.xml, take-off thrust,
  at 120 kt throttles to idle and maximum brakes; stopping distance and time.
- 1.e.2, stopping with reverse thrust: scripts/b747p_rejected_takeoff_reverse.xml, the same abort
  with the four reversers to maximum reverse; beside the same aircraft without reverse (the
  stock B747's table engines have no reverser the runscript can command: no peer).

The peer flies the runscript rewritten by bridge.stock_b747_script: the same initial condition,
events and conditions, the engine commands in JSBSim's own properties. Its engine cut is checked,
not assumed: engine 0 must have stopped running, with no thrust, 1 s after the cut while the
other three keep take-off thrust. Both aircraft are sampled alike: the state at the start of each
frame, as the runscript's conditions see it.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from .. import paths
from ..app import Flight, FlightOptions
from ..bridge import Motion, event_trigger, fly_stock_b747, runscript_variant
from ..units import G_LBM_FT_PER_LBF_S2 as G0_FT_S2      # standard gravity, numerically gc
from ..units import KT_PER_FT_S
from . import Plot, QtgTest, Result, Series

ENGINE_CUT = "b747p_engine_cut_v1.xml"
CUT_EVENT = "V1: engine 0 fuel cut off"      # its event; the speed it fires at is read from it
CUT_WINDOW_S = (10.0, 6.0)                   # measured after the cut: full, quick
BEFORE_CUT_S = 2.0                           # plotted before the cut
REJECTED_TAKEOFF = "b747p_rejected_takeoff.xml"
ABORT_EVENT = "abort"
REJECTED_TAKEOFF_REVERSE = "b747p_rejected_takeoff_reverse.xml"
ABORT_REVERSE_EVENT = "abort: idle, maximum brakes, reversers deployed to maximum reverse"
ABORT_KT = (120.0, 60.0)                     # the abort speed: full, quick
STOPPED_KT = 0.5                             # ground speed below which the aircraft has stopped
STOP_LIMIT_S = 90.0                          # after the abort: no stop by then is an error
PLOT_EVERY = 6                               # frames per plotted point (120 Hz -> 20 Hz)
RUNNING_THRUST_LBF = 20000.0                 # the live engines keep at least this after the cut
PEER = "stock JSBSim B747"
P60 = "14 CFR Part 60 Appendix A"
PEER_SOURCE = ("peer: the jsbsim package's B747 with its four GE-CF6-80C2-B1F table engines "
               "(FGTurbine), flying the same runscript (plugin.bridge.stock_b747_script)")
PEER_TOLERANCE = "none: a peer, shown beside ours"


def _script(name: str) -> Path:
    """A runscript that comes with the product (plugin.paths.scripts_dir)."""
    path = paths.scripts_dir() / name
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found (the scenarios the report flies)")
    return path


class Run:
    """One aircraft through a runscript: per frame the motion, the four thrusts, and whether
    engine 0 is cut off (ours: its fuel lever as the engine sees it; the peer: not running)."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.motion: list[Motion] = []
        self.thrust: list[tuple[float, ...]] = []
        self.engine0_off: list[bool] = []

    def add(self, motion: Motion, thrust, off: bool) -> None:
        self.motion.append(motion)
        self.thrust.append(tuple(thrust))
        self.engine0_off.append(off)

    def first(self, pred, after: int = 0) -> int | None:
        return next((k for k in range(after, len(self.motion)) if pred(self.motion[k])), None)

    def at(self, t_s: float) -> int:
        """The first frame at or after t_s (the last one if none)."""
        return next((k for k, m in enumerate(self.motion) if m.t_s >= t_s - 1e-9),
                    len(self.motion) - 1)


def fly_ours(script: Path, model: str, ctx, stop) -> Run:
    """The runscript flown with the plug-in's engines until stop(motion) or its end."""
    flight = Flight.open(script, FlightOptions(
        model=model, report=lambda text: None,
        warn=lambda text: ctx.progress(f"warning: {text}")))
    run = Run(f"B747P, cf6-class {model}")
    try:
        while True:
            m = flight.motion()                 # the state this frame starts from
            run.add(m, (o.thrust_lbf for o in flight.prop.outs), flight.controls[0].cutoff)
            if stop(m) or not flight.frame():
                break
    finally:
        flight.close()
    return run


def fly_peer(script: Path, stop) -> Run:
    run = Run(PEER)
    for f in fly_stock_b747(script, stop=stop):
        run.add(f.motion, f.thrust_lbf, not f.running[0])
    return run


def _extreme(values: list[float]) -> float:
    """The value of largest magnitude, with its sign."""
    return max(values, key=abs) if values else float("nan")


def _turn(psi_deg: float, psi0_deg: float) -> float:
    """Heading change, -180..180 deg."""
    return (psi_deg - psi0_deg + 180.0) % 360.0 - 180.0


def _series(run: Run, k0: int, k1: int, x, y) -> Series:
    sel = range(k0, k1 + 1, PLOT_EVERY)
    return Series(run.name, [round(x(run.motion[k]), 3) for k in sel],
                  [round(y(run.motion[k]), 4) for k in sel])


# --------------------------------------------------------------- 1.b.5 engine failure on take-off
class _AfterFirst:
    """stop(motion): true window_s after the first motion where fuse(motion) held."""

    def __init__(self, fuse, window_s: float) -> None:
        self.fuse, self.window_s, self.t0 = fuse, window_s, None

    def __call__(self, m: Motion) -> bool:
        if self.t0 is None and self.fuse(m):
            self.t0 = m.t_s
        return self.t0 is not None and m.t_s >= self.t0 + self.window_s - 1e-9


def _cut_figures(run: Run, v1_kt: float, window_s: float) -> tuple[dict, int, int]:
    """Figures after the cut (the first frame at or above v1_kt: the event fires there), and the
    frames of the cut and of the window's end. Checks that engine 0 is out within 1 s and the
    others still at thrust."""
    k0 = run.first(lambda m: m.vc_kts >= v1_kt)
    if k0 is None:
        raise RuntimeError(f"{run.name}: never reached {v1_kt:g} kt")
    t0, psi0 = run.motion[k0].t_s, run.motion[k0].psi_deg
    k1 = run.at(t0 + window_s)
    k_1s = run.at(t0 + 1.0)
    if not run.engine0_off[k_1s] or any(f < RUNNING_THRUST_LBF for f in run.thrust[k_1s][1:]):
        raise RuntimeError(f"{run.name}: engine 0 not cut 1 s after {v1_kt:g} kt (or another "
                           f"engine out): thrusts {[round(f) for f in run.thrust[k_1s]]} lbf")
    win = run.motion[k0:k1 + 1]
    return {"heading_change_deg": round(_extreme([_turn(m.psi_deg, psi0) for m in win]), 2),
            "max_bank_deg": round(_extreme([m.phi_deg for m in win]), 2),
            "max_sideslip_deg": round(_extreme([m.beta_deg for m in win]), 2),
            "heading_change_at_end_deg": round(_turn(win[-1].psi_deg, psi0), 2),
            "cut_at_kcas": round(run.motion[k0].vc_kts, 1),
            "cut_at_s": round(t0, 3),
            "engine0_thrust_1s_after_lbf": round(run.thrust[k_1s][0]),
            "engine0_thrust_3s_after_lbf": round(run.thrust[run.at(t0 + 3.0)][0])}, k0, k1


def _cut_plots(runs: list[tuple[Run, int, int]]) -> list[Plot]:
    plots = [Plot("1.b.5: heading change after the engine cut", "time from the cut s",
                  "heading change deg"),
             Plot("1.b.5: bank angle", "time from the cut s", "bank (right wing down +) deg"),
             Plot("1.b.5: sideslip", "time from the cut s", "sideslip (wind from the right +) deg")]
    for run, k0, k1 in runs:
        t0, psi0 = run.motion[k0].t_s, run.motion[k0].psi_deg
        start = run.at(t0 - BEFORE_CUT_S)
        x = lambda m: m.t_s - t0
        plots[0].series.append(_series(run, start, k1, x, lambda m: _turn(m.psi_deg, psi0)))
        plots[1].series.append(_series(run, start, k1, x, lambda m: m.phi_deg))
        plots[2].series.append(_series(run, start, k1, x, lambda m: m.beta_deg))
    return plots


def run_engine_cut(ctx) -> list[Result]:
    script = _script(ENGINE_CUT)
    v1 = event_trigger(script, CUT_EVENT)
    window = CUT_WINDOW_S[ctx.quick]
    ctx.progress(f"{PEER}: engine 0 cut at {v1:g} kt")
    peer = fly_peer(script, _AfterFirst(lambda m: m.vc_kts >= v1, window))
    ref, pk0, pk1 = _cut_figures(peer, v1, window)
    out = []
    for model in ctx.models:
        ctx.progress(f"B747P {model}: engine 0 cut at {v1:g} kt")
        ours = fly_ours(script, model, ctx, _AfterFirst(lambda m: m.vc_kts >= v1, window))
        meas, k0, k1 = _cut_figures(ours, v1, window)
        out.append(Result(
            f"part60-1b5-engine-failure-takeoff-{model}",
            "Part 60 1.b.5 engine failure on take-off",
            f"{ENGINE_CUT}: reset00 (sea level, heading 150), four engines at take-off thrust, "
            f"brakes off; engine 0 (left outboard) fuel cut off and its throttle closed at "
            f"{v1:g} KCAS, right rudder -0.8 ramped over 1 s from 1.5 s after; figures over the "
            f"{window:g} s after the cut (extremes with their sign; heading change from the cut). "
            f"The peer's engine 0 is cut with propulsion/active_engine = 0, "
            f"propulsion/cutoff_cmd = 1 (FGTurbine has no per-engine cutoff property) and checked "
            f"stopped 1 s later",
            meas, ref, PEER_TOLERANCE, f"{P60} 1.b.5; {PEER_SOURCE}", "peer", None,
            _cut_plots([(ours, k0, k1), (peer, pk0, pk1)]), model))
    return out


# --------------------------------------------------------------- 1.e.1 stopping, no reverse
def _stop_figures(run: Run) -> tuple[dict, int, int]:
    """From brake application (the first frame with the brakes commanded) to the stop."""
    ka = run.first(lambda m: m.brake_norm >= 0.5)
    if ka is None:
        raise RuntimeError(f"{run.name}: the brakes were never applied")
    a = run.motion[ka]
    ks = run.first(lambda m: m.vg_kts < STOPPED_KT, after=ka)
    if ks is None:
        raise RuntimeError(f"{run.name}: not stopped {STOP_LIMIT_S:g} s after brake application "
                           f"(ground speed {run.motion[-1].vg_kts:.1f} kt)")
    s = run.motion[ks]
    dist, time = s.distance_ft - a.distance_ft, s.t_s - a.t_s
    return {"stopping_distance_ft": round(dist),
            "stopping_time_s": round(time, 2),
            "mean_deceleration_g": round(a.vg_kts / KT_PER_FT_S / time / G0_FT_S2, 3),
            "brakes_at_kcas": round(a.vc_kts, 1),
            "brakes_at_ground_speed_kt": round(a.vg_kts, 1),
            "brakes_at_s": round(a.t_s, 3),
            "accelerate_stop_distance_ft": round(s.distance_ft),
            "thrust_at_stop_lbf": round(sum(run.thrust[ks]))}, ka, ks


def _stop_plots(runs: list[tuple[Run, int, int]], test: str = "1.e.1") -> list[Plot]:
    vd = Plot(f"{test}: ground speed along the runway (take-off run, abort, stop)",
              "distance from brake release ft", "ground speed kt")
    vt = Plot(f"{test}: ground speed after brake application", "time from brake application s",
              "ground speed kt")
    for run, ka, ks in runs:
        t0 = run.motion[ka].t_s
        end = min(len(run.motion) - 1, run.at(run.motion[ks].t_s + 2.0))
        vd.series.append(_series(run, 0, end, lambda m: m.distance_ft, lambda m: m.vg_kts))
        vt.series.append(_series(run, ka, end, lambda m: m.t_s - t0, lambda m: m.vg_kts))
    return [vd, vt]


def _stopped(m: Motion) -> bool:
    return m.brake_norm >= 0.5 and m.vg_kts < STOPPED_KT


class _StopAfterStop:
    """stop(motion): 2 s after the aircraft stopped with the brakes on (for the plots), or
    STOP_LIMIT_S after the brakes."""

    def __init__(self) -> None:
        self.t_brakes = self.t_stop = None

    def __call__(self, m: Motion) -> bool:
        if self.t_brakes is None and m.brake_norm >= 0.5:
            self.t_brakes = m.t_s
        if self.t_stop is None and _stopped(m):
            self.t_stop = m.t_s
        return (self.t_stop is not None and m.t_s >= self.t_stop + 2.0) or \
            (self.t_brakes is not None and m.t_s >= self.t_brakes + STOP_LIMIT_S)


def run_stopping(ctx) -> list[Result]:
    abort = ABORT_KT[ctx.quick]
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        script = runscript_variant(_script(REJECTED_TAKEOFF), Path(tmp) / REJECTED_TAKEOFF,
                                   triggers={ABORT_EVENT: abort})
        ctx.progress(f"{PEER}: rejected take-off at {abort:g} kt")
        peer = fly_peer(script, _StopAfterStop())
        ref, pa, ps = _stop_figures(peer)
        for model in ctx.models:
            ctx.progress(f"B747P {model}: rejected take-off at {abort:g} kt")
            ours = fly_ours(script, model, ctx, _StopAfterStop())
            meas, ka, ks = _stop_figures(ours)
            out.append(Result(
                f"part60-1e1-stopping-no-reverse-{model}",
                "Part 60 1.e.1 stopping, wheel brakes, no reverse thrust",
                f"{REJECTED_TAKEOFF}: reset00 (sea level, dry runway, no wind), four engines at "
                f"take-off thrust from brake release; at {abort:g} KCAS all throttles to idle and "
                f"maximum brakes (fcs/left- and right-brake-cmd-norm = 1) together, no spoilers, "
                f"no reverse; distance and time from brake application to a stop (ground speed "
                f"below {STOPPED_KT:g} kt). 1.e.2 (stopping with reverse thrust): "
                f"part60-1e2-stopping-reverse",
                meas, ref, PEER_TOLERANCE, f"{P60} 1.e.1; {PEER_SOURCE}", "peer", None,
                _stop_plots([(ours, ka, ks), (peer, pa, ps)]), model))
    return out


def run_stopping_reverse(ctx) -> list[Result]:
    """1.e.2: the rejected take-off with maximum reverse, beside the same aircraft without."""
    abort = ABORT_KT[ctx.quick]
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        plain = runscript_variant(_script(REJECTED_TAKEOFF), Path(tmp) / REJECTED_TAKEOFF,
                                  triggers={ABORT_EVENT: abort})
        rev = runscript_variant(_script(REJECTED_TAKEOFF_REVERSE),
                                Path(tmp) / REJECTED_TAKEOFF_REVERSE,
                                triggers={ABORT_REVERSE_EVENT: abort})
        for model in ctx.models:
            ctx.progress(f"B747P {model}: rejected take-off at {abort:g} kt, without and with "
                         "reverse")
            without = fly_ours(plain, model, ctx, _StopAfterStop())
            without.name += ", no reverse"
            ref, pa, ps = _stop_figures(without)
            ours = fly_ours(rev, model, ctx, _StopAfterStop())
            ours.name += ", maximum reverse"
            meas, ka, ks = _stop_figures(ours)
            shorter = 100.0 * (1.0 - meas["stopping_distance_ft"] / ref["stopping_distance_ft"])
            meas["shorter_than_without_pct"] = round(shorter, 1)
            ref["shorter_than_without_pct"] = 0.0
            plots = _stop_plots([(ours, ka, ks), (without, pa, ps)], "1.e.2")
            out.append(Result(
                f"part60-1e2-stopping-reverse-{model}",
                "Part 60 1.e.2 stopping, reverse thrust",
                f"{REJECTED_TAKEOFF_REVERSE}: as 1.e.1 (reset00, take-off thrust, at {abort:g} "
                f"KCAS throttles to idle and maximum brakes) with the four reversers commanded to "
                f"maximum reverse at the same moment (reverse power once the sleeves are 90 % "
                f"deployed, reverse idle at 60 kt, stowed at 20 kt); beside the same aircraft and "
                f"abort without reverse ({REJECTED_TAKEOFF})",
                meas, ref, "none: the same aircraft without reverse, shown beside it (no public "
                "747-400 stopping figure with reverse was found)",
                f"{P60} 1.e.2; reference: the plug-in's own B747P without reverse", "none", None,
                plots, model))
    return out


TESTS = [
    QtgTest("part60-1b5-engine-failure-takeoff", "Part 60 1.b.5 engine failure on take-off "
            "(heading, bank, sideslip; the stock JSBSim B747 beside it)", run_engine_cut),
    QtgTest("part60-1e1-stopping-no-reverse", "Part 60 1.e.1 stopping without reverse thrust "
            "(the stock JSBSim B747 beside it)", run_stopping),
    QtgTest("part60-1e2-stopping-reverse", "Part 60 1.e.2 stopping with reverse thrust (the same "
            "aircraft without reverse beside it)", run_stopping_reverse),
]
