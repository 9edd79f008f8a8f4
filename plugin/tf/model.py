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
from dataclasses import dataclass, make_dataclass
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..config import ConfigError, open_section
from ..control.fadec import C_SAMPLE, TRUE_SENSED, control_step, sensed_vector
from ..interfaces import NO_FAULTS, TRUE_SENSORS, Capabilities, EngineInputs, engine_inputs
from ..jit import kernel
from ..units import G_LBM_FT_PER_LBF_S2, P_SL_PSIA, T_SL_DEGR
from . import kernel as K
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



def _seg(xs, x):
    """Segment index and fraction of x in the increasing xs. Beyond the ends the end segments
    extend linearly, by at most EXTEND_FRAC of the curve's span (then the value holds):
    flight conditions between grid nodes put idle (each node's first point) and maximum a little
    outside some nodes' curves. (Not by a number of segments: a limiter can leave a short last
    one.) The kernel tf.kernel.seg."""
    return K.seg(xs, len(xs), float(x))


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
    table_n2: object        # numpy [node, point, ON_N2 value] (_pad)
    table_n1: object        # numpy [node, point, ON_N1 value]
    knots_n2: tuple         # per node, its corrected-N2 points (the nodes' n2c, n1c)
    knots_n1: tuple
    control: object         # the aerothermo engine's EEC
    n1_design_rpm: float
    n2_design_rpm: float
    lever_default: float
    input_ranges: tuple
    bleed_max_frac: float
    offtake_max_hp: float
    soak_tau_s: float       # heat-soak time constant of the burner metal at idle
    provenance: tuple
    # the kernels' packed forms: the knots padded [node, point] with each node's count, the
    # grid, the scalars (tf.kernel F_*)
    knots_n2_padded: object = None
    knots_n1_padded: object = None
    points_n2: object = None
    points_n1: object = None
    grid_alt: object = None
    grid_mach: object = None
    scalars: object = None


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
    b: object = None        # the schedules at this state's speeds (on N2, on N1), as evaluated
                            # when it was made (the next step starts from them), and its
                            # outputs: the buffer B_* (None: evaluated at the next step)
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


lag19 = K.lag19
N_B2, N_B1 = len(ON_N2), len(ON_N1)
# a TF state's buffer (TFState.b): the schedules on N2 and on N1 at its speeds, then the outputs
# of the step that made it (tf.kernel O_*)
B_N2, B_N1, B_OUT = 0, N_B2, N_B2 + N_B1
N_BUF = B_OUT + K.N_OUT


@kernel
def tf_out(inp_v0, p2, th, de, wfc, n1c, n2c, tmc, b2, b1, n1d, n2d, o):
    """The outputs at corrected speeds n1c, n2c and metal temperature tmc with the schedules b2
    (on N2) and b1 (on N1) into o (tf.kernel O_*; speeds, fuel, rates are the caller's)."""
    fc, fb, w2c, cf = b1[0], b1[1], b1[2], b1[3]
    fc += b2[I_FG_OFF]                # the subsystems' offset (b2's steady values carry theirs)
    # fuel over the steady fuel here, the fan off its steady speed here: where on their
    # knots (shared by the three outputs' response groups)
    iq, fq = K.knot(wfc / b2[I_WFC], Q_KNOTS)
    jd, fd = K.knot(n1c / b2[I_N1C] - 1.0, D_KNOTS)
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
    ram = w2c * de / math.sqrt(th) * inp_v0 / G_LBM_FT_PER_LBF_S2
    f_core = (fc + dfg) * de - ram * cf
    f_byp = fb * de - ram * (1.0 - cf)
    rth = math.sqrt(th)
    p3 = (b2[I_P3] + dp3) * de
    o[K.O_N1] = n1c * rth * n1d / 100.0
    o[K.O_N2] = n2c * rth * n2d / 100.0
    o[K.O_N1_PCT] = n1c * rth
    o[K.O_N2_PCT] = n2c * rth
    o[K.O_P3] = p3
    o[K.O_T45] = (b2[I_EGT] + degt) * th
    o[K.O_F_CORE] = f_core
    o[K.O_F_BYP] = f_byp
    o[K.O_THRUST] = f_core + f_byp
    o[K.O_TM] = tmc * th
    o[K.O_OPR] = p3 / p2
    o[K.O_W_BYPASS] = w2c * de / rth * (1.0 - cf)
    o[K.O_W_CORE] = w2c * de / rth * cf


@kernel
def on_n2(t2tab, knots, npts, nodes, weights, n_nodes, n2c, kb, ko, out):
    """Everything scheduled on corrected N2 (ON_N2 order) into out, with the subsystems'
    offsets."""
    K.schedules(t2tab, knots, npts, nodes, weights, n_nodes, n2c, out)
    K.with_subsystems(out, kb, ko, I_N1C, I_WFC, I_EGT, I_P3, I_B_WFC, I_O_WFC, I_FG_OFF)


@kernel
def tf_step(t2tab, k2, p2n, t1tab, k1, p1n, alt_grid, mach_grid, f, c, n1c, n2c, x1, x2, tmc,
            xtm, wf, ru, n1dot, n2dot, p3, egt, elapsed, trim, b_old, has_b, p2, t2, pamb, v0,
            mach, bleed_frac, offtake_hp, lever, on_ground, approach, sensed, alternate, dt_s,
            b_new):
    """One TF step (TFEngine._step): the EEC on its own frame, N2 then N1 lagging their targets
    (Eq. 19), the metal's lag, the outputs. b_old: the state's buffer (its schedules, when
    has_b); b_new: the new state's (schedules and outputs). Returns the new state's scalars."""
    n1d, n2d = f[K.F_N1D], f[K.F_N2D]
    elapsed = elapsed + dt_s
    th = t2 / T_SL_DEGR
    rth = math.sqrt(th)
    if elapsed >= c[C_SAMPLE] - 1e-9:                # the EEC on its own frame
        n1 = n1c * rth * n1d / 100.0
        n2 = n2c * rth * n2d / 100.0
        wf, ru, trim = control_step(c, lever, on_ground, approach, mach, pamb, t2, sensed,
                                    alternate, elapsed, n1, n2, n1dot, n2dot, p3, egt, ru, trim,
                                    n1d, n2d)
        elapsed = 0.0
    de = p2 / P_SL_PSIA
    nodes = np.empty(4, dtype=np.int64)
    weights = np.empty(4)
    nn = K.grid_weights(alt_grid, mach_grid, f[K.F_INLET_RECOVERY], p2, pamb, nodes, weights)
    wfc = wf / (de * rth)
    kb, ko = bleed_frac / f[K.F_BLEED_REF], offtake_hp / f[K.F_OFFTAKE_REF]
    b0 = b_old[B_N2:B_N2 + N_B2]
    b1 = b_old[B_N1:B_N1 + N_B1]
    if not has_b:
        b0 = np.empty(N_B2)
        b1 = np.empty(N_B1)
        on_n2(t2tab, k2, p2n, nodes, weights, nn, n2c, kb, ko, b0)
        K.schedules(t1tab, k1, p1n, nodes, weights, nn, n1c, b1)
    t2c = b0[I_TAU_N2]
    t1 = b1[4]                            # the fan's time constant at its own speed
    # N2's rate: the fuel's departure from the steady fuel at this N2, the metal colder or
    # hotter than steady, and the fan off its steady speed at this N2, each from the
    # aerothermo engine's large-signal response
    q = wfc / b0[I_WFC]
    d = n1c / b0[I_N1C] - 1.0
    x2n = n2c + t2c * (K.pwl(q, Q_KNOTS, b0, Q_N2DOT) + b0[I_N2DOT_TM] * (tmc - b0[I_TM])
                       + K.pwl(d, D_KNOTS, b0, D_N2DOT))
    n2c_new = K.lag19(n2c, x2n, x2, t2c, dt_s)
    b2 = b_new[B_N2:B_N2 + N_B2]
    on_n2(t2tab, k2, p2n, nodes, weights, nn, n2c_new, kb, ko, b2)
    # N1's rate at the lagged N2 from the same responses (its small-signal part is the lag
    # to its baseline at that N2 with its own time constant, Eq. 10)
    q = wfc / b2[I_WFC]
    d = n1c / b2[I_N1C] - 1.0
    x1n = n1c + t1 * (K.pwl(q, Q_KNOTS, b2, Q_N1DOT) + b2[I_N1DOT_TM] * (tmc - b2[I_TM])
                      + K.pwl(d, D_KNOTS, b2, D_N1DOT))
    n1c_new = K.lag19(n1c, x1n, x1, t1, dt_s)
    tmc_new = K.lag19(tmc, b2[I_TM], xtm, f[K.F_SOAK_TAU], dt_s)   # the metal's lag
    n1dot = (n1c_new - n1c) * rth * n1d / 100.0 / dt_s
    n2dot = (n2c_new - n2c) * rth * n2d / 100.0 / dt_s
    b1n = b_new[B_N1:B_N1 + N_B1]
    K.schedules(t1tab, k1, p1n, nodes, weights, nn, n1c_new, b1n)
    o = b_new[B_OUT:B_OUT + K.N_OUT]
    tf_out(v0, p2, th, de, wfc, n1c_new, n2c_new, tmc_new, b2, b1n, n1d, n2d, o)
    o[K.O_N1DOT], o[K.O_N2DOT], o[K.O_WF] = n1dot, n2dot, wf
    return n1c_new, n2c_new, x1n, x2n, tmc_new, b2[I_TM], wf, ru, n1dot, n2dot, elapsed, trim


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
        """The grid nodes around this flight condition with a nonzero bilinear weight: (nodes,
        weights, count) (tf.kernel.grid_weights)."""
        p = self.p
        nodes, weights = np.empty(4, dtype=np.int64), np.empty(4)
        n = K.grid_weights(p.grid_alt, p.grid_mach, p.inlet_recovery, float(inp.flight.p2_psia),
                           float(inp.flight.pamb_psia), nodes, weights)
        return nodes, weights, n

    def _on_n2(self, w, n2c, kb: float = 0.0, ko: float = 0.0):
        """Everything scheduled on corrected N2 (ON_N2 order): time constants, steady N1, fuel,
        EGT, P3, metal temperature and the large-signal response groups, each weighted node's
        rows around n2c interpolated and blended; with customer bleed (kb of BLEED_REF_FRAC) or
        offtake (ko of OFFTAKE_REF_HP), the steady N1, fuel, EGT and P3 carry their offsets
        (AIR4548B 4.5.1.3) and I_FG_OFF the gross thrust's."""
        p = self.p
        out = np.empty(N_B2)
        on_n2(p.table_n2, p.knots_n2_padded, p.points_n2, w[0], w[1], w[2], float(n2c),
              float(kb), float(ko), out)
        return out

    def _on_n1(self, w, n1c):
        """Scheduled on corrected N1 (ON_N1 order): gross thrusts, airflow, its core share, the
        fan's time constant."""
        p = self.p
        out = np.empty(N_B1)
        K.schedules(p.table_n1, p.knots_n1_padded, p.points_n1, w[0], w[1], w[2], float(n1c),
                    out)
        return out

    def _n2_at_fuel(self, w, wfc):
        n2 = 0.0
        for k, wt in zip(w[0][:w[2]].tolist(), w[1][:w[2]].tolist()):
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
        buf = np.empty(N_BUF)
        buf[B_N2:B_N2 + N_B2], buf[B_N1:B_N1 + N_B1] = b2, b1
        o = buf[B_OUT:]
        tf_out(fl.v0_ft_s, fl.p2_psia, th, de, wfc, n1c, n2c, tmc, b2, b1,
               self.p.n1_design_rpm, self.p.n2_design_rpm, o)
        o[K.O_N1DOT] = o[K.O_N2DOT] = 0.0
        o[K.O_WF] = wf_pph
        out = self._outputs(buf, inp.command.lever)
        s = TFState(n1c, n2c, x1, x2, tmc, b2[I_TM], wf_pph, wf_pph / out.p3_psia, 0.0, 0.0,
                    out.p3_psia, out.t45_degR, 0.0, out, buf)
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
        """The kernel tf_step (the EEC, N2 and N1 lagging their targets, the metal, outputs)."""
        p = self.p
        fl, ld, c, sn, fa = inp.flight, inp.loads, inp.command, inp.sensed, inp.faults
        b = np.empty(N_BUF)
        (n1c, n2c, x1, x2, tmc, xtm, wf, ru, n1dot, n2dot, elapsed, trim) = tf_step(
            p.table_n2, p.knots_n2_padded, p.points_n2, p.table_n1, p.knots_n1_padded,
            p.points_n1, p.grid_alt, p.grid_mach, p.scalars, p.control.packed, s.n1c, s.n2c,
            s.x1, s.x2, s.tmc, s.xtm, s.wf_pph, s.ctrl_ru, s.n1dot_rpm_s, s.n2dot_rpm_s,
            s.p3_psia, s.egt_degR, s.ctrl_elapsed_s, s.ctrl_trim,
            s.b if s.b is not None else b, s.b is not None, fl.p2_psia, fl.t2_degR,
            fl.pamb_psia, fl.v0_ft_s, fl.mach, ld.bleed_frac, ld.offtake_hp, float(c.lever),
            bool(c.on_ground), bool(c.approach),
            TRUE_SENSED if sn is TRUE_SENSORS else sensed_vector(sn),
            fa is not NO_FAULTS and fa.n1_control_lost, dt_s, b)
        out = self._outputs(b, c.lever)
        new = tuple.__new__(TFState, (n1c, n2c, x1, x2, tmc, xtm, wf, ru, n1dot, n2dot,
                                      out.p3_psia, out.t45_degR, elapsed, out, b, trim))
        return new, out

    @staticmethod
    def _outputs(b, lever) -> TFOutputs:
        o = b[B_OUT:].tolist()
        return tuple.__new__(TFOutputs, (lever, "run", *o[:13], False, False, True, *o[13:]))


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
        table_n2=table, table_n1=table1, knots_n2=tuple(c.n2c for c in nodes),
        knots_n1=tuple(c.n1c for c in nodes),
        control=ap.control, n1_design_rpm=ap.n1_design_rpm, n2_design_rpm=ap.n2_design_rpm,
        lever_default=ap.lever_default, input_ranges=ap.input_ranges,
        bleed_max_frac=ap.bleed_max_frac, offtake_max_hp=ap.offtake_max_hp, soak_tau_s=soak_tau,
        provenance=provenance,
        knots_n2_padded=_padded(tuple(c.n2c for c in nodes)),
        knots_n1_padded=_padded(tuple(c.n1c for c in nodes)),
        points_n2=np.array([len(c.n2c) for c in nodes], dtype=np.int64),
        points_n1=np.array([len(c.n1c) for c in nodes], dtype=np.int64),
        grid_alt=np.array(alts, dtype=np.float64), grid_mach=np.array(machs, dtype=np.float64),
        scalars=np.array([ap.inlet_recovery, ap.n1_design_rpm, ap.n2_design_rpm, soak_tau,
                          BLEED_REF_FRAC, OFFTAKE_REF_HP], dtype=np.float64))
    return TFEngine(params, at)


def _padded(rows) -> np.ndarray:
    """Rows of different lengths as one array, each padded with its last value."""
    n = max(len(r) for r in rows)
    return np.array([tuple(r) + (r[-1],) * (n - len(r)) for r in rows], dtype=np.float64)
