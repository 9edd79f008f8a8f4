"""Turbine map with loss model (GEXX TRB41X).

Inputs: pressure ratio P4/P5, physical speed, inlet temperature T41 and the loss guess HL41RG (a
use-before-calculated quantity the engine relaxes each step). Outputs: map flow parameter
W*sqrt(T)/P, corrected work HRM41 = dh/T41, the recomputed loss and the corrected speed.
The four unequally spaced curves keep a remembered index (CRVX1), carried in the engine state.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..config import Section, load, num, nums
from ..tables import crvx1_search, crvx1_step, crvx1_value


@dataclass(frozen=True, slots=True)
class TurbineMap:
    radp: float = num(0, 1)
    dgm_n: float = num(0, 1)
    dgm_h: float = num(0, 1e5)
    gm_n_max_gain: float = num(0, 10)
    flow_gain: float = num(0, 1)
    flow_mach_const: float = num(0, 100)
    loss_ref_h: float = num(0, 10)
    loss_ref_gain: float = num(0, 1)
    ideal_work: tuple[float, ...] = nums(4)
    ideal_t_slope: float = num(-1, 1)
    ideal_t_const: float = num(-1, 1)
    ideal_dp_offset: float = num(-10, 10)
    ideal_base: float = num(0, 10)
    # curves, each from its own table
    flow_x: tuple[float, ...] = ()
    flow_y: tuple[float, ...] = ()
    loss_x: tuple[float, ...] = ()
    loading_nominal: tuple[float, ...] = ()
    loss_reference: tuple[float, ...] = ()
    loss_slope_pos: tuple[float, ...] = ()
    loss_slope_neg: tuple[float, ...] = ()

    @staticmethod
    def from_section(s: Section) -> "TurbineMap":
        def curve(name: str, **x) -> tuple[float, ...]:
            sec = s.section(name)
            if x:
                xs = sec.take_floats("x", min_len=2, increasing=True)
                ys = sec.take_floats("y", len(xs)) if x.get("with_y") else None
                sec.finish()
                return xs if ys is None else (xs, ys)
            y = sec.take_floats("y", len(lx))
            sec.finish()
            return y

        fx, fy = curve("flow_vs_speed", with_y=True)
        lx = curve("loss_x", with_y=False)
        return load(TurbineMap, s, flow_x=fx, flow_y=fy, loss_x=lx,
                    loading_nominal=curve("loading_nominal"),
                    loss_reference=curve("loss_reference"),
                    loss_slope_pos=curve("loss_slope_pos"), loss_slope_neg=curve("loss_slope_neg"))

    def initial_indices(self, p4q5: float, xn_rpm: float, t41_degR: float,
                        hl_guess: float) -> tuple[int, int, int, int, int]:
        """Bisect every curve at this operating point (the listing's first call, FADCIC true)."""
        _, hrm, xnr = self._work(p4q5, xn_rpm, t41_degR, hl_guess)
        xnr = min(max(xnr, self.flow_x[0]), self.flow_x[-1])
        h = min(max(hrm, self.loss_x[0]), self.loss_x[-1])
        i = crvx1_search(self.loss_x, h)
        return (crvx1_search(self.flow_x, xnr), i, i, i, i)

    def _work(self, p4q5: float, xn_rpm: float, t41_degR: float, hl_guess: float):
        d = p4q5 - 1.0
        c = self.ideal_work
        hirb = (((c[3] * d + c[2]) * d + c[1]) * d + c[0]) * d
        fctr = (self.ideal_t_slope * t41_degR + self.ideal_t_const) * (self.ideal_dp_offset + d) \
            + self.ideal_base
        h_ideal = hirb * fctr
        hrm = h_ideal - hl_guess
        if hrm < 0.0:
            hrm = 0.0
        xnr = xn_rpm / t41_degR ** 0.5
        return h_ideal, hrm, xnr

    def evaluate(self, p4q5: float, xn_rpm: float, t41_degR: float, hl_guess: float,
                 idx: tuple[int, int, int, int, int]):
        """Returns (flow parameter, HRM41, recomputed loss, corrected speed, new indices, off_map,
        ideal work H41IR); HRM41 / H41IR is the map's efficiency."""
        h_ideal, hrm, xnr = self._work(p4q5, xn_rpm, t41_degR, hl_guess)
        xnrs = xnr * xnr
        fx, lx = self.flow_x, self.loss_x
        off_map = xnr < fx[0] or xnr > fx[-1] or hrm > lx[-1]
        # map flow
        gmnh = self.gm_n_max_gain * xnr
        gmn = self.dgm_n * xnrs + self.dgm_h * hrm
        x = min(max(xnr, fx[0]), fx[-1])
        i0 = crvx1_step(fx, x, idx[0])
        wrmh = crvx1_value(fx, self.flow_y, x, i0)
        if gmn > gmnh:
            gmn = gmnh
        xmj = gmn / xnr
        t = self.flow_mach_const - xmj * xmj
        wrb = self.flow_gain * t * t * t * xmj * wrmh
        # map loss
        h = min(max(hrm, lx[0]), lx[-1])
        i1 = crvx1_step(lx, h, idx[1])
        ghnl = crvx1_value(lx, self.loading_nominal, h, i1)
        i2 = crvx1_step(lx, h, idx[2])
        ghrl = crvx1_value(lx, self.loss_reference, h, i2)
        uprs = self.radp * xnrs
        dgn = hrm / uprs - ghnl
        i3, i4 = idx[3], idx[4]
        if dgn >= 0.0:
            i3 = crvx1_step(lx, h, i3)
            gls = crvx1_value(lx, self.loss_slope_pos, h, i3)
        else:
            i4 = crvx1_step(lx, h, i4)
            gls = crvx1_value(lx, self.loss_slope_neg, h, i4)
        gls = dgn * dgn * gls
        g = ghrl * self.loss_ref_gain
        hrl = gls * uprs * (self.loss_ref_h - hrm - g) + g
        hl_new = h_ideal * (1.0 - (hrm / (hrm + hrl)))
        return wrb, hrm, hl_new, xnr, (i0, i1, i2, i3, i4), off_map, h_ideal
