"""The transfer-function model through every regime: the full-range wrapper
(plugin/cycle/fullrange.py) with the TF model (plugin/tf/model.py) above idle and, below idle,
torque integration on tables generated from its aerothermo engine's low-speed model
(plugin/tf/subidle_tables.py)."""

from __future__ import annotations

import math

from ..cycle.fullrange import FullRangeEngine, FullRangeState, LowSpeedData, TurbofanAdapter
from ..interfaces import EngineInputs, with_lever
from ..units import T_SL_DEGR
from .model import TFEngine, TFOutputs
from .subidle_tables import SubIdleTableModel, Tables


def full_range(tf: TFEngine, base: FullRangeEngine, tables: Tables) -> FullRangeEngine:
    """The full-range engine of the TF model tf, with the low-speed data of its aerothermo
    engine's full-range model base and the sub-idle tables."""
    def low_model(eng: FullRangeEngine) -> SubIdleTableModel:
        return SubIdleTableModel(eng.low_params, tables, eng.n1_design_rpm, eng.n2_design_rpm)
    return FullRangeEngine(tf, base.data, TFAdapter, low_model)


class TFAdapter(TurbofanAdapter):
    """What the full-range engine needs to know about the TF model: the low-speed parameters
    (inertias, loads, burner) anchored on the aerothermo engine's ground idle."""

    @staticmethod
    def anchor(full, data: LowSpeedData, mf: float):
        return TurbofanAdapter.anchor(full.at, data, mf)

    @staticmethod
    def speeds(s):
        o = s.last_out
        return o.n1_rpm, o.n2_rpm

    @staticmethod
    def n2(s):
        return s.last_out.n2_rpm

    @staticmethod
    def metal(s):
        return s.last_out.tm_burner_degR

    @staticmethod
    def qpc(s):
        return 0.0              # the TF metal is a lag, not a heat flux

    @staticmethod
    def w36(eng, out, inp):
        """Burner flow scaled from idle's by P3 (the core's flow function is nearly fixed)."""
        a = eng.anchor["out"]
        return eng.anchor["w36"] * out.p3_psia / a.p3_psia

    @staticmethod
    def x_from_full(eng, out, inp):
        """Gas-path starting point by similarity with the anchor (flows with the speeds)."""
        a = eng.anchor
        r1, r2 = out.n1_rpm / a["n1_idle_rpm"], out.n2_rpm / a["n2_idle_rpm"]
        pr = (inp.flight.p2_psia / inp.flight.pamb_psia) if inp else 1.0
        return [r1, min(r1, r2), pr, pr]

    @staticmethod
    def full_state(eng, inp: EngineInputs, s: FullRangeState):
        tf = eng.full
        th = inp.flight.t2_degR / T_SL_DEGR
        c = tf.p.control
        wf = min(max(s.wf_pph, c.wf_min_pph), c.wf_max_pph)
        rth = math.sqrt(th)
        fs, _ = tf.state_at(with_lever(inp, 0.0), wf,
                            n1c=100.0 * s.n1_rpm / tf.p.n1_design_rpm / rth,
                            n2c=100.0 * s.n2_rpm / tf.p.n2_design_rpm / rth,
                            tmc=s.tm_burner_degR / th)
        return fs._replace(ctrl_ru=wf / s.p3_psia, p3_psia=s.p3_psia,
                           egt_degR=s.last_out.egt_degR)

    @staticmethod
    def outputs(eng, r, inp, phase, n1, n2, n1dot, n2dot, wf_pph, engaged, lit, off_map):
        p = eng.full.p
        f_core, f_byp = TurbofanAdapter.net_thrusts(r, inp)
        return TFOutputs(inp.command.lever, phase, n1, n2, 100.0 * n1 / p.n1_design_rpm,
                         100.0 * n2 / p.n2_design_rpm, n1dot, n2dot, wf_pph, r.p3, r.t45,
                         f_core, f_byp, f_core + f_byp, math.nan, off_map, engaged, lit,
                         r.p3 / inp.flight.p2_psia, r.w13, r.w21)
