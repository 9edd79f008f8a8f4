"""Parametric compressor map with variable-stator and Reynolds effects (GEXX CMP2X).

Inputs are the corrected speed PNRM (%), the operating-line parameter GH (a use-before-calculated
guess carried by the engine), the VSV angle and a Reynolds index; outputs are the pressure ratio,
the map corrected flow and the corrected work HRM = dh / T2.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config import Section, load, num, nums
from ..jit import kernel
from ..tables import segment

# the packed form the kernels read (pack_compressor): slots 0-3 the scaling to a component's
# design point (maps.ScaledCompressor; zero for a bare map), the map's scalars, its stators'
# model, then its curves
C_GH_DESIGN, C_S_TAU, C_S_FLOW, C_S_EFF = 0, 1, 2, 3
(C_PNRM0, C_INV_DPNRM, C_GH_LL_DESIGN, C_FLOW_SCALAR, C_VQ0, C_INV_DVQ, C_RC1, C_RC2,
 C_RDFLOW_MIN, C_TIP_GAIN, C_WORK_GAIN, C_N, C_N_XL) = range(4, 17)
(V_ANGLE_MIN, V_ANGLE_MAX, V_SCHED_MIN, V_SCHED_MAX, V_SCHED_DPNRM, V_N_SCHED, V_FLOW_MIN,
 V_FLOW_MAX) = range(17, 25)
V_FLOW_OFFSET, V_FLOW_CURVE = 25, 28                     # 3 coefficients each
V_LOSS_MIN, V_LOSS_BREAK, V_LOSS_MAX = 31, 32, 33
V_LOSS_LOW, V_LOSS_HIGH, V_LOSS_CURVE = 34, 38, 40       # 4, 2, 1
C_CURVES = 41    # wqn, xm_ll, xm_sl, vq_uqd, gh_ll, gl_sl (n each), xl_ssl (n_xl), sched (n_sched)


@kernel
def vsv_nominal_deg(c, pnrm):
    """Nominal VSV schedule (TAB of CMP2X / CNTRL / TIME0)."""
    x = pnrm
    if x < c[V_SCHED_MIN]:
        x = c[V_SCHED_MIN]
    if x > c[V_SCHED_MAX]:
        x = c[V_SCHED_MAX]
    pos = (x - c[V_SCHED_MIN]) / c[V_SCHED_DPNRM]
    i = int(pos)
    o = C_CURVES + 6 * int(c[C_N]) + int(c[C_N_XL])
    lo = c[o + i]
    return lo + (pos - i) * (c[o + i + 1] - lo)


@kernel
def vsv_scalars(c, pnrm, vsv_deg):
    """Flow/work scalar SVSVW and loss scalar SVSVL for off-schedule stators."""
    vsv = vsv_deg
    if vsv < c[V_ANGLE_MIN]:
        vsv = c[V_ANGLE_MIN]
    if vsv > c[V_ANGLE_MAX]:
        vsv = c[V_ANGLE_MAX]
    dv = vsv - vsv_nominal_deg(c, pnrm)
    p = min(max(pnrm, c[V_FLOW_MIN]), c[V_FLOW_MAX])
    fo = V_FLOW_OFFSET
    off = (c[fo + 2] * p + c[fo + 1]) * p + c[fo]
    fc = V_FLOW_CURVE
    dum = dv + off
    s_w = ((c[fc + 2] * dum + c[fc + 1]) * dum + c[fc]) / ((c[fc + 2] * off + c[fc + 1]) * off
                                                             + c[fc])
    p = max(pnrm, c[V_LOSS_MIN])
    if p > c[V_LOSS_BREAK]:
        p = min(p, c[V_LOSS_MAX])
        off = c[V_LOSS_HIGH + 1] * p + c[V_LOSS_HIGH]
    else:
        lo = V_LOSS_LOW
        off = ((c[lo + 3] * p + c[lo + 2]) * p + c[lo + 1]) * p + c[lo]
    dum = dv + off
    k = c[V_LOSS_CURVE]
    s_l = (k * dum * dum + 1.0) / (k * off * off + 1.0)
    return s_w, s_l * s_w


@kernel
def map_evaluate(c, gh, pnrm, vsv_deg, rni, su_flow, su_eff):
    """CompressorMap.evaluate on the packed map c."""
    s_w, s_l = vsv_scalars(c, pnrm, vsv_deg)
    n = int(c[C_N])
    i, f = segment(pnrm, c[C_PNRM0], c[C_INV_DPNRM], n)
    o = C_CURVES + i                 # wqn
    wrll = (c[o] + f * (c[o + 1] - c[o])) * pnrm
    o += n                           # xm_ll
    xmll = c[o] + f * (c[o + 1] - c[o])
    o += n                           # xm_sl
    xmsl = (c[o] + f * (c[o + 1] - c[o])) / c[C_GH_LL_DESIGN]
    xmj = xmll - xmsl * gh
    if xmj > 1.0:
        xmj = 1.0
    r = (1.0 + 0.2 * xmll * xmll) / (1.0 + 0.2 * xmj * xmj)
    wrb = c[C_FLOW_SCALAR] * (wrll * r * r * r * xmj / xmll)
    # Reynolds-number scalars on flow and loss
    drn = c[C_RC1] * (1.0 - 1.0 / rni) / wrb
    if drn < c[C_RDFLOW_MIN]:
        drn = c[C_RDFLOW_MIN]
    s_rw = 1.0 + drn
    if s_rw > 1.0:
        s_rw = 1.0
    s_rl = 1.0 - drn / c[C_RC2]
    if s_rl < 1.0:
        s_rl = 1.0
    wrb = su_flow * s_w * s_rw * wrb
    # loss
    o += 2 * n                       # gh_ll (after vq_uqd)
    ghll = c[o] + f * (c[o + 1] - c[o])
    o += n                           # gl_sl
    glsl = s_l * s_rl * (c[o] + f * (c[o + 1] - c[o]))
    o -= 2 * n                       # vq_uqd
    vq = c[o] + f * (c[o + 1] - c[o])
    n_xl = int(c[C_N_XL])
    j, g = segment(vq, c[C_VQ0], c[C_INV_DVQ], n_xl)
    o = C_CURVES + 6 * n + j         # xl_ssl
    xlssl = c[o] + g * (c[o + 1] - c[o])
    if gh > 0.0:
        xlssl = xlssl / c[C_GH_LL_DESIGN]
    ghr = s_w * (ghll + gh)
    ghri = (ghr - glsl - xlssl * gh * gh) * su_eff
    # pressure ratio and work
    gutr = c[C_TIP_GAIN] * pnrm * pnrm
    tqi = gutr * ghri + 1.0
    rt = 0.45 * tqi + 0.55           # two Newton steps for sqrt(TQI), as the listing
    rt = 0.5 * (rt + tqi / rt)
    rt = 0.5 * (rt + tqi / rt)
    pqb = tqi * tqi * tqi * rt
    hrm = ghr * gutr * c[C_WORK_GAIN]
    return pqb, wrb, hrm, tqi - 1.0, gutr * ghr


def pack_compressor(m: "CompressorMap") -> np.ndarray:
    v = m.vsv
    head = (0.0, 0.0, 0.0, 0.0, m.pnrm0_pct, 1.0 / m.dpnrm_pct, m.gh_ll_design, m.flow_scalar,
            m.vq0, 1.0 / m.dvq, m.reynolds_c1, m.reynolds_c2, m.reynolds_dflow_min,
            m.tip_speed_gain, m.work_gain, float(len(m.wqn)), float(len(m.xl_ssl)),
            v.angle_min_deg, v.angle_max_deg, v.sched_pnrm_min, v.sched_pnrm_max, v.sched_dpnrm,
            float(len(v.sched_deg)), v.flow_pnrm_min, v.flow_pnrm_max) + v.flow_offset \
        + v.flow_curve + (v.loss_pnrm_min, v.loss_pnrm_break, v.loss_pnrm_max) \
        + v.loss_offset_low + v.loss_offset_high + (v.loss_curve,)
    assert len(head) == C_CURVES
    return np.array(head + m.wqn + m.xm_ll + m.xm_sl + m.vq_uqd + m.gh_ll + m.gl_sl + m.xl_ssl
                    + v.sched_deg, dtype=np.float64)


@dataclass(frozen=True, slots=True)
class VsvModel:
    angle_min_deg: float = num(-90, 90)
    angle_max_deg: float = num(-90, 90)
    sched_pnrm_min: float = num(0, 200)
    sched_pnrm_max: float = num(0, 200)
    sched_dpnrm: float = num(1e-3, 200)
    sched_deg: tuple[float, ...] = nums(min_len=2, lo=-90, hi=90)
    flow_pnrm_min: float = num(0, 200)
    flow_pnrm_max: float = num(0, 200)
    flow_offset: tuple[float, ...] = nums(3)
    flow_curve: tuple[float, ...] = nums(3)
    loss_pnrm_min: float = num(0, 200)
    loss_pnrm_break: float = num(0, 200)
    loss_pnrm_max: float = num(0, 200)
    loss_offset_low: tuple[float, ...] = nums(4)
    loss_offset_high: tuple[float, ...] = nums(2)
    loss_curve: float = num(0, 1)

    @staticmethod
    def from_section(s: Section) -> "VsvModel":
        return load(VsvModel, s)


@dataclass(frozen=True, slots=True)
class CompressorMap:
    pnrm0_pct: float = num(-100, 100)
    dpnrm_pct: float = num(1e-3, 100)
    gh_ll_design: float = num(1e-6, 100)
    gh_min: float = num(-10, 10)
    gh_max: float = num(-10, 10)
    flow_scalar: float = num(1e-6, 1e6)
    wqn: tuple[float, ...] = nums(min_len=3)
    xm_ll: tuple[float, ...] = nums("wqn")
    xm_sl: tuple[float, ...] = nums("wqn")
    vq_uqd: tuple[float, ...] = nums("wqn")
    gh_ll: tuple[float, ...] = nums("wqn")
    gl_sl: tuple[float, ...] = nums("wqn")
    vq0: float = num()
    dvq: float = num(1e-6, 10)
    xl_ssl: tuple[float, ...] = nums(min_len=3)
    reynolds_c1: float = num(0, 10)
    reynolds_c2: float = num(1e-6, 10)
    reynolds_dflow_min: float = num(-1, 0)
    tip_speed_gain: float = num(0, 1)
    work_gain: float = num(0, 10)
    vsv: VsvModel = None                 # [vsv] table
    inv_dpnrm: float = 0.0               # derived
    inv_dvq: float = 0.0                 # derived
    pnrm_max_pct: float = 0.0            # derived: end of the speed curves
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived

    def __post_init__(self) -> None:
        if self.vsv is not None:
            object.__setattr__(self, "packed", pack_compressor(self))

    @staticmethod
    def from_section(s: Section) -> "CompressorMap":
        m = load(CompressorMap, s, vsv=VsvModel.from_section(s.section("vsv")))
        from dataclasses import replace
        return replace(m, inv_dpnrm=1.0 / m.dpnrm_pct, inv_dvq=1.0 / m.dvq,
                       pnrm_max_pct=m.pnrm0_pct + m.dpnrm_pct * (len(m.wqn) - 1))

    def nominal_vsv_deg(self, pnrm: float) -> float:
        """The stators' nominal schedule (TAB of CMP2X / CNTRL / TIME0)."""
        return vsv_nominal_deg(self.packed, pnrm)

    def vsv_scalars(self, pnrm: float, vsv_deg: float) -> tuple[float, float]:
        """Flow/work scalar SVSVW and loss scalar SVSVL for off-schedule stators."""
        return vsv_scalars(self.packed, pnrm, vsv_deg)

    def evaluate(self, gh: float, pnrm: float, vsv_deg: float, rni: float,
                 su_flow: float, su_eff: float) -> tuple[float, float, float]:
        """Pressure ratio, map corrected flow WRB (lbm/s), HRM = dh/T (Btu/lbm/degR), and the
        ideal and actual temperature-rise ratios (their quotient is the adiabatic efficiency).
        su_flow scales the flow, su_eff the efficiency (the ideal rise at the same work): the
        component's health, 1 when new."""
        return map_evaluate(self.packed, gh, pnrm, vsv_deg, rni, su_flow, su_eff)
