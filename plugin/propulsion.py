"""The installed engines of an aircraft and the choice of model for each: aerothermo (AT) or
transfer-function (TF), fixed or by frame budget (AIR4548B 3.5.2, 4.1.2, 4.2.1).

With a budget, the propulsion measures each model's cost on this host at start (a short calibration
flown at the initial condition, as the seed's benchmark programs do), gives the aerothermo model to
as many engines as fit with at least 50 % margin (first-of-a-kind models exceed estimates by up to
2x) and the TF model to the rest, and says so. While flying it watches the measured engine work per
frame: after sustained overruns it demotes one aerothermo engine to TF, and after sustained margin
promotes one back (hysteresis: promotion needs the promoted engine's extra cost to fit with 50 %
margin for 10 s; demotion needs 1 s of overruns).

Switching is bumpless: the new model starts from the old one's state (speeds, metal temperature,
fuel flow, the EEC's ratio units and measurements; below idle the two share one low-speed model and
its state), and the thrust and EGT it shows are blended from the old model's over 0.5 s.
"""

from __future__ import annotations

import time
from dataclasses import replace

from .cycle.fullrange import FULL, FullRangeEngine
from .engines import load_engine

MODEL_CODES = {"aerothermo": 0, "tf": 1}    # propulsion/engine[i]/model (docs/ICD.md)
MARGIN = 1.5                  # budget >= 1.5 x the measured cost (50 % margin)
DEMOTE_AFTER_S = 1.0          # sustained overruns before an engine is demoted
PROMOTE_AFTER_S = 10.0        # sustained margin before one is promoted back


def _switch_state(s, src, dst, inp):
    """dst's state continuing src's state s (both full-range engines of the same engine)."""
    if s.regime != FULL:         # below idle: the same speeds, flame, starter; dst's gas path
        o = s.last_out
        return s._replace(full=None, x=tuple(dst.low_x_from(s, inp)),
                          blend=(), blend_from=(o.thrust_lbf, o.egt_degR))
    o = s.last_out
    n1, n2 = src.ad.speeds(s.full)
    tm = src.ad.metal(s.full)
    carry = s._replace(n1_rpm=n1, n2_rpm=n2, tm_burner_degR=tm, wf_pph=o.wf_pph,
                       p3_psia=o.p3_psia, n1dot_rpm_s=o.n1dot_rpm_s, n2dot_rpm_s=o.n2dot_rpm_s)
    fs = dst.ad.full_state(dst, inp, carry)
    return s._replace(full=fs, blend=(), blend_from=(o.thrust_lbf, o.egt_degR))


class Propulsion:
    """Engines by position; `model`: aerothermo, tf or auto (by budget_ms per frame)."""

    def __init__(self, engine_types: list[str], model: str = "aerothermo",
                 budget_ms: float | None = None, report=print, slow_hook=None) -> None:
        if model not in ("aerothermo", "tf", "auto"):
            raise ValueError(f"model {model!r}")
        if model == "auto" and (budget_ms is None or not budget_ms > 0.0):
            raise ValueError("--model auto needs a positive --budget-ms")
        self.mode = model
        self.budget_s = None if budget_ms is None else budget_ms / 1000.0
        self.report = report
        self.slow_hook = slow_hook          # test hook: (sim time s) -> extra seconds per AT step
        names = sorted(set(engine_types))
        need = ("aerothermo", "tf") if model == "auto" else (model,)
        self.models = {(t, m): load_engine(t, model=m) for t in names for m in need}
        self.types = list(engine_types)
        n = len(engine_types)
        self.active = [model if model != "auto" else "aerothermo"] * n
        self.cost_s = {}
        self.over_s = self.under_s = 0.0
        self.events: list[tuple[float, str]] = []
        if model == "auto":
            for t in names:
                for m in need:
                    if not isinstance(self.models[(t, m)], FullRangeEngine):
                        raise ValueError(f"{t}/{m}: --model auto needs engines with low-speed data")

    def engine(self, i: int):
        return self.models[(self.types[i], self.active[i])]

    def code(self, i: int) -> int:
        return MODEL_CODES[self.active[i]]

    # ------------------------------------------------------------- start
    def calibrate(self, inputs: list, dt_s: float, steps: int = 240) -> None:
        """Cost of one step of each model on this host at the initial condition (median of
        three runs of `steps` steps of the first engine's inputs), then the assignment."""
        if self.mode != "auto":
            return
        for (t, m), eng in self.models.items():
            inp = inputs[self.types.index(t)]
            s0, _ = eng.initial_state(replace(inp, cutoff=False), running=True)
            runs = []
            for _ in range(3):
                s = s0
                t0 = time.perf_counter()
                for _ in range(steps):
                    s, _ = eng.step(s, inp, dt_s)
                runs.append((time.perf_counter() - t0) / steps)
            self.cost_s[(t, m)] = sorted(runs)[1]
        n = len(self.types)
        k = n
        while k > 0 and MARGIN * self._cost(k) > self.budget_s:
            k -= 1
        self.active = ["aerothermo" if i < k else "tf" for i in range(n)]
        at_us = 1e6 * max(self.cost_s[(t, "aerothermo")] for t in set(self.types))
        tf_us = 1e6 * max(self.cost_s[(t, "tf")] for t in set(self.types))
        self.report(f"propulsion: budget {1e3 * self.budget_s:.2f} ms per frame; measured "
                    f"{at_us:.0f} us per aerothermo engine step, {tf_us:.0f} us per TF step on "
                    f"this host: {k} aerothermo, {n - k} TF ("
                    + ", ".join(f"engine {i} {m}" for i, m in enumerate(self.active)) + ")")

    def _cost(self, k_at: int) -> float:
        """Estimated engine work per frame with the first k_at engines aerothermo."""
        return sum(self.cost_s[(t, "aerothermo" if i < k_at else "tf")]
                   for i, t in enumerate(self.types))

    # ------------------------------------------------------------- per frame
    def step(self, i: int, state, inp, dt_s: float, t_s: float):
        out = self.engine(i).step(state, inp, dt_s)
        if self.slow_hook is not None and self.active[i] == "aerothermo":
            extra = self.slow_hook(t_s)
            if extra > 0.0:                      # the test hook: a slower host
                t_end = time.perf_counter() + extra
                while time.perf_counter() < t_end:
                    pass
        return out

    def watch(self, t_s: float, frame_cost_s: float, dt_s: float, states: list, inputs: list):
        """After each frame: demote or promote one engine when the budget says so. Returns the
        states (switched engines' states converted)."""
        if self.mode != "auto":
            return states
        if frame_cost_s > self.budget_s:
            self.over_s += dt_s
            self.under_s = 0.0
        else:
            self.over_s = 0.0
            k = self.active.count("aerothermo")
            if k < len(self.active):
                cur = self._cost(k)
                nxt = self._cost(k + 1)
                # promotion only if the measured frame plus the extra the promotion adds fits
                # with margin
                if MARGIN * (frame_cost_s + (nxt - cur)) <= self.budget_s:
                    self.under_s += dt_s
                else:
                    self.under_s = 0.0
        if self.over_s >= DEMOTE_AFTER_S and "aerothermo" in self.active:
            i = len(self.active) - 1 - self.active[::-1].index("aerothermo")
            states[i] = self._switch(i, "tf", states[i], inputs[i], t_s, frame_cost_s)
            self.over_s = 0.0
        elif self.under_s >= PROMOTE_AFTER_S and "tf" in self.active:
            i = self.active.index("tf")
            states[i] = self._switch(i, "aerothermo", states[i], inputs[i], t_s, frame_cost_s)
            self.under_s = 0.0
        return states

    def _switch(self, i, to, state, inp, t_s, frame_cost_s):
        src = self.engine(i)
        dst = self.models[(self.types[i], to)]
        try:
            new = _switch_state(state, src, dst, inp)
        except (RuntimeError, ValueError, ZeroDivisionError, OverflowError) as exc:
            self.events.append((t_s, f"engine {i}: switch to {to} failed ({exc}); stays"))
            return state
        why = "sustained overrun" if to == "tf" else "margin regained"
        self.active[i] = to
        self.events.append((t_s, f"engine {i}: {'demoted' if to == 'tf' else 'promoted'} to "
                                 f"{to} ({why}: frame engine work {1e3 * frame_cost_s:.2f} ms, "
                                 f"budget {1e3 * self.budget_s:.2f} ms)"))
        return new

    def switch(self, i: int, to: str, state, inp):
        """Switch engine i to model `to` now (tests, instructor); returns the new state."""
        if (self.types[i], to) not in self.models:
            self.models[(self.types[i], to)] = load_engine(self.types[i], model=to)
        src, dst = self.engine(i), self.models[(self.types[i], to)]
        new = _switch_state(state, src, dst, inp)
        self.active[i] = to
        return new

