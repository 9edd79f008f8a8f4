"""Parametric compressor map with variable-stator and Reynolds effects (GEXX CMP2X).

Inputs are the corrected speed PNRM (%), the operating-line parameter GH (a use-before-calculated
guess carried by the engine), the VSV angle and a Reynolds index; outputs are the pressure ratio,
the map corrected flow and the corrected work HRM = dh / T2.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..config import Section, load, num, nums
from ..gas_math import cubic
from ..tables import segment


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

    def nominal_deg(self, pnrm: float) -> float:
        """Nominal VSV schedule (TAB of CMP2X / CNTRL / TIME0)."""
        x = pnrm
        if x < self.sched_pnrm_min:
            x = self.sched_pnrm_min
        if x > self.sched_pnrm_max:
            x = self.sched_pnrm_max
        pos = (x - self.sched_pnrm_min) / self.sched_dpnrm
        i = int(pos)
        lo = self.sched_deg[i]
        return lo + (pos - i) * (self.sched_deg[i + 1] - lo)

    def scalars(self, pnrm: float, vsv_deg: float) -> tuple[float, float]:
        """Flow/work scalar SVSVW and loss scalar SVSVL for off-schedule stators."""
        vsv = vsv_deg
        if vsv < self.angle_min_deg:
            vsv = self.angle_min_deg
        if vsv > self.angle_max_deg:
            vsv = self.angle_max_deg
        dv = vsv - self.nominal_deg(pnrm)
        p = min(max(pnrm, self.flow_pnrm_min), self.flow_pnrm_max)
        fo = self.flow_offset
        off = (fo[2] * p + fo[1]) * p + fo[0]
        fc = self.flow_curve
        dum = dv + off
        s_w = ((fc[2] * dum + fc[1]) * dum + fc[0]) / ((fc[2] * off + fc[1]) * off + fc[0])
        p = max(pnrm, self.loss_pnrm_min)
        if p > self.loss_pnrm_break:
            p = min(p, self.loss_pnrm_max)
            off = self.loss_offset_high[1] * p + self.loss_offset_high[0]
        else:
            off = cubic(self.loss_offset_low, p)
        dum = dv + off
        c = self.loss_curve
        s_l = (c * dum * dum + 1.0) / (c * off * off + 1.0)
        return s_w, s_l * s_w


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

    @staticmethod
    def from_section(s: Section) -> "CompressorMap":
        m = load(CompressorMap, s, vsv=VsvModel.from_section(s.section("vsv")))
        from dataclasses import replace
        return replace(m, inv_dpnrm=1.0 / m.dpnrm_pct, inv_dvq=1.0 / m.dvq,
                       pnrm_max_pct=m.pnrm0_pct + m.dpnrm_pct * (len(m.wqn) - 1))

    def evaluate(self, gh: float, pnrm: float, vsv_deg: float, rni: float,
                 su_flow: float, su_eff: float) -> tuple[float, float, float]:
        """Pressure ratio, map corrected flow WRB (lbm/s), HRM = dh/T (Btu/lbm/degR), and the
        ideal and actual temperature-rise ratios (their quotient is the adiabatic efficiency).
        su_flow scales the flow, su_eff the efficiency (the ideal rise at the same work): the
        component's health, 1 when new."""
        s_w, s_l = self.vsv.scalars(pnrm, vsv_deg)
        n = len(self.wqn)
        i, f = segment(pnrm, self.pnrm0_pct, self.inv_dpnrm, n)
        a = self.wqn
        wrll = (a[i] + f * (a[i + 1] - a[i])) * pnrm
        a = self.xm_ll
        xmll = a[i] + f * (a[i + 1] - a[i])
        a = self.xm_sl
        xmsl = (a[i] + f * (a[i + 1] - a[i])) / self.gh_ll_design
        xmj = xmll - xmsl * gh
        if xmj > 1.0:
            xmj = 1.0
        r = (1.0 + 0.2 * xmll * xmll) / (1.0 + 0.2 * xmj * xmj)
        wrb = self.flow_scalar * (wrll * r * r * r * xmj / xmll)
        # Reynolds-number scalars on flow and loss
        drn = self.reynolds_c1 * (1.0 - 1.0 / rni) / wrb
        if drn < self.reynolds_dflow_min:
            drn = self.reynolds_dflow_min
        s_rw = 1.0 + drn
        if s_rw > 1.0:
            s_rw = 1.0
        s_rl = 1.0 - drn / self.reynolds_c2
        if s_rl < 1.0:
            s_rl = 1.0
        wrb = su_flow * s_w * s_rw * wrb
        # loss
        a = self.gh_ll
        ghll = a[i] + f * (a[i + 1] - a[i])
        a = self.gl_sl
        glsl = s_l * s_rl * (a[i] + f * (a[i + 1] - a[i]))
        a = self.vq_uqd
        vq = a[i] + f * (a[i + 1] - a[i])
        j, g = segment(vq, self.vq0, self.inv_dvq, len(self.xl_ssl))
        a = self.xl_ssl
        xlssl = a[j] + g * (a[j + 1] - a[j])
        if gh > 0.0:
            xlssl = xlssl / self.gh_ll_design
        ghr = s_w * (ghll + gh)
        ghri = (ghr - glsl - xlssl * gh * gh) * su_eff
        # pressure ratio and work
        gutr = self.tip_speed_gain * pnrm * pnrm
        tqi = gutr * ghri + 1.0
        rt = 0.45 * tqi + 0.55           # two Newton steps for sqrt(TQI), as the listing
        rt = 0.5 * (rt + tqi / rt)
        rt = 0.5 * (rt + tqi / rt)
        pqb = tqi * tqi * tqi * rt
        hrm = ghr * gutr * self.work_gain
        return pqb, wrb, hrm, tqi - 1.0, gutr * ghr
