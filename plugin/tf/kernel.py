"""The transfer-function model's step as kernels (plugin/jit.py).

The tables are packed once at load (tf/model.py _engine): the schedules on corrected N2 as
[node, point, ON_N2 value] (table_n2) and on corrected N1 as [node, point, ON_N1 value]
(table_n1), each node's knots padded to the longest node ([node, point]) with its own count of
points, and the flight-condition grid. A step's schedules at the state's speeds (b_n2, b_n1)
travel with the state, as in model.py.
"""

from __future__ import annotations

import math

from ..jit import kernel
from ..units import P_SL_PSIA

EXTEND_FRAC = 0.1      # how far beyond its ends a curve extends linearly, as part of its span

# the scalars of a TF engine (TFEngine.scalars)
F_INLET_RECOVERY, F_N1D, F_N2D, F_SOAK_TAU, F_BLEED_REF, F_OFFTAKE_REF = range(6)
N_SCALARS = 6

# the outputs vector tf_step fills (TFOutputs' numeric fields, in its order from n1_rpm)
(O_N1, O_N2, O_N1_PCT, O_N2_PCT, O_N1DOT, O_N2DOT, O_WF, O_P3, O_T45, O_F_CORE, O_F_BYP,
 O_THRUST, O_TM, O_OPR, O_W_BYPASS, O_W_CORE) = range(16)
N_OUT = 16


@kernel
def seg(xs, n, x):
    """Segment index and fraction of x on the first n increasing values of xs; beyond the ends
    the end segments extend linearly, by at most EXTEND_FRAC of the span (then the value holds)."""
    i = -1
    while i + 1 < n and xs[i + 1] <= x:
        i += 1
    last = n - 2
    if i < 0:
        x = max(x, xs[0] - EXTEND_FRAC * (xs[n - 1] - xs[0]))
        i = 0
    elif i > last:
        x = min(x, xs[n - 1] + EXTEND_FRAC * (xs[n - 1] - xs[0]))
        i = last
    return i, (x - xs[i]) / (xs[i + 1] - xs[i])


@kernel
def knot(x, xs):
    """Segment of the knots xs that x lies on (the end ones beyond them) and its fraction."""
    n = len(xs) - 2
    i = -1
    while i + 1 < len(xs) and xs[i + 1] <= x:
        i += 1
    i = 0 if i < 0 else n if i > n else i
    x0 = xs[i]
    return i, (x - x0) / (xs[i + 1] - x0)


@kernel
def pwl(x, xs, ys, at):
    """Piecewise-linear in x over knots xs of the values ys[at:at + len(xs)], the end pieces
    continued."""
    i, f = knot(x, xs)
    y0 = ys[at + i]
    return y0 + f * (ys[at + i + 1] - y0)


@kernel
def grid_weights(alt_grid, mach_grid, inlet_recovery, p2_psia, pamb_psia, nodes, weights):
    """The four grid nodes around this flight condition (nodes) and their bilinear weights;
    returns how many carry weight (the first ones)."""
    pr = p2_psia / inlet_recovery / pamb_psia
    mach = math.sqrt(max(5.0 * (pr ** (2.0 / 7.0) - 1.0), 0.0)) if pr > 1.0 else 0.0
    r = pamb_psia / P_SL_PSIA
    alt = (1.0 - r ** 0.190263) / 6.87559e-6 if r > 0.2234 else \
        36089.24 + math.log(0.2234 / r) / 4.80634e-5
    ia, fa = seg(alt_grid, len(alt_grid), alt)
    fa = 0.0 if fa < 0.0 else 1.0 if fa > 1.0 else fa
    im, fm = seg(mach_grid, len(mach_grid), mach)
    fm = 0.0 if fm < 0.0 else 1.0 if fm > 1.0 else fm
    nm = len(mach_grid)
    k = ia * nm + im
    cand = (k, k + 1, k + nm, k + nm + 1)
    wts = ((1 - fa) * (1 - fm), (1 - fa) * fm, fa * (1 - fm), fa * fm)
    n = 0
    for j in range(4):
        if wts[j] != 0.0:
            nodes[n] = cand[j]
            weights[n] = wts[j]
            n += 1
    return n


@kernel
def schedules(table, knots, npts, nodes, weights, n_nodes, x, out):
    """Each weighted node's rows around x on its own knots, interpolated (on a single node: its
    row plus the fraction of the difference) and summed into out."""
    nv = table.shape[2]
    if n_nodes == 1 and weights[0] == 1.0:
        k = nodes[0]
        i, f = seg(knots[k], npts[k], x)
        for j in range(nv):
            a = table[k, i, j]
            out[j] = a + f * (table[k, i + 1, j] - a)
        return
    for j in range(nv):
        out[j] = 0.0
    for q in range(n_nodes):
        k = nodes[q]
        i, f = seg(knots[k], npts[k], x)
        c0 = weights[q] * (1.0 - f)
        c1 = weights[q] * f
        for j in range(nv):
            out[j] += c0 * table[k, i, j] + c1 * table[k, i + 1, j]


@kernel
def with_subsystems(b, kb, ko, i_n1c, i_wfc, i_egt, i_p3, i_b, i_o, i_fg_off):
    """The steady N1, fuel, EGT and P3 with the bleed (kb of the reference) and offtake (ko)
    offsets, and the gross thrust's offset (AIR4548B 4.5.1.3); i_b, i_o: where the bleed's and
    the offtake's columns start (wfc, n1c, egt, p3, fg)."""
    if kb != 0.0 or ko != 0.0:
        b[i_n1c] += kb * b[i_b + 1] + ko * b[i_o + 1]
        b[i_wfc] += kb * b[i_b] + ko * b[i_o]
        b[i_egt] += kb * b[i_b + 2] + ko * b[i_o + 2]
        b[i_p3] += kb * b[i_b + 3] + ko * b[i_o + 3]
        b[i_fg_off] = kb * b[i_b + 4] + ko * b[i_o + 4]


@kernel
def lag19(y_prev, x, x_prev, tau, dt):
    """First-order lag over one step with the input varying linearly across it (AIR4548B Eq. 19):
    exact for a ramp, so consistent across update rates."""
    e = math.exp(-dt / tau)
    c = tau / dt * (1.0 - e)
    return y_prev * e + x * (1.0 - c) + x_prev * (c - e)
