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
from bisect import bisect_right
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..config import ConfigError, open_section
from ..interfaces import EngineInputs, engine_inputs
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
def _locate(axis, v):
    """Cell index and fraction on an axis; clamped (and reported) outside it."""
    n = len(axis)
    i = bisect_right(axis, v) - 1
    if i < 0:
        return 0, 0.0, True
    if i >= n - 1:
        return n - 2, 1.0, v > axis[-1]
    return i, (v - axis[i]) / (axis[i + 1] - axis[i]), False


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
        self.cell_filled = near.tolist()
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
        filled point."""
        ax = self.axes
        i, fi, c0 = _locate(ax[0], ram)
        j, fj, c1 = _locate(ax[1], n2c)
        k, fk, c2 = _locate(ax[2], ratio)
        m, fm, c3 = _locate(ax[3], qc)
        cell = self.values[i:i + 2, j:j + 2, k:k + 2, m:m + 2]
        v = cell[0] + fi * (cell[1] - cell[0])
        v = v[0] + fj * (v[1] - v[0])
        v = v[0] + fk * (v[1] - v[0])
        v = v[0] + fm * (v[1] - v[0])
        off = c1 or (c2 and n2c > REST_PCT) or c3 or self.cell_filled[i][j][k][m]
        return v, off

    def solve(self, x0, n1, n2, wf_lbm_s, lit, tm, inp: EngineInputs, offtake_btu_s,
              starter_btu_s):
        p = self.p
        b = p.burner
        fl = inp.flight
        th = fl.t2_degR / T_SL_DEGR
        de = fl.p2_psia / P_SL_PSIA
        rth = math.sqrt(th)
        n2c = 100.0 * n2 / self.n2d / rth
        ratio = (n1 / self.n1d) / (n2 / self.n2d)
        ram = fl.p2_psia / (fl.pamb_psia * p.inlet_recovery)     # free-stream total / static
        eta, qpc = x0 if len(x0) == 2 else self.x_start()
        pw_c, fl_c = de * rth, de / rth
        for _ in range(2):
            burnt = wf_lbm_s * eta if lit else 0.0
            q_eff = burnt - qpc / b.heat_btu_lbm
            v, off = self.lookup(ram, n2c, ratio, q_eff / pw_c if q_eff > 0.0 else 0.0)
            p3, t3, w36, t4 = v[4] * de, v[5] * th, v[6] * fl_c, v[7] * th
            p3s = p3 if p3 > 1e-3 else 1e-3
            eta = b.efficiency(p3s, t3, w36) if lit else eta
            qpc = b.soak_h_gain * w36 * (0.5 * (t3 + t4) - tm)
        pw_hp_gas, pw_lp_gas, w2, w21 = v[0] * pw_c, v[1] * pw_c, v[2] * fl_c, v[3] * fl_c
        c2, c3 = p.hp_load
        a2, a3 = p.lp_load
        pw_hp = pw_hp_gas - n2 * n2 * (c2 + c3 * n2) - self._friction(p.hp_friction_lbf_ft, n2) \
            - offtake_btu_s + starter_btu_s
        pw_lp = pw_lp_gas - n1 * n1 * (a2 + a3 * n1) - self._friction(p.lp_friction_lbf_ft, n1)
        w13 = w2 - w21
        far = wf_lbm_s / w36 if w36 > 1e-9 else 0.0
        nan = math.nan
        r = SubIdleResult(w2, w13, w21, nan, nan, p3, t3, w36, t4, nan, nan, nan, v[8] * th, nan,
                          nan, nan, w21, v[9] * de, v[10] * de,
                          w2 * fl.v0_ft_s / G_LBM_FT_PER_LBF_S2, pw_lp, pw_hp, nan, nan, nan,
                          nan, nan, qpc, far, b.theta(p3s, t3, w36) / b.theta_ref,
                          eta if lit else 0.0)
        return (eta, qpc), r, not off
