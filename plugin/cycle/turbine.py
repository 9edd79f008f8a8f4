"""Turbine map with loss model (GEXX TRB41X).

Inputs: pressure ratio P4/P5, physical speed, inlet temperature T41 and the loss guess HL41RG (a
use-before-calculated quantity the engine relaxes each step). Outputs: map flow parameter
W*sqrt(T)/P, corrected work HRM41 = dh/T41, the recomputed loss and the corrected speed.
The four unequally spaced curves keep a remembered index (CRVX1), carried in the engine state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..config import Section, load, num, nums
from ..jit import kernel
from ..tables import crvx1_search, crvx1_step, crvx1_value

# the packed form the kernels read (pack_turbine): slots 0-4 the scaling to a component's design
# point (maps.ScaledTurbine; zero for a bare map), the map's scalars, then its curves
T_S_PR, T_S_SPEED, T_S_TEMP, T_S_FLOW, T_S_EFF = range(5)
(T_RADP, T_DGM_N, T_DGM_H, T_GM_N_MAX, T_FLOW_GAIN, T_FLOW_MACH, T_LOSS_REF_H,
 T_LOSS_REF_GAIN) = range(5, 13)
T_IDEAL_WORK = 13                                   # 4 coefficients
T_IDEAL_T_SLOPE, T_IDEAL_T_CONST, T_IDEAL_DP_OFFSET, T_IDEAL_BASE, T_N_FLOW, T_N_LOSS = \
    range(17, 23)
T_CURVES = 23   # flow_x, flow_y (n_flow each), loss_x, loading_nominal, loss_reference,
                # loss_slope_pos, loss_slope_neg (n_loss each)


@kernel
def map_work(c, p4q5, xn_rpm, t41_degR, hl_guess):
    d = p4q5 - 1.0
    w = T_IDEAL_WORK
    hirb = (((c[w + 3] * d + c[w + 2]) * d + c[w + 1]) * d + c[w]) * d
    fctr = (c[T_IDEAL_T_SLOPE] * t41_degR + c[T_IDEAL_T_CONST]) * (c[T_IDEAL_DP_OFFSET] + d) \
        + c[T_IDEAL_BASE]
    h_ideal = hirb * fctr
    hrm = h_ideal - hl_guess
    if hrm < 0.0:
        hrm = 0.0
    xnr = xn_rpm / math.sqrt(t41_degR)
    return h_ideal, hrm, xnr


@kernel
def map_initial_indices(c, p4q5, xn_rpm, t41_degR, hl_guess):
    """Bisect every curve at this operating point (the listing's first call, FADCIC true)."""
    _, hrm, xnr = map_work(c, p4q5, xn_rpm, t41_degR, hl_guess)
    nf, nl = int(c[T_N_FLOW]), int(c[T_N_LOSS])
    fx = c[T_CURVES:T_CURVES + nf]
    lx = c[T_CURVES + 2 * nf:T_CURVES + 2 * nf + nl]
    xnr = min(max(xnr, fx[0]), fx[nf - 1])
    h = min(max(hrm, lx[0]), lx[nl - 1])
    i = crvx1_search(lx, h)
    return (crvx1_search(fx, xnr), i, i, i, i)


@kernel
def map_evaluate(c, p4q5, xn_rpm, t41_degR, hl_guess, idx):
    """TurbineMap.evaluate on the packed map c."""
    h_ideal, hrm, xnr = map_work(c, p4q5, xn_rpm, t41_degR, hl_guess)
    xnrs = xnr * xnr
    nf, nl = int(c[T_N_FLOW]), int(c[T_N_LOSS])
    o = T_CURVES
    fx = c[o:o + nf]
    fy = c[o + nf:o + 2 * nf]
    o += 2 * nf
    lx = c[o:o + nl]
    off_map = xnr < fx[0] or xnr > fx[nf - 1] or hrm > lx[nl - 1]
    # map flow
    gmnh = c[T_GM_N_MAX] * xnr
    gmn = c[T_DGM_N] * xnrs + c[T_DGM_H] * hrm
    x = min(max(xnr, fx[0]), fx[nf - 1])
    i0 = crvx1_step(fx, x, idx[0])
    wrmh = crvx1_value(fx, fy, x, i0)
    if gmn > gmnh:
        gmn = gmnh
    xmj = gmn / xnr
    t = c[T_FLOW_MACH] - xmj * xmj
    wrb = c[T_FLOW_GAIN] * t * t * t * xmj * wrmh
    # map loss
    h = min(max(hrm, lx[0]), lx[nl - 1])
    i1 = crvx1_step(lx, h, idx[1])
    ghnl = crvx1_value(lx, c[o + nl:o + 2 * nl], h, i1)
    i2 = crvx1_step(lx, h, idx[2])
    ghrl = crvx1_value(lx, c[o + 2 * nl:o + 3 * nl], h, i2)
    uprs = c[T_RADP] * xnrs
    dgn = hrm / uprs - ghnl
    i3, i4 = idx[3], idx[4]
    if dgn >= 0.0:
        i3 = crvx1_step(lx, h, i3)
        gls = crvx1_value(lx, c[o + 3 * nl:o + 4 * nl], h, i3)
    else:
        i4 = crvx1_step(lx, h, i4)
        gls = crvx1_value(lx, c[o + 4 * nl:o + 5 * nl], h, i4)
    gls = dgn * dgn * gls
    g = ghrl * c[T_LOSS_REF_GAIN]
    hrl = gls * uprs * (c[T_LOSS_REF_H] - hrm - g) + g
    hl_new = h_ideal * (1.0 - (hrm / (hrm + hrl)))
    return wrb, hrm, hl_new, xnr, (i0, i1, i2, i3, i4), off_map, h_ideal


def pack_turbine(m: "TurbineMap") -> np.ndarray:
    head = (0.0,) * 5 + (m.radp, m.dgm_n, m.dgm_h, m.gm_n_max_gain, m.flow_gain,
                         m.flow_mach_const, m.loss_ref_h, m.loss_ref_gain) + m.ideal_work + (
        m.ideal_t_slope, m.ideal_t_const, m.ideal_dp_offset, m.ideal_base, float(len(m.flow_x)),
        float(len(m.loss_x)))
    assert len(head) == T_CURVES
    return np.array(head + m.flow_x + m.flow_y + m.loss_x + m.loading_nominal + m.loss_reference
                    + m.loss_slope_pos + m.loss_slope_neg, dtype=np.float64)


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
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived

    def __post_init__(self) -> None:
        if self.flow_x:
            object.__setattr__(self, "packed", pack_turbine(self))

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
        return map_initial_indices(self.packed, p4q5, xn_rpm, t41_degR, hl_guess)

    def evaluate(self, p4q5: float, xn_rpm: float, t41_degR: float, hl_guess: float,
                 idx: tuple[int, int, int, int, int]):
        """Returns (flow parameter, HRM41, recomputed loss, corrected speed, new indices, off_map,
        ideal work H41IR); HRM41 / H41IR is the map's efficiency."""
        return map_evaluate(self.packed, p4q5, xn_rpm, t41_degR, hl_guess, tuple(idx))
