"""The transfer-function model below idle: nonlinear torque integration on tables (AIR4548B
4.5.3.5: "nonlinear methods (i.e., torque integration for starting)").

The tables are generated from the aerothermo engine's own low-speed gas path
(``plugin/cycle/subidle.py``): the gas-path net powers of both spools and the cockpit and burner
quantities, in corrected form (similarity: pressures over delta2, temperatures over theta2, flows
times sqrt(theta2) / delta2, powers over delta2 sqrt(theta2), gross thrust over delta2) against

- corrected N2 (% of design over sqrt(theta2)),
- the speed ratio N1% / N2% (start: N1 lags; windmill: N1 leads),
- corrected heat release, burnt fuel Wf eta_b / (delta2 sqrt(theta2)) lbm/s (0 when unlit),
- the ram pressure ratio, free-stream total pressure over ambient (windmill drive).

At run time each step reads the tables once per pass (two passes: the combustion efficiency and the
burner heat soak depend on P3, T3 and the burner flow the tables give), then adds what does not
follow similarity: bearing friction, accessory and pump loads, power offtake, the starter's power
and the ram drag. The spool speeds are integrated from the net powers by the same wrapper and
transitions as the aerothermo engine (``plugin/cycle/fullrange.py``), so light-off, hung starts,
cut-out, windmill and relight follow the same logic; only the gas path is replaced by tables.

Not in the tables: customer bleed below idle (generated without bleed), the fuel's mass while
unlit (a few per mille of the flow) and component health (the TF model ignores Health). Points where the aerothermo gas path does not converge (a
nearly stopped fan with the core above 35 %, which no engine reaches) are filled by extrapolation
along the speed ratio; a lookup that touches one, or that leaves the tables, flags ``off_map``.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..config import ConfigError, open_section
from ..interfaces import EngineInputs, engine_inputs
from ..jit import kernel
from ..units import G_LBM_FT_PER_LBF_S2, P_SL_PSIA, T_SL_DEGR
from ..cycle import subidle_kernel as SK
from ..cycle.subidle import SubIdleModel, SubIdleResult

VERSION = "1"
N2C_PCT = (0.3, 3.0, 6.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0,
           65.0, 75.0, 90.0, 105.0)
N1_RATIO = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4)
QC_LBM_S = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.55, 0.7)
RAM = (1.0, 1.1, 1.25, 1.45, 1.7, 1.9)
OUTPUTS = ("pw_hp_gas", "pw_lp_gas", "w2", "w21", "p3", "t3", "w36", "t4", "t45", "fg_core",
           "fg_bypass")
# corrected by: 1 delta2, 2 theta2, 3 flow (delta2 / sqrt theta2), 4 power (delta2 sqrt theta2)
_SCALE = {1: lambda de, th: de, 2: lambda de, th: th, 3: lambda de, th: de / math.sqrt(th),
          4: lambda de, th: de * math.sqrt(th)}
# below this N2 (%) both spools are practically at rest (their torques are taken at the floor
# speed): a speed ratio off the tables there is not flagged
REST_PCT = 1.0
_KIND = dict(pw_hp_gas=4, pw_lp_gas=4, w2=3, w21=3, p3=1, t3=2, w36=3, t4=2, t45=2, fg_core=1,
             fg_bypass=1)


# ------------------------------------------------------------------------------------ generation
def generate(eng, progress=None):
    """The tables of a full-range aerothermo engine ``eng`` (its low-speed model and anchor).
    Returns (array [ram, n2c, ratio, qc, output], indices of filled points)."""
    low: SubIdleModel = eng.low
    a = eng.anchor
    n1d, n2d = eng.n1_design_rpm, eng.n2_design_rpm
    shape = (len(RAM), len(N2C_PCT), len(N1_RATIO), len(QC_LBM_S))
    table = np.full(shape + (len(OUTPUTS),), np.nan)
    rec = low.p.inlet_recovery
    de = rec          # the input P2 carries the running engine's inlet loss (EngineInputs)
    scale = np.array([_SCALE[_KIND[k]](de, 1.0) for k in OUTPUTS])
    for i, ram in enumerate(RAM):
        inp = engine_inputs(0.0, P_SL_PSIA * rec, T_SL_DEGR, P_SL_PSIA / ram)
        for j, n2c in enumerate(N2C_PCT):
            n2 = n2c / 100.0 * n2d
            # from the fan's highest speed ratio down, each ratio starting from the last one's
            # solutions (per fuel flow): at a stopped fan the balance converges only from nearby
            beside = [None] * len(QC_LBM_S)
            for k in range(len(N1_RATIO) - 1, -1, -1):
                ratio = N1_RATIO[k]
                n1 = max(ratio * n2c, N2C_PCT[0]) / 100.0 * n1d
                r1, r2 = n1 / a["n1_idle_rpm"], n2 / a["n2_idle_rpm"]
                x = None
                for m, qc in enumerate(QC_LBM_S):
                    guesses = [g for g in (x, beside[m]) if g is not None] + [
                        [r1, min(r1, r2), ram, ram], [r1, min(r1, r2), 1.2 * ram, ram],
                        [0.0, 0.0, ram, ram]]
                    for g in guesses:
                        xs, r, ok = low.solve(g, n1, n2, qc * de, qc > 0.0, None, inp, 0.0,
                                              0.0, iterations=30, eta_fixed=1.0)
                        if ok:
                            break
                    if not ok:
                        x = None
                        continue
                    x = beside[m] = xs
                    table[i, j, k, m] = np.array((
                        r.pw_hpt - r.pw_hpc, r.pw_lpt - r.pw_fan - r.pw_booster, r.w2, r.w21,
                        r.p3, r.t3, r.w36, r.t4, r.t45, r.fg_core, r.fg_bypass)) / scale
            if progress:
                progress(i * len(N2C_PCT) + j + 1, len(RAM) * len(N2C_PCT))
    return _fill(table)


def _fill(table):
    """Unconverged points filled along the speed ratio: linear between the nearest converged
    neighbours, or extrapolated from the two nearest on one side. Where hardly any speed ratio
    converges (a lit burner at a few tenths of a percent N2, fuel that the engine-driven pump
    never delivers there: fullrange.FullRangeEngine.pump_pph), the nearest fuel flow's values at
    the same speeds."""
    filled = []
    x = np.asarray(N1_RATIO)
    empty = []
    for i, j, m in np.ndindex(len(RAM), len(N2C_PCT), len(QC_LBM_S)):
        line = table[i, j, :, m]
        bad = np.isnan(line[:, 0])
        if not bad.any():
            continue
        good = np.flatnonzero(~bad)
        if len(good) < 2:
            empty.append((i, j, m))
            continue
        for k in np.flatnonzero(bad):
            lo, hi = good[good < k], good[good > k]
            a, b = (lo[-1], hi[0]) if len(lo) and len(hi) else \
                ((good[0], good[1]) if not len(lo) else (good[-2], good[-1]))
            f = (x[k] - x[a]) / (x[b] - x[a])
            line[k] = line[a] + f * (line[b] - line[a])
            filled.append((i, j, int(k), m))
    for i, j, m in empty:
        done = [n for n in range(len(QC_LBM_S)) if (i, j, n) not in empty]
        if not done or N2C_PCT[j] >= PUMP_FREE_N2C_PCT:
            raise RuntimeError(f"sub-idle tables: the low-speed gas path does not converge at ram "
                               f"{RAM[i]}, N2c {N2C_PCT[j]} %, qc {QC_LBM_S[m]} for any N1 ratio")
        n = min(done, key=lambda q: abs(q - m))
        for k in range(len(N1_RATIO)):
            if np.isnan(table[i, j, k, m, 0]):
                table[i, j, k, m] = table[i, j, k, n]
                filled.append((i, j, k, m))
    return table, filled


# below this corrected N2 a fuel point that does not converge is held from the nearest fuel flow
# that does (no engine-driven pump delivers there: lowspeed.toml pump_delivers_pct is 5 %)
PUMP_FREE_N2C_PCT = 3.0


def write_toml(path: Path, table, filled, provenance: dict) -> None:
    lines = ["# Sub-idle transfer-function tables (torque integration, AIR4548B 4.5.3.5),",
             "# generated by `python -m plugin tf-generate` from the engine's aerothermo low-speed",
             "# gas path (plugin/tf/subidle_tables.py). Do not edit: regenerate.",
             "# Axes: ram = free-stream total pressure / Pamb, n2c_pct = N2 % / sqrt(theta2),",
             "# n1_ratio = N1 % / N2 %, qc = burnt fuel Wf eta / (delta2 sqrt(theta2)) lbm/s.",
             "# Values (flattened ram-major, then n2c, n1_ratio, qc): pw_*_gas = gas-path net power",
             "# of each spool (turbines less compressors) / (delta2 sqrt(theta2)) Btu/s;",
             "# w* = flow sqrt(theta2) / delta2 lbm/s; p3 / delta2 psia; t* / theta2 degR",
             "# (t45 = EGT); fg_* = gross thrust / delta2 lbf.",
             "# filled: flat indices of points where the gas path did not converge (extrapolated).",
             "",
             "[provenance]"]
    for k, v in provenance.items():
        lines.append(f'{k} = "{v}"')
    shape = table.shape[:4]
    lines += ["", "[axes]", f"ram = {list(RAM)}", f"n2c_pct = {list(N2C_PCT)}",
              f"n1_ratio = {list(N1_RATIO)}", f"qc = {list(QC_LBM_S)}", "",
              "[values]", "filled = [" + ", ".join(
                  str(int(np.ravel_multi_index(f, shape))) for f in filled) + "]"]
    for n, name in enumerate(OUTPUTS):
        lines.append(f"{name} = [" + ", ".join(f"{v:.7g}" for v in table[..., n].ravel()) + "]")
    path.write_text("\n".join(lines) + "\n")


# ------------------------------------------------------------------------------------ loading
class Tables:
    """The loaded tables: axes, the value array [ram, n2c, ratio, qc, output] and the filled
    mask."""

    def __init__(self, axes, values, filled_mask, provenance):
        self.axes = axes
        self.values = values
        self.filled = filled_mask
        self.provenance = provenance


def load_tables(path: Path, expect_sha256: str) -> Tables:
    if not path.is_file():
        raise ConfigError(f"{path}: no sub-idle transfer-function tables; generate them with "
                          f"`python -m plugin tf-generate {path.parent.name}`")
    st = path.stat()
    t = _read_tables(path, st.st_mtime_ns, st.st_size)
    if t.provenance.get("engine_data_sha256") != expect_sha256:
        raise ConfigError(f"{path}: generated from other engine data than {path.parent}'s now; "
                          f"regenerate with `python -m plugin tf-generate {path.parent.name}`")
    return t


@lru_cache(maxsize=8)
def _read_tables(path: Path, mtime_ns: int, size: int) -> Tables:
    """The file parsed and checked (kept per file version: the engines of an aircraft share the
    read-only arrays)."""
    top = open_section(path)
    prov = top.section("provenance")
    provenance = {k: prov.take_str(k) for k in list(prov.data)}
    prov.finish()
    ax = top.section("axes")
    axes = tuple(ax.take_floats(k, min_len=2, increasing=True)
                 for k in ("ram", "n2c_pct", "n1_ratio", "qc"))
    ax.finish()
    shape = tuple(len(a) for a in axes)
    size = int(np.prod(shape))
    vs = top.section("values")
    cols = []
    for name in OUTPUTS:
        v = vs.take_floats(name, min_len=size)
        if len(v) != size or not all(math.isfinite(y) for y in v):
            raise vs.fail(name, f"expected {size} finite values ({' x '.join(map(str, shape))})")
        cols.append(v)
    filled = np.zeros(shape, dtype=bool)
    raw = vs._raw("filled")
    if not isinstance(raw, list) or not all(isinstance(i, int) and 0 <= i < size for i in raw):
        raise vs.fail("filled", f"expected a list of flat indices below {size}")
    filled.ravel()[raw] = True
    vs.finish()
    top.finish()
    values = np.ascontiguousarray(np.array(cols).T.reshape(shape + (len(OUTPUTS),)))
    values.setflags(write=False)
    filled.setflags(write=False)
    return Tables(axes, values, filled, provenance)


# ------------------------------------------------------------------------------------ runtime
@kernel
def locate(axis, v):
    """Cell index and fraction on an axis; clamped (and reported) outside it."""
    n = len(axis)
    i = -1
    while i + 1 < n and axis[i + 1] <= v:
        i += 1
    if i < 0:
        return 0, 0.0, True
    if i >= n - 1:
        return n - 2, 1.0, v > axis[n - 1]
    return i, (v - axis[i]) / (axis[i + 1] - axis[i]), False


@kernel
def lookup(values, cell_filled, a0, a1, a2, a3, ram, n2c, ratio, qc, out):
    """Corrected outputs into out (multilinear in the four axes) and whether the lookup left the
    tables or touched a filled point."""
    i, fi, c0 = locate(a0, ram)
    j, fj, c1 = locate(a1, n2c)
    k, fk, c2 = locate(a2, ratio)
    m, fm, c3 = locate(a3, qc)
    for q in range(values.shape[4]):
        v3 = np.empty((2, 2, 2))
        for b in range(2):
            for c in range(2):
                for d in range(2):
                    lo = values[i, j + b, k + c, m + d, q]
                    v3[b, c, d] = lo + fi * (values[i + 1, j + b, k + c, m + d, q] - lo)
        v2 = np.empty((2, 2))
        for c in range(2):
            for d in range(2):
                v2[c, d] = v3[0, c, d] + fj * (v3[1, c, d] - v3[0, c, d])
        v0 = v2[0, 0] + fk * (v2[1, 0] - v2[0, 0])
        v1 = v2[0, 1] + fk * (v2[1, 1] - v2[0, 1])
        out[q] = v0 + fm * (v1 - v0)
    return c1 or (c2 and n2c > REST_PCT) or c3 or cell_filled[i, j, k, m]


@kernel
def table_solve(values, cell_filled, a0, a1, a2, a3, S, n1d, n2d, eta0, qpc0, n1, n2, wf_lbm_s,
                lit, tm, p2, t2, pamb, v0, offtake_btu_s, starter_btu_s, r):
    """SubIdleTableModel.solve: two passes through the tables (the combustion efficiency and the
    heat soak depend on P3, T3 and the burner flow they give), the non-similar loads added;
    the results into r (SubIdleResult's order). Returns (eta, qpc, off the tables)."""
    b = SK.S_BURNER
    heat, eta_ref, theta_ref, soak = S[b], S[b + 1], S[b + 2], S[b + 5]
    th = t2 / T_SL_DEGR
    de = p2 / P_SL_PSIA
    rth = math.sqrt(th)
    n2c = 100.0 * n2 / n2d / rth
    ratio = (n1 / n1d) / (n2 / n2d)
    ram = p2 / (pamb * S[SK.S_INLET_RECOVERY])      # free-stream total / static
    eta, qpc = eta0, qpc0
    pw_c, fl_c = de * rth, de / rth
    v = np.empty(values.shape[4])
    off = False
    p3 = t3 = w36 = t4 = p3s = 0.0
    for _ in range(2):
        burnt = wf_lbm_s * eta if lit else 0.0
        q_eff = burnt - qpc / heat
        off = lookup(values, cell_filled, a0, a1, a2, a3, ram, n2c, ratio,
                     q_eff / pw_c if q_eff > 0.0 else 0.0, v)
        p3, t3, w36, t4 = v[4] * de, v[5] * th, v[6] * fl_c, v[7] * th
        p3s = p3 if p3 > 1e-3 else 1e-3
        if lit:
            eta = SK.burner_efficiency(eta_ref, theta_ref, SK.burner_theta(p3s, t3, w36))
        qpc = soak * w36 * (0.5 * (t3 + t4) - tm)
    pw_hp_gas, pw_lp_gas, w2, w21 = v[0] * pw_c, v[1] * pw_c, v[2] * fl_c, v[3] * fl_c
    c2, c3 = S[SK.S_HP_LOAD], S[SK.S_HP_LOAD + 1]
    a2_, a3_ = S[SK.S_LP_LOAD], S[SK.S_LP_LOAD + 1]
    pw_hp = pw_hp_gas - n2 * n2 * (c2 + c3 * n2) - SK.friction(S, S[SK.S_HP_FRICTION], n2) \
        - offtake_btu_s + starter_btu_s
    pw_lp = pw_lp_gas - n1 * n1 * (a2_ + a3_ * n1) - SK.friction(S, S[SK.S_LP_FRICTION], n1)
    far = wf_lbm_s / w36 if w36 > 1e-9 else 0.0
    for q in range(SK.N_R):
        r[q] = math.nan               # what the tables do not give
    r[0], r[1], r[2], r[5], r[6], r[7], r[8] = w2, w2 - w21, w21, p3, t3, w36, t4
    r[12], r[16], r[17], r[18] = v[8] * th, w21, v[9] * de, v[10] * de
    r[19], r[20], r[21] = w2 * v0 / G_LBM_FT_PER_LBF_S2, pw_lp, pw_hp
    r[27], r[28], r[29] = qpc, far, SK.burner_theta(p3s, t3, w36) / theta_ref
    r[30] = eta if lit else 0.0
    return eta, qpc, off


class SubIdleTableModel:
    """Drop-in for SubIdleModel in the full-range wrapper: solve() reads the tables instead of
    balancing a gas path. Its unknowns x are (combustion efficiency, heat-soak flux Btu/s) of the
    last step, the start of the two passes."""

    def __init__(self, params, tables: Tables, n1_design_rpm: float, n2_design_rpm: float):
        self.p = params
        self.t = tables
        self.n1d, self.n2d = n1_design_rpm, n2_design_rpm
        self.axes = tuple(list(a) for a in tables.axes)
        self.values = tables.values
        # per table cell (its lower corner), whether any of its 16 corners was filled
        f = tables.filled
        near = np.zeros(tuple(n - 1 for n in f.shape), dtype=bool)
        for c in np.ndindex(2, 2, 2, 2):
            near |= f[c[0]:f.shape[0] - 1 + c[0], c[1]:f.shape[1] - 1 + c[1],
                      c[2]:f.shape[2] - 1 + c[2], c[3]:f.shape[3] - 1 + c[3]]
        self.cell_filled = near
        self.axis_arrays = tuple(np.array(a, dtype=np.float64) for a in tables.axes)
        self.n_x = 2
        self.packed = SK.pack_subidle(params)

    derivatives = SubIdleModel.derivatives

    def _friction(self, q_lbf_ft: float, n_rpm: float) -> float:
        """A shaft's friction power (Btu/s): the gas path's (subidle_kernel.friction)."""
        return SK.friction(self.packed, float(q_lbf_ft), float(n_rpm))

    def x_start(self):
        return (self.p.burner.eta_ref, 0.0)

    def lookup(self, ram, n2c, ratio, qc):
        """Corrected outputs (a numpy row) and whether the lookup left the tables or touched a
        filled point (the kernel lookup)."""
        out = np.empty(self.values.shape[-1])
        off = lookup(self.values, self.cell_filled, *self.axis_arrays, float(ram), float(n2c),
                     float(ratio), float(qc), out)
        return out, bool(off)

    def solve(self, x0, n1, n2, wf_lbm_s, lit, tm, inp: EngineInputs, offtake_btu_s,
              starter_btu_s):
        """The tables' gas path at these speeds, fuel and metal temperature (the kernel
        table_solve): ((eta, qpc) for the next step, the results, not off the tables)."""
        fl = inp.flight
        eta, qpc = x0 if len(x0) == 2 else self.x_start()
        r = np.empty(SK.N_R)
        eta, qpc, off = table_solve(self.values, self.cell_filled, *self.axis_arrays,
                                    self.packed, self.n1d, self.n2d, float(eta), float(qpc),
                                    float(n1), float(n2), float(wf_lbm_s), bool(lit), float(tm),
                                    fl.p2_psia, fl.t2_degR, fl.pamb_psia, fl.v0_ft_s,
                                    float(offtake_btu_s), float(starter_btu_s), r)
        return (eta, qpc), tuple.__new__(SubIdleResult, r.tolist()), not off
