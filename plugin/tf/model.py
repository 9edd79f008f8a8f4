"""Transfer-function (TF) engine model, AIR4548B 4.5, generated from the aerothermo turbofan.

Steady-state baselines: corrected outputs against corrected fuel flow on a grid of flight conditions
(ENGINE/tf.toml, written by plugin/tf/generate.py). Transients: N2 and N1 lag (AIR4548B Eq. 9/10
lags, discretised by Eq. 19 so that the response does not depend on the update rate; N2's time
constant scheduled on corrected N2, the match parameter, N1's on corrected N1) targets made of
their speed plus time constant times the rate the aerothermo engine gives at that point: from the
fuel's departure from the steady fuel at this N2, the fan's departure from its steady speed here
and the metal's from its steady temperature (large-signal tables from held balances; for small
departures exactly the lag to the baseline). Thrust (on N1), EGT and P3 (on N2) follow their
baselines plus the same three direct responses: Eq. 9's lead in state form,
Y = Y_ss(N) + D (Wf - Wf_ss(N)). The burner metal lags its baseline with the heat-soak time
constant. The same EEC as the aerothermo engine sits in front (plugin/control/fadec.py). Below idle
the full-range wrapper runs the sub-idle tables
(plugin/tf/subidle_tables.py, plugin/tf/fullrange.py).
The model ignores Health (its tables are those of the new engine); its EEC reads Sensed.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass, make_dataclass
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..config import ConfigError, open_section
from ..interfaces import Capabilities, EngineInputs, engine_inputs
from ..units import G_LBM_FT_PER_LBF_S2, P_SL_PSIA, T_SL_DEGR
from .schema import BLEED_REF_FRAC, FIELDS, FUEL_RATIOS, N1_OFFSETS, OFFTAKE_REF_HP, data_hash


# One flight condition's baselines: arrays over its steady points (plugin/tf/generate.py FIELDS)
Curve = make_dataclass("Curve", [(f, tuple) for f in FIELDS], frozen=True, slots=True)
Curve.__doc__ = "One flight condition's baselines (arrays over its steady points)."

# The quantities scheduled on N2, in the order _on_n2 returns them. Each large-signal response
# is a group of values over its knots with the zero of its steady point inserted ("zero"), so that
# one piecewise-linear lookup (_pwl) reads it in place.
_RESPONSES = ("n2dot", "n1dot", "dfg", "degt", "dp3")
Q_KNOTS = tuple(sorted(FUEL_RATIOS + (1.0,)))        # fuel over the steady fuel at this N2
D_KNOTS = tuple(sorted(N1_OFFSETS + (0.0,)))         # fan speed off its steady value, fraction


def _group(prefix: str, n: int, zero_at: int) -> tuple:
    names = [f"{prefix}{i}" for i in range(n)]
    return tuple(names[:zero_at]) + ("zero",) + tuple(names[zero_at:])


ON_N2 = ("tau_n1", "tau_n2", "n1c", "wfc", "egt", "p3", "tm", "n2dot_tm", "n1dot_tm", "egt_tm",
         "dfg_tm", "dp3_tm", "bleed_wfc", "bleed_n1c", "bleed_egt", "bleed_p3", "bleed_fg",
         "offtake_wfc", "offtake_n1c", "offtake_egt", "offtake_p3", "offtake_fg") \
    + sum((_group(f"{y}_q", len(FUEL_RATIOS), Q_KNOTS.index(1.0)) for y in _RESPONSES), ()) \
    + sum((_group(f"{y}_d", len(N1_OFFSETS), D_KNOTS.index(0.0)) for y in _RESPONSES), ()) \
    + ("fg_offset",)          # filled in at run time: the subsystems' gross-thrust offset
I_FG_OFF = len(ON_N2) - 1
_ZERO_COLUMNS = ("zero", "fg_offset")
(I_TAU_N1, I_TAU_N2, I_N1C, I_WFC, I_EGT, I_P3, I_TM, I_N2DOT_TM, I_N1DOT_TM, I_EGT_TM,
 I_DFG_TM, I_DP3_TM, I_B_WFC, I_B_N1C, I_B_EGT, I_B_P3, I_B_FG, I_O_WFC, I_O_N1C, I_O_EGT, I_O_P3,
 I_O_FG) = range(22)
# where each response group starts
Q = {y: ON_N2.index(f"{y}_q0") for y in _RESPONSES}
D = {y: ON_N2.index(f"{y}_d0") for y in _RESPONSES}
Q_N2DOT, Q_N1DOT, Q_DFG, Q_DEGT, Q_DP3 = (Q[y] for y in _RESPONSES)
D_N2DOT, D_N1DOT, D_DFG, D_DEGT, D_DP3 = (D[y] for y in _RESPONSES)

ON_N1 = ("fg_core", "fg_bypass", "w2c", "core_frac", "tau_n1")


def _pwl(x: float, xs: tuple, ys, at: int) -> float:
    """Piecewise-linear in x over knots xs of the values ys[at:at + len(xs)], the end pieces
    continued."""
    n = len(xs) - 2
    i = bisect_right(xs, x) - 1
    i = 0 if i < 0 else n if i > n else i
    x0 = xs[i]
    j = at + i
    y0 = ys[j]
    return y0 + (x - x0) / (xs[i + 1] - x0) * (ys[j + 1] - y0)


def _knot(x: float, xs: tuple):
    """Segment of the knots xs that x lies on (the end ones beyond them) and its fraction."""
    n = len(xs) - 2
    i = bisect_right(xs, x) - 1
    i = 0 if i < 0 else n if i > n else i
    x0 = xs[i]
    return i, (x - x0) / (xs[i + 1] - x0)


EXTEND_FRAC = 0.1      # how far beyond its ends a curve extends linearly, as part of its span


def _seg(xs, x):
    """Segment index and fraction of x in the increasing xs. Beyond the ends the end segments
    extend linearly, by at most EXTEND_FRAC of the curve's span (then the value holds):
    flight conditions between grid nodes put idle (each node's first point) and maximum a little
    outside some nodes' curves. (Not by a number of segments: a limiter can leave a short last
    one.)"""
    i = bisect_right(xs, x) - 1
    n = len(xs) - 2
    if i < 0:
        x = max(x, xs[0] - EXTEND_FRAC * (xs[-1] - xs[0]))
        i = 0
    elif i > n:
        x = min(x, xs[-1] + EXTEND_FRAC * (xs[-1] - xs[0]))
        i = n
    return i, (x - xs[i]) / (xs[i + 1] - xs[i])


def _at(ys, i, f):
    return ys[i] + f * (ys[i + 1] - ys[i])


@dataclass(frozen=True, slots=True)
class TFParams:
    name: str
    native_dt_s: float
    inlet_recovery: float
    alt_ft: tuple
    mach: tuple
    nodes: tuple            # Curve per (alt, Mach), alt-major
    table_n2: object        # numpy [node, point, ON_N2 value] (_pad): one gather reads the rows
                            # of all four nodes around a flight condition
    table_n2_flat: object   # the same as [node x point, value]
    table_n2_points: int
    table_n1_flat: object   # the ON_N1 values as [node x point, value]
    table_n1_points: int
    knots_n2: tuple         # per node, its corrected-N2 points (the nodes' n2c, n1c)
    knots_n1: tuple
    rows_n1: tuple          # and the ON_N1 values
    control: object         # the aerothermo engine's EEC
    n1_design_rpm: float
    n2_design_rpm: float
    lever_default: float
    input_ranges: tuple
    bleed_max_frac: float
    offtake_max_hp: float
    soak_tau_s: float       # heat-soak time constant of the burner metal at idle
    provenance: tuple


class TFState(NamedTuple):
    n1c: float              # corrected speeds, % (the lag states)
    n2c: float
    x1: float               # the lags' last inputs (Eq. 19 interpolates the input over a step)
    x2: float
    tmc: float              # burner metal temperature / theta2
    xtm: float
    wf_pph: float
    ctrl_ru: float
    n1dot_rpm_s: float
    n2dot_rpm_s: float
    p3_psia: float
    egt_degR: float
    ctrl_elapsed_s: float
    last_out: object = None
    b_n2: tuple = ()        # the schedules at this state's speeds (on N2, on N1), as evaluated
    b_n1: tuple = ()        # when it was made: the next step starts from them
    ctrl_trim: float = 0.0  # the EEC's N2 demand trim (plugin/control/fadec.py)


class TFOutputs(NamedTuple):
    lever: float
    phase: str
    n1_rpm: float
    n2_rpm: float
    n1_pct: float
    n2_pct: float
    n1dot_rpm_s: float
    n2dot_rpm_s: float
    wf_pph: float
    p3_psia: float
    t45_degR: float
    thrust_core_lbf: float
    thrust_bypass_lbf: float
    thrust_lbf: float
    tm_burner_degR: float
    off_map: bool
    starter_engaged: bool = False
    lit: bool = True
    opr: float = math.nan           # P3 / P2
    w_bypass_lbm_s: float = 0.0     # the fan stream's flow (what a thrust reverser turns)
    w_core_lbm_s: float = 0.0       # the core's inlet flow (customer bleed is a fraction of it)

    @property
    def egt_degR(self) -> float:
        return self.t45_degR

    @property
    def fuel_flow_pph(self) -> float:
        return self.wf_pph


def lag19(y_prev: float, x: float, x_prev: float, tau: float, dt: float) -> float:
    """First-order lag over one step with the input varying linearly across it (AIR4548B Eq. 19):
    exact for a ramp, so consistent across update rates."""
    e = math.exp(-dt / tau)
    c = tau / dt * (1.0 - e)
    return y_prev * e + x * (1.0 - c) + x_prev * (c - e)


class TFEngine:
    kind = "turbofan-tf"
    spools = 2
    capabilities = Capabilities(offtake=True)
    extra_columns = ("n1_rpm", "n2_rpm", "n1dot_rpm_s", "n2dot_rpm_s", "p3_psia", "opr", "t45_degR",
                     "thrust_core_lbf", "thrust_bypass_lbf", "tm_burner_degR", "off_map")
    lever_range = (0.0, 1.0)

    def __init__(self, params: TFParams, at) -> None:
        self.p = params
        self.at = at                      # the aerothermo engine it was generated from
        self._w_key, self._w = None, None
        self._segments = {}               # (node, point) -> (row, row difference), numpy
        self._soak_dt, self._soak = None, ()

    lever_default = property(lambda self: self.p.lever_default)

    @property
    def running_model(self) -> "TFEngine":
        return self

    def lever_from_throttle(self, t):
        return t

    def throttle_from_lever(self, lever):
        return lever

    def clamp_inputs(self, inp: EngineInputs):
        return self.at.clamp_inputs(inp)

    # ------------------------------------------------------------- flight condition
    def _weights(self, inp: EngineInputs):
        """The grid nodes around this flight condition with a nonzero bilinear weight:
        ((node, weight), ...), and the node that carries all the weight or None. The last flight
        condition's are kept."""
        key = inp.flight
        if key == self._w_key:
            return self._w
        w = self._weights_at(key)
        self._w_key, self._w = key, w
        return w

    def _weights_at(self, fl):
        p = self.p
        pr = fl.p2_psia / p.inlet_recovery / fl.pamb_psia
        mach = math.sqrt(max(5.0 * (pr ** (2.0 / 7.0) - 1.0), 0.0)) if pr > 1.0 else 0.0
        r = fl.pamb_psia / P_SL_PSIA
        alt = (1.0 - r ** 0.190263) / 6.87559e-6 if r > 0.2234 else \
            36089.24 + math.log(0.2234 / r) / 4.80634e-5
        ia, fa = _seg(p.alt_ft, alt)
        fa = 0.0 if fa < 0.0 else 1.0 if fa > 1.0 else fa
        im, fm = _seg(p.mach, mach)
        fm = 0.0 if fm < 0.0 else 1.0 if fm > 1.0 else fm
        nm = len(p.mach)
        k = ia * nm + im
        pairs = ((k, (1 - fa) * (1 - fm)), (k + 1, (1 - fa) * fm), (k + nm, fa * (1 - fm)),
                 (k + nm + 1, fa * fm))
        ones = [k for k, wt in pairs if wt == 1.0]     # on a grid node: its schedules alone
        return tuple(q for q in pairs if q[1] != 0.0), (ones[0] if ones else None)

    def _on_n2(self, w, n2c, kb: float = 0.0, ko: float = 0.0):
        """Everything scheduled on corrected N2 (ON_N2 order): time constants, steady N1, fuel,
        EGT, P3, metal temperature and the large-signal response groups: each node's rows around
        n2c, interpolated and blended over the flight condition's nodes in one numpy product.
        With customer bleed (kb of BLEED_REF_FRAC) or offtake (ko of OFFTAKE_REF_HP), the steady
        N1, fuel, EGT and P3 carry their offsets (AIR4548B 4.5.1.3) and I_FG_OFF the gross
        thrust's."""
        pairs, k1 = w
        t = self.p.table_n2
        if k1 is not None:                  # on a grid node: its segment's start and slope
            i, f = _seg(self.p.knots_n2[k1], n2c)
            seg = self._segments.get((k1, i))
            if seg is None:
                seg = self._segments[(k1, i)] = (t[k1, i], t[k1, i + 1] - t[k1, i])
            b = (seg[0] + f * seg[1]).tolist()
        else:
            b = self._blended(pairs, self.p.knots_n2, n2c, self.p.table_n2_flat,
                              self.p.table_n2_points)
        if kb or ko:
            b[I_N1C] += kb * b[I_B_N1C] + ko * b[I_O_N1C]
            b[I_WFC] += kb * b[I_B_WFC] + ko * b[I_O_WFC]
            b[I_EGT] += kb * b[I_B_EGT] + ko * b[I_O_EGT]
            b[I_P3] += kb * b[I_B_P3] + ko * b[I_O_P3]
            b[I_FG_OFF] = kb * b[I_B_FG] + ko * b[I_O_FG]
        return b

    def _on_n1(self, w, n1c):
        """Scheduled on corrected N1 (ON_N1 order): gross thrusts, airflow, its core share, the
        fan's time constant: on a grid node from its rows, else blended as _on_n2 does."""
        pairs, k1 = w
        if k1 is not None:
            i, f = _seg(self.p.knots_n1[k1], n1c)
            r0, r1 = self.p.rows_n1[k1][i], self.p.rows_n1[k1][i + 1]
            return [a + f * (b - a) for a, b in zip(r0, r1)]
        return self._blended(pairs, self.p.knots_n1, n1c, self.p.table_n1_flat,
                             self.p.table_n1_points)

    @staticmethod
    def _blended(pairs, knots, x, flat, n_points):
        """Each weighted node's row pair around x on its own knots, interpolated and summed in
        one numpy product (flat: [node x point, value], n_points per node)."""
        rows, cs = [], []
        for k, wt in pairs:
            i, f = _seg(knots[k], x)
            rows += (k * n_points + i, k * n_points + i + 1)
            cs += (wt * (1.0 - f), wt * f)
        return (np.array(cs) @ flat[rows]).tolist()

    def _n2_at_fuel(self, w, wfc):
        n2 = 0.0
        for k, wt in w[0]:
            c = self.p.nodes[k]
            i, f = _seg(c.wfc, wfc)
            n2 += wt * _at(c.n2c, i, f)
        return n2

    # ------------------------------------------------------------- interface
    def initial_state(self, inp: EngineInputs, *, running: bool = True, **kw):
        """Steady state solved directly on the baselines: the fuel flow at which the EEC's
        governing loop is nulled (the loop its min/max selection admits there), by bisection."""
        if not running:
            raise ValueError(f"{self.p.name}: a TF engine at rest runs in its full-range wrapper")
        c = self.p.control
        n1d, n2d = self.p.n1_design_rpm, self.p.n2_design_rpm
        last = None
        for loop in c.steady_loops():
            lo, hi = c.wf_min_pph, c.wf_max_pph
            e_lo = c.steady_error(loop, inp, self.state_at(inp, lo)[1], n1d, n2d)
            e_hi = c.steady_error(loop, inp, self.state_at(inp, hi)[1], n1d, n2d)
            if e_lo * e_hi > 0.0:
                continue                        # this loop cannot be nulled here
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                e = c.steady_error(loop, inp, self.state_at(inp, mid)[1], n1d, n2d)
                if (e > 0.0) == (e_lo > 0.0):
                    lo, e_lo = mid, e
                else:
                    hi = mid
            s, out = self.state_at(inp, 0.5 * (lo + hi))
            s = s._replace(ctrl_trim=c.steady_trim(loop, inp, out, n1d, n2d))
            last = (s, out)
            if c.steady_admissible(loop, inp, out, n1d, n2d):
                return s, out
        if last is None:
            raise RuntimeError(f"{self.p.name}: no steady state at {inp.describe()}")
        return last

    def state_at(self, inp: EngineInputs, wf_pph: float, n1c=None, n2c=None, tmc=None):
        """The TF state at fuel flow wf_pph, steady (speeds None) or with the given corrected
        speeds and metal temperature (initialising from another model's state)."""
        fl, ld = inp.flight, inp.loads
        th = fl.t2_degR / T_SL_DEGR
        de = fl.p2_psia / P_SL_PSIA
        w = self._weights(inp)
        wfc = wf_pph / (de * math.sqrt(th))
        kb, ko = ld.bleed_frac / BLEED_REF_FRAC, ld.offtake_hp / OFFTAKE_REF_HP
        x2 = self._n2_at_fuel(w, wfc)
        for _ in range(4 if kb or ko else 0):   # the steady N2 with the subsystems' fuel offset
            b = self._on_n2(w, x2)
            x2 = self._n2_at_fuel(w, wfc - kb * b[I_B_WFC] - ko * b[I_O_WFC])
        n2c = x2 if n2c is None else n2c
        b2 = self._on_n2(w, n2c, kb, ko)
        x1 = b2[I_N1C]
        n1c = x1 if n1c is None else n1c
        tmc = b2[I_TM] if tmc is None else tmc
        b1 = self._on_n1(w, n1c)
        out = self._out(inp, th, de, wfc, wf_pph, n1c, n2c, 0.0, 0.0, tmc, b2, b1)
        s = TFState(n1c, n2c, x1, x2, tmc, b2[I_TM], wf_pph, wf_pph / out.p3_psia, 0.0, 0.0,
                    out.p3_psia, out.t45_degR, 0.0, out, b2, b1)
        return s, out

    def step(self, s: TFState, inp: EngineInputs, dt_s: float):
        """One step; a step longer than the EEC's frame is split into equal substeps, as the
        aerothermo engine does, so that the control acts on its own frame at any host rate."""
        per = self.p.control.sample_period_s
        if dt_s > per * (1.0 + 1e-9):
            n = math.ceil(dt_s / per - 1e-9)
            for _ in range(n):
                s, out = self._step(s, inp, dt_s / n)
            return s, out
        return self._step(s, inp, dt_s)

    def _step(self, s: TFState, inp: EngineInputs, dt_s: float):
        p = self.p
        c = p.control
        elapsed = s.ctrl_elapsed_s + dt_s
        wf, ru, trim = s.wf_pph, s.ctrl_ru, s.ctrl_trim
        fl, ld = inp.flight, inp.loads
        th = fl.t2_degR / T_SL_DEGR
        rth = math.sqrt(th)
        if elapsed >= c.sample_period_s - 1e-9:                # the EEC on its own frame
            n1 = s.n1c * rth * p.n1_design_rpm / 100.0
            n2 = s.n2c * rth * p.n2_design_rpm / 100.0
            wf, ru, trim = c.step(inp, elapsed, n1, n2, s.n1dot_rpm_s, s.n2dot_rpm_s,
                                  s.p3_psia, s.egt_degR, ru, trim, p.n1_design_rpm,
                                  p.n2_design_rpm)
            elapsed = 0.0
        de = fl.p2_psia / P_SL_PSIA
        w = self._weights(inp)
        wfc = wf / (de * rth)
        # N2 lags a target: its speed plus the rate that the fuel's departure from the steady fuel
        # at that speed gives it (the aerothermo model's rates at FUEL_RATIOS times the steady
        # fuel, speeds held) times its time constant: for small departures the baseline at the
        # fuel flow (Eq. 9's lag), for the large ones of a slam the aerothermo acceleration.
        # N1 lags its baseline at the lagged N2 (Eq. 10). Eq. 19 discretises both lags; N2's time
        # constant is scheduled on corrected N2 (the match parameter), N1's on corrected N1.
        # the schedules at the state's speeds come with the state (evaluated when it was made, at
        # that step's flight condition: at most one frame old)
        kb, ko = ld.bleed_frac / BLEED_REF_FRAC, ld.offtake_hp / OFFTAKE_REF_HP
        b0 = s.b_n2 or self._on_n2(w, s.n2c, kb, ko)
        t2 = b0[I_TAU_N2]
        b1 = s.b_n1 or self._on_n1(w, s.n1c)   # the fan's time constant at its own speed
        t1 = b1[4]
        # N2's rate: the fuel's departure from the steady fuel at this N2, the metal colder or
        # hotter than steady, and the fan off its steady speed at this N2, each from the
        # aerothermo engine's large-signal response (speeds and fuel held: additive to within a
        # few per cent of the rate in a slam)
        q = wfc / b0[I_WFC]
        d = s.n1c / b0[I_N1C] - 1.0
        x2 = s.n2c + t2 * (_pwl(q, Q_KNOTS, b0, Q_N2DOT) + b0[I_N2DOT_TM] * (s.tmc - b0[I_TM])
                           + _pwl(d, D_KNOTS, b0, D_N2DOT))
        n2c = lag19(s.n2c, x2, s.x2, t2, dt_s)
        b2 = self._on_n2(w, n2c, kb, ko)
        # N1's rate at the lagged N2 from the same responses (its small-signal part is the lag
        # to its baseline at that N2 with its own time constant, Eq. 10)
        q = wfc / b2[I_WFC]
        d = s.n1c / b2[I_N1C] - 1.0
        x1 = s.n1c + t1 * (_pwl(q, Q_KNOTS, b2, Q_N1DOT) + b2[I_N1DOT_TM] * (s.tmc - b2[I_TM])
                           + _pwl(d, D_KNOTS, b2, D_N1DOT))
        n1c = lag19(s.n1c, x1, s.x1, t1, dt_s)
        if dt_s != self._soak_dt:            # the metal's lag: a fixed time constant
            e = math.exp(-dt_s / p.soak_tau_s)
            c = p.soak_tau_s / dt_s * (1.0 - e)
            self._soak_dt, self._soak = dt_s, (e, 1.0 - c, c - e)
        e, k1, k0 = self._soak
        tmc = s.tmc * e + b2[I_TM] * k1 + s.xtm * k0     # lag19 with its coefficients kept
        n1dot = (n1c - s.n1c) * rth * p.n1_design_rpm / 100.0 / dt_s
        n2dot = (n2c - s.n2c) * rth * p.n2_design_rpm / 100.0 / dt_s
        b1n = self._on_n1(w, n1c)
        out = self._out(inp, th, de, wfc, wf, n1c, n2c, n1dot, n2dot, tmc, b2, b1n)
        new = TFState(n1c, n2c, x1, x2, tmc, b2[I_TM], wf, ru, n1dot, n2dot, out.p3_psia,
                      out.t45_degR, elapsed, out, b2, b1n, trim)
        return new, out

    def _out(self, inp, th, de, wfc, wf, n1c, n2c, n1dot, n2dot, tmc, b2, b1):
        p = self.p
        fc, fb, w2c, cf = b1[:4]
        fc += b2[I_FG_OFF]                # the subsystems' offset (b2's steady values carry theirs)
        # fuel over the steady fuel here, the fan off its steady speed here: where on their
        # knots (shared by the three outputs' response groups)
        iq, fq = _knot(wfc / b2[I_WFC], Q_KNOTS)
        jd, fd = _knot(n1c / b2[I_N1C] - 1.0, D_KNOTS)
        dtm = tmc - b2[I_TM]                  # metal hotter than steady here: more thrust
        a, b = b2[Q_DFG + iq], b2[D_DFG + jd]
        dfg = a + fq * (b2[Q_DFG + iq + 1] - a) + b + fd * (b2[D_DFG + jd + 1] - b) \
            + b2[I_DFG_TM] * dtm
        a, b = b2[Q_DEGT + iq], b2[D_DEGT + jd]
        degt = a + fq * (b2[Q_DEGT + iq + 1] - a) + b + fd * (b2[D_DEGT + jd + 1] - b) \
            + b2[I_EGT_TM] * dtm
        a, b = b2[Q_DP3 + iq], b2[D_DP3 + jd]
        dp3 = a + fq * (b2[Q_DP3 + iq + 1] - a) + b + fd * (b2[D_DP3 + jd + 1] - b) \
            + b2[I_DP3_TM] * dtm
        # net thrust: gross (the direct part of its response rides on the core) less the ram
        # drag of the airflow, computed, not tabulated (a small difference of large numbers)
        fl = inp.flight
        ram = w2c * de / math.sqrt(th) * fl.v0_ft_s / G_LBM_FT_PER_LBF_S2
        f_core = (fc + dfg) * de - ram * cf
        f_byp = fb * de - ram * (1.0 - cf)
        rth = math.sqrt(th)
        p3 = (b2[I_P3] + dp3) * de
        return TFOutputs(
            inp.command.lever, "run", n1c * rth * p.n1_design_rpm / 100.0,
            n2c * rth * p.n2_design_rpm / 100.0, n1c * rth, n2c * rth, n1dot, n2dot, wf, p3,
            (b2[I_EGT] + degt) * th, f_core, f_byp, f_core + f_byp, tmc * th, False, False, True,
            p3 / fl.p2_psia, w2c * de / rth * (1.0 - cf), w2c * de / rth * cf)


def _pad(nodes, names):
    """Each node's schedules (names) as one numpy array [node, point, value], nodes with fewer
    points padded by repeating their last one (never read: a node's segment index stays within
    its own points)."""
    n = max(len(c.wfc) for c in nodes)
    table = np.empty((len(nodes), n, len(names)))
    for k, c in enumerate(nodes):
        rows = np.array([getattr(c, f) if f not in _ZERO_COLUMNS else (0.0,) * len(c.wfc)
                         for f in names]).T
        table[k, :len(rows)] = rows
        table[k, len(rows):] = rows[-1]
    return table


def load_tf(folder: Path, at) -> TFEngine:
    """The TF model of an engine folder: its tf.toml and the aerothermo engine at."""
    path = folder / "tf.toml"
    if not path.is_file():
        raise ConfigError(f"{path}: no transfer-function data; generate it with "
                          f"`python -m plugin tf-generate {folder.name}`")
    st = path.stat()
    provenance, alts, machs, nodes = _read_tf(path, st.st_mtime_ns, st.st_size)
    if dict(provenance).get("engine_data_sha256") != data_hash(folder):
        raise ConfigError(f"{path}: generated from other engine data than {folder}'s now; "
                          f"regenerate with `python -m plugin tf-generate {folder.name}`")
    return _engine(at, provenance, alts, machs, nodes)


@lru_cache(maxsize=8)
def _read_tf(path: Path, mtime_ns: int, size: int):
    """tf.toml parsed and checked (kept per file version: the engines of an aircraft share it)."""
    top = open_section(path)
    prov = top.section("provenance")
    provenance = tuple((k, prov.take_str(k)) for k in list(prov.data))
    prov.finish()
    grid = top.section("grid")
    alts = grid.take_floats("alt_ft", min_len=2, increasing=True)
    machs = grid.take_floats("mach", min_len=2, increasing=True)
    grid.finish()
    raw = top._raw("node")
    if not isinstance(raw, list) or len(raw) != len(alts) * len(machs):
        raise top.fail("node", f"expected {len(alts) * len(machs)} [[node]] tables")
    from ..config import Section
    nodes = []
    for k, d in enumerate(raw):
        s = Section(path, d, f"node[{k}].")
        a, m = s.take_float("alt_ft"), s.take_float("mach")
        if (a, m) != (alts[k // len(machs)], machs[k % len(machs)]):
            raise s.fail("alt_ft", "nodes must run alt-major over the grid")
        arrays = {f: s.take_floats(f, min_len=3) for f in FIELDS}
        n = len(arrays["wfc"])
        for f in ("wfc", "n1c", "n2c"):
            if len(arrays[f]) != n or any(y <= x for x, y in zip(arrays[f], arrays[f][1:])):
                raise s.fail(f, "must have one value per point and increase strictly")
        if any(t <= 0.0 for t in arrays["tau_n1"] + arrays["tau_n2"]):
            raise s.fail("tau_n1", "time constants must be positive")
        s.finish()
        nodes.append(Curve(**arrays))
    top.finish()
    return provenance, alts, machs, tuple(nodes)


def _engine(at, provenance, alts, machs, nodes) -> TFEngine:
    ap = at.p
    _, o_idle = at.initial_state(engine_inputs(0.0, P_SL_PSIA * ap.inlet_recovery, T_SL_DEGR,
                                                    P_SL_PSIA))
    w31 = o_idle.w2_lbm_s / (1.0 + o_idle.bpr) * (1.0 - ap.hpt_cooling_frac - ap.lpt_cooling_frac)
    soak_tau = ap.soak_metal_capacity_btu_degR / (ap.soak_h_gain * w31)
    table = _pad(nodes, ON_N2)
    table1 = _pad(nodes, ON_N1)
    params = TFParams(
        name=ap.name + " (transfer-function model)", native_dt_s=ap.native_dt_s,
        inlet_recovery=ap.inlet_recovery, alt_ft=alts, mach=machs,
        nodes=tuple(nodes),
        table_n2=table, table_n2_flat=table.reshape(-1, len(ON_N2)),
        table_n2_points=table.shape[1], table_n1_flat=table1.reshape(-1, len(ON_N1)),
        table_n1_points=table1.shape[1], knots_n2=tuple(c.n2c for c in nodes),
        knots_n1=tuple(c.n1c for c in nodes),
        rows_n1=tuple(tuple(zip(*(getattr(c, f) for f in ON_N1))) for c in nodes),
        control=ap.control, n1_design_rpm=ap.n1_design_rpm, n2_design_rpm=ap.n2_design_rpm,
        lever_default=ap.lever_default, input_ranges=ap.input_ranges,
        bleed_max_frac=ap.bleed_max_frac, offtake_max_hp=ap.offtake_max_hp, soak_tau_s=soak_tau,
        provenance=provenance)
    return TFEngine(params, at)
