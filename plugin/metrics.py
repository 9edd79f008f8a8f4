"""Response metrics of a flight, computed from the engines' outputs frame by frame.

14 CFR Part 60 Appendix A (1.f.1, 1.f.2): after a throttle slam (a change of 0.3 or more within one
frame), Ti and Tt, the times from the lever movement to 10 % and to 90 % of the change of thrust
and of N1, the change taken up to the next slam, the end of the run or RESPONSE_WINDOW_S after the
slam, whichever comes first (an engine has long settled by then; the window keeps a flight of
hours from keeping every frame).
"""

from __future__ import annotations

from .interfaces import Sink

SLAM_THROTTLE = 0.3
RESPONSE_WINDOW_S = 60.0


def response_times(t0: float, pts: list[tuple], k: int, *,
                   interpolate: bool = False) -> tuple[float, float] | None:
    """(Ti, Tt) of series k of pts [(t, y0, y1, ...)] after a lever movement at t0, against
    the change from the first to the last point; None when nothing changed. The first sample
    at or past 10 % and 90 % of the change, or with interpolate the time between samples where
    the trace crosses it (a deceleration reaches 10 % in a fraction of a second: a frame is
    several per cent of that)."""
    y0, y1 = pts[0][k], pts[-1][k]
    if abs(y1 - y0) < 1e-9:
        return None
    frac = [(p[0], (p[k] - y0) / (y1 - y0)) for p in pts]

    def crossing(level: float) -> float:
        for i, (t, f) in enumerate(frac):
            if f >= level:
                if not interpolate or i == 0:
                    return t - t0
                ta, fa = frac[i - 1]
                return ta + (t - ta) * (level - fa) / (f - fa) - t0
        raise ValueError(f"the trace never reaches {level:.0%} of its change")
    return crossing(0.1), crossing(0.9)


class SlamLog(Sink):
    """Throttle slams of every engine and the response after each (a flight sink)."""

    def __init__(self, n: int) -> None:
        self.prev = [None] * n
        self.runs: list[list] = [[] for _ in range(n)]   # per engine: [t0, up, [(t, F, N1)...]]

    def record(self, i: int, t: float, thr: float, thrust: float, n1: float) -> None:
        if self.prev[i] is not None and abs(thr - self.prev[i][0]) >= SLAM_THROTTLE:
            self.runs[i].append([t, thr > self.prev[i][0], [(t, self.prev[i][1],
                                                            self.prev[i][2])]])
        self.prev[i] = (thr, thrust, n1)
        if self.runs[i] and t - self.runs[i][-1][0] <= RESPONSE_WINDOW_S:
            self.runs[i][-1][2].append((t, thrust, n1))

    def frame(self, flight) -> None:
        t = flight.t_s
        for i, (c, o) in enumerate(zip(flight.controls, flight.prop.outs)):
            self.record(i, t, c.throttle_norm, o.thrust_lbf, o.n1_pct)

    def report(self) -> list[str]:
        lines = []
        for i, runs in enumerate(self.runs):
            for t0, up, pts in runs:
                words = []
                for k, name in ((1, "thrust"), (2, "N1")):
                    r = response_times(t0, pts, k)
                    if r is not None:
                        words.append(f"{name} Ti {r[0]:.2f} s Tt {r[1]:.2f} s")
                lines.append(f"  engine {i} {'acceleration' if up else 'deceleration'} at "
                             f"{t0:.2f} s: " + ", ".join(words))
        return lines


def lag_time_constant_s(t: list[float], truth: list[float], shown: list[float]) -> float:
    """The time constant of a sensor from a transient it followed: the area between the truth
    and what the sensor shows, over the truth's change (exact for a first-order lag settled at
    both ends, whatever the truth's path)."""
    area = sum((truth[k] - shown[k]) * (t[k] - t[k - 1]) for k in range(1, len(t)))
    return area / (truth[-1] - truth[0])
