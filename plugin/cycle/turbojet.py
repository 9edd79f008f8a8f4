"""The GEXX single-spool turbojet (AIR4548B Appendix A) assembled from the component library.

One step is the listing's CLM (cycle with the single-pass balance of its use-before-calculated
guesses: compressor operating parameter GH, turbine loss HL41R and turbine-exit pressure ratio P5Q,
each relaxed once per step from the mismatch it caused) followed by the control CNTRL. Shaft speed and
burner metal temperature are integrated explicitly (Eq. 2, Eq. 3); the station-7 volume is substepped.

State, inputs and outputs are immutable values; ``step`` is pure. State and outputs, built every
step, are NamedTuples: as immutable as frozen dataclasses and several times cheaper to build.

Malfunctions (the inputs' Faults): the fuel burnt is the control's command (the state's wf_pph,
CNTRL's integrator) times fuel_scale, capped at fuel_max_pph (the outputs' wf_pph); both shaft
drags (lp_drag_lbf_ft + hp_drag_lbf_ft: one spool) take their power Q omega from the shaft
balance. n1_control_lost does not apply: CNTRL governs the one spool's speed already. Flame and
regime are the full-range wrapper's (fullrange.py, phases.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..config import num, nums
from ..control.fadec import TRUE_SENSED, sensed_vector
from ..control.gexx import GexxControl
from ..interfaces import (NO_FAULTS, TRUE_SENSORS, Capabilities, EngineInputs, Loads,
                          health_vector, limit)
from ..tables import fct
from ..units import S_PER_H, T_SL_DEGR

from .burner import Burner
from .compressor import CompressorMap
from .gas import GasModel
from .nozzle import Nozzle
from .solver import OFF_MAP, newton
from .turbine import TurbineMap
from . import turbojet_kernel as K
from .volume import Volume


@dataclass(frozen=True, slots=True)
class InputRanges:
    pla_min: float = num(0, 200)
    pla_max: float = num(0, 200)
    pla_default: float = num(0, 200)
    p2_min_psia: float = num(0, 1000)
    p2_max_psia: float = num(0, 1000)
    t2_min_degR: float = num(0, 5000)
    t2_max_degR: float = num(0, 5000)
    pamb_min_psia: float = num(0, 1000)
    pamb_max_psia: float = num(0, 1000)
    bleed_min_frac: float = num(0, 1)
    bleed_max_frac: float = num(0, 1)


@dataclass(frozen=True, slots=True)
class Time0Tables:
    pla0: float = num(0, 200)
    dpla: float = num(1e-3, 100)
    wf_over_p2: tuple[float, ...] = nums(min_len=2, lo=0)
    a8_in2: tuple[float, ...] = nums("wf_over_p2", lo=0)
    gh: tuple[float, ...] = nums("wf_over_p2")
    p5q: tuple[float, ...] = nums("wf_over_p2", lo=0)
    hl41r: tuple[float, ...] = nums("wf_over_p2")
    tm_burner_degR: tuple[float, ...] = nums("wf_over_p2", lo=0, hi=5000)


@dataclass(frozen=True, slots=True)
class Scaling:
    """Flow scaling of a validated engine (k = flow factor). See engines/README.md."""
    flow_factor: float = 1.0
    mass_exponent: float = 1.5
    base_engine: str = ""
    mass_factor: float = 1.0     # flow_factor ** mass_exponent (inertia, metal heat capacity)


@dataclass(frozen=True, slots=True)
class GexxParams:
    name: str
    native_dt_s: float
    max_step_s: float
    design_speed_rpm: float
    corrected_speed_gain: float
    ranges: InputRanges
    map_flow_factor: float
    corrected_flow_gain: float
    reynolds_p_gain: float
    reynolds_t2_gain: float
    cool_chargeable_frac: float
    cool_nonchargeable_frac: float
    turbine_gh_relax: float
    turbine_loss_relax: float
    exhaust_loss_coeff: float
    inertia_slug_ft2: float
    accel_const: float
    accessory_c2: float
    accessory_c3: float
    accessory_scale: float
    inlet_recovery: float
    gas: GasModel
    compressor: CompressorMap
    burner: Burner
    turbine: TurbineMap
    volume: Volume
    nozzle: Nozzle
    control: GexxControl
    time0: Time0Tables
    scaling: Scaling = Scaling()
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived: the kernels'

    def __post_init__(self) -> None:
        object.__setattr__(self, "packed", K.pack_gexx(self))


class GexxState(NamedTuple):
    """Engine state at the end of a step (time t).

    n_rpm and tm_burner_degR are the states at t; ndot_rpm_s and qpc_btu_s their derivatives
    evaluated at t, integrated at the start of the next step. The guesses, the station-7 volume
    (already advanced over the next step, as the listing does) and the control commands are what
    the next evaluation uses. ctrl_elapsed_s counts time since the last control update.
    """
    n_rpm: float
    ndot_rpm_s: float
    qpc_btu_s: float         # heat into the burner metal
    gh_guess: float          # GHHG
    hl41r_guess: float       # HL41RG
    p5q_guess: float         # P5QG = P5 / (P2 * W2RM)
    tm_burner_degR: float    # TMPC, burner metal temperature
    w7_lbm_s: float
    h7_btu_lbm: float
    p7_psia: float
    wf_pph: float            # ZWFM, the control's fuel flow demand (metered fuel but for a fault)
    a8_in2: float            # ZA8
    vsv_deg: float           # ZVSV2
    trb_idx: tuple[int, int, int, int, int]
    p3q2: float = 0.0            # P3/P2 of the last evaluation (what the control measures)
    ctrl_elapsed_s: float = 0.0  # time since the last control update
    hold_speed: bool = False     # the next step keeps n_rpm (TIME0 puts the speed back)
    last_out: object = None      # outputs of the last evaluation: held if a step fails


class GexxOutputs(NamedTuple):
    lever: float
    phase: str
    n_rpm: float
    n_pct: float
    ndot_rpm_s: float
    pnrm_pct: float          # corrected speed at which the step's compressor map was read (PNRM2)
    p3q2: float
    wf_pph: float
    a8_in2: float
    vsv_deg: float
    w2_lbm_s: float
    p3_psia: float
    t3_degR: float
    t4_degR: float
    t41_degR: float
    p5_psia: float
    t5_degR: float
    w5_lbm_s: float
    p7_psia: float
    t7_degR: float
    w7_lbm_s: float
    bleed_lbm_s: float
    pw_turbine_btu_s: float
    pw_compressor_btu_s: float
    pw_accessory_btu_s: float
    thrust_gross_lbf: float
    ram_drag_lbf: float
    thrust_lbf: float
    off_map: bool
    starter_engaged: bool = False
    lit: bool = True

    @property
    def egt_degR(self) -> float:
        """EGT is the turbine-exit total temperature T5 (after the non-chargeable cooling mixes)."""
        return self.t5_degR

    @property
    def n1_pct(self) -> float:
        """Single spool: N1 and N2 are both the physical speed in % of design speed."""
        return self.n_pct

    @property
    def n2_pct(self) -> float:
        return self.n_pct

    @property
    def fuel_flow_pph(self) -> float:
        return self.wf_pph

    @property
    def thrust_core_lbf(self) -> float:
        """A turbojet has one stream: all of its net thrust is the core's."""
        return self.thrust_lbf

    thrust_bypass_lbf = 0.0      # no fan stream (a thrust reverser has nothing to turn)
    w_bypass_lbm_s = 0.0

    @property
    def w_core_lbm_s(self) -> float:
        return self.w2_lbm_s


class GexxEngine:
    """GEXX engine model: immutable parameters, explicit state."""

    kind = "gexx-turbojet"
    spools = 1
    capabilities = Capabilities(time0=True)
    extra_columns = ("pnrm_pct", "p3q2", "wf_pph", "a8_in2", "vsv_deg", "n_rpm", "ndot_rpm_s",
                     "p3_psia", "w2_lbm_s", "thrust_gross_lbf", "ram_drag_lbf", "t3_degR",
                     "t4_degR", "t41_degR", "t5_degR", "p5_psia", "t7_degR", "p7_psia",
                     "w7_lbm_s", "bleed_lbm_s", "off_map")

    def __init__(self, params: GexxParams) -> None:
        self.p = params

    @property
    def running_model(self) -> "GexxEngine":
        return self

    # ----------------------------------------------------------------- lever
    @property
    def lever_default(self) -> float:
        return self.p.ranges.pla_default

    @property
    def lever_range(self) -> tuple[float, float]:
        return self.p.ranges.pla_min, self.p.ranges.pla_max

    def lever_from_throttle(self, throttle_norm: float) -> float:
        lo, hi = self.lever_range
        return lo + (hi - lo) * throttle_norm

    def throttle_from_lever(self, lever: float) -> float:
        lo, hi = self.lever_range
        return (lever - lo) / (hi - lo)

    def clamp_inputs(self, inp: EngineInputs) -> tuple[EngineInputs, list[str]]:
        """Inputs limited to the engine's ranges (A.1.3), with one message per limit hit; the
        same object when all are inside (the per-frame path). It takes no shaft offtake: any is
        dropped."""
        r = self.p.ranges
        f, c, ld = inp.flight, inp.command, inp.loads
        if r.pla_min <= c.lever <= r.pla_max and r.p2_min_psia <= f.p2_psia <= r.p2_max_psia \
                and r.t2_min_degR <= f.t2_degR <= r.t2_max_degR \
                and r.pamb_min_psia <= f.pamb_psia <= r.pamb_max_psia \
                and r.bleed_min_frac <= ld.bleed_frac <= r.bleed_max_frac and not ld.offtake_hp:
            return inp, []
        msgs: list[str] = []

        def lim(name: str, v: float, lo: float, hi: float, unit: str) -> float:
            return limit(msgs, name, v, lo, hi, unit)

        lever = lim("pla", c.lever, r.pla_min, r.pla_max, "")
        flight = f._replace(
            p2_psia=lim("p2", f.p2_psia, r.p2_min_psia, r.p2_max_psia, " psia"),
            t2_degR=lim("t2", f.t2_degR, r.t2_min_degR, r.t2_max_degR, " degR"),
            pamb_psia=lim("pamb", f.pamb_psia, r.pamb_min_psia, r.pamb_max_psia, " psia"))
        loads = Loads(lim("bleed", ld.bleed_frac, r.bleed_min_frac, r.bleed_max_frac, ""), 0.0)
        return inp._replace(flight=flight, command=c._replace(lever=lever), loads=loads), msgs

    # ----------------------------------------------------------------- step
    def step(self, s: GexxState, inp: EngineInputs, dt_s: float) -> tuple[GexxState, GexxOutputs]:
        """One engine step from t to t + dt_s: speed and metal temperature are integrated over the
        step with the derivatives evaluated at t, the control (CNTRL) acts at t + dt_s when its
        sample period is due, and the cycle (CLM) is evaluated at t + dt_s with its commands.
        Outputs are all at t + dt_s. At the native step this is the listing's CLM/CNTRL sequence.
        A step longer than max_step_s is split into equal substeps (the control cannot act more
        than once per cycle evaluation, and acting less often than its sample period would make
        results depend on the host's rate)."""
        p = self.p
        try:
            if dt_s > p.max_step_s * (1.0 + 1e-9):
                n_sub = math.ceil(dt_s / p.max_step_s - 1e-9)
                h = dt_s / n_sub
                for _ in range(n_sub):
                    s, out = self._step(s, inp, h)
                return s, out
            return self._step(s, inp, dt_s)
        except OFF_MAP:
            return self._recover(s, inp, dt_s)

    def _recover(self, s: GexxState, inp: EngineInputs, dt_s: float):
        """A step that cannot be evaluated (the guesses ran off the maps after an abrupt change,
        or the inputs admit no flow): restart the use-before-calculated guesses and the volume
        from TIME0's tables at the current speed, fuel and metal temperature; failing that, hold
        the last state. Either way the step is flagged off_map; the model never raises."""
        g = self._guess(inp)
        fresh = s._replace(gh_guess=g.gh_guess, hl41r_guess=g.hl41r_guess,
                           p5q_guess=g.p5q_guess, hold_speed=True)
        try:
            new, out = self._evaluate(s.n_rpm, s.tm_burner_degR, fresh, inp, dt_s, True, True)
        except OFF_MAP:
            return s, s.last_out._replace(off_map=True)
        out = out._replace(off_map=True)
        return new._replace(last_out=out), out

    def _step(self, s: GexxState, inp: EngineInputs, dt_s: float) -> tuple[GexxState, GexxOutputs]:
        """The kernel turbojet_kernel.step: speed and metal temperature integrated, the control
        on its own frame, the cycle at the new time."""
        p = self.p
        fl, fa, sn = inp.flight, inp.faults, inp.sensed
        faulted = fa is not NO_FAULTS
        o = np.empty(K.N_OUT)
        n, tm, wf, a8, vsv, elapsed, nxt, idx, status = K.step(
            p.packed, s.n_rpm, s.ndot_rpm_s, s.qpc_btu_s, s.gh_guess, s.hl41r_guess, s.p5q_guess,
            s.tm_burner_degR, s.w7_lbm_s, s.h7_btu_lbm, s.p7_psia, s.wf_pph, s.a8_in2,
            s.vsv_deg, s.trb_idx, s.p3q2, s.ctrl_elapsed_s, s.hold_speed,
            float(inp.command.lever), fl.p2_psia, fl.t2_degR, fl.pamb_psia, fl.v0_ft_s,
            inp.loads.bleed_frac, health_vector(inp.health),
            TRUE_SENSED if sn is TRUE_SENSORS else sensed_vector(sn), sn is TRUE_SENSORS,
            faulted, fa.fuel_scale, fa.fuel_max_pph, fa.lp_drag_lbf_ft + fa.hp_drag_lbf_ft,
            dt_s, o)
        if status:
            raise ValueError(f"{p.name}: the cycle left its maps")
        return self._made(n, tm, wf, a8, vsv, elapsed, nxt, idx, o, inp.command.lever)

    def _control(self, s: GexxState, inp: EngineInputs, ctrl_dt_s: float,
                 n_rpm: float) -> tuple[float, float, float]:
        """CNTRL over its sample period ctrl_dt_s at speed n_rpm (the kernel
        turbojet_kernel.control): (fuel pph, A8, VSV)."""
        f, sn = inp.flight, inp.sensed
        return K.control(self.p.packed, float(inp.command.lever), float(ctrl_dt_s), float(n_rpm),
                         float(s.ndot_rpm_s), float(f.t2_degR), float(f.p2_psia), float(s.p3q2),
                         float(s.wf_pph), float(s.a8_in2),
                         TRUE_SENSED if sn is TRUE_SENSORS else sensed_vector(sn),
                         sn is TRUE_SENSORS)

    @staticmethod
    def _made(n, tm, wf, a8, vsv, elapsed, nxt, idx, o, lever):
        """The state and outputs of a kernel's evaluation."""
        vals = o.tolist()
        out = tuple.__new__(GexxOutputs, (lever, "run", *vals[:-1], vals[-1] != 0.0, False,
                                          True))
        ndot, qpc, gh, hl41r, p5q, w7, h7, p7, p3q2 = nxt
        new = tuple.__new__(GexxState, (n, ndot, qpc, gh, hl41r, p5q, tm, w7, h7, p7, wf, a8, vsv,
                                        idx, p3q2, elapsed, False, out))
        return new, out

    def _evaluate(self, xnh: float, tm: float, s: GexxState, inp: EngineInputs, dt_s: float,
                  init_volume: bool, bisect: bool, cmd: tuple[float, float, float] | None = None,
                  ctrl_elapsed_s: float | None = None) -> tuple[GexxState, GexxOutputs]:
        """The cycle at speed xnh and metal temperature tm with the guesses and volume of s and
        the commands cmd = (fuel pph, A8, VSV), s's own by default: derivatives, next guesses, the
        volume advanced over dt_s, and the outputs (the kernel turbojet_kernel.evaluate). Off
        every map: ValueError."""
        wf_pph, a8_in2, vsv_deg = (s.wf_pph, s.a8_in2, s.vsv_deg) if cmd is None else cmd
        if ctrl_elapsed_s is None:
            ctrl_elapsed_s = s.ctrl_elapsed_s
        p = self.p
        fl, fa = inp.flight, inp.faults
        o = np.empty(K.N_OUT)
        nxt, idx, status = K.evaluate(
            p.packed, float(xnh), float(tm), float(s.gh_guess), float(s.hl41r_guess),
            float(s.p5q_guess), float(s.w7_lbm_s), float(s.h7_btu_lbm), float(s.p7_psia),
            tuple(int(i) for i in s.trb_idx), float(wf_pph), float(a8_in2), float(vsv_deg),
            float(fl.p2_psia), float(fl.t2_degR), float(fl.pamb_psia), float(fl.v0_ft_s),
            float(inp.loads.bleed_frac), health_vector(inp.health), fa is not NO_FAULTS,
            fa.fuel_scale, fa.fuel_max_pph, fa.lp_drag_lbf_ft + fa.hp_drag_lbf_ft, float(dt_s),
            bool(init_volume), bool(bisect), o)
        if status:
            raise ValueError(f"{p.name}: the cycle left its maps")
        return self._made(float(xnh), float(tm), float(wf_pph), float(a8_in2), float(vsv_deg),
                          float(ctrl_elapsed_s), nxt, idx, o, inp.command.lever)

    # ----------------------------------------------------------------- initialization
    def _guess(self, inp: EngineInputs) -> GexxState:
        """TIME0's table guesses at this lever (corrected for the engine-face condition)."""
        p, t = self.p, self.p.time0
        k = p.scaling.flow_factor
        pla = inp.command.lever
        fl = inp.flight
        theta = fl.t2_degR / T_SL_DEGR

        def tab(ys: tuple[float, ...]) -> float:
            return fct(pla, t.pla0, t.dpla, ys)

        return GexxState(
            n_rpm=pla * math.sqrt(fl.t2_degR) / p.corrected_speed_gain, ndot_rpm_s=0.0,
            qpc_btu_s=0.0, gh_guess=tab(t.gh), hl41r_guess=tab(t.hl41r), p5q_guess=tab(t.p5q),
            tm_burner_degR=tab(t.tm_burner_degR) * theta, w7_lbm_s=0.0, h7_btu_lbm=0.0,
            p7_psia=0.0, wf_pph=k * fl.p2_psia * tab(t.wf_over_p2) * math.sqrt(theta),
            a8_in2=k * tab(t.a8_in2), vsv_deg=p.compressor.nominal_vsv_deg(pla),
            trb_idx=(0, 0, 0, 0, 0))

    def time0_state(self, inp: EngineInputs) -> tuple[GexxState, GexxOutputs]:
        """The seed's own zero-time balance (TIME0): table guesses valid at sea-level static, one
        cycle pass with the speed held, one control pass. Kept to reproduce Table A3; use
        ``initial_state`` for a converged steady state anywhere."""
        p = self.p
        t = p.time0
        pla = inp.command.lever
        s = self._guess(inp)._replace(
                    tm_burner_degR=fct(pla, t.pla0, t.dpla, t.tm_burner_degR),
                    wf_pph=p.scaling.flow_factor * inp.flight.p2_psia
                    * fct(pla, t.pla0, t.dpla, t.wf_over_p2))
        n_hold = s.n_rpm
        dt = p.native_dt_s
        new, out = self._evaluate(n_hold, s.tm_burner_degR, s, inp, dt, True, True)
        for _ in range(100):
            ndot_prev = new.ndot_rpm_s
            if abs(ndot_prev) < 1.0:       # |XNHDOT - 0| < 1: converged on its first pass
                break
            # another pass: the listing integrates the metal temperature, holds the speed and
            # runs the control before evaluating again
            tm = new.tm_burner_degR + new.qpc_btu_s * dt * p.burner.soak_metal_gain \
                / p.scaling.mass_factor
            new, out = self._evaluate(n_hold, tm, new, inp, dt, False, True,
                                      self._control(new, inp, dt, n_hold))
            if abs(new.ndot_rpm_s - ndot_prev) < 1.0:
                break
        else:
            raise RuntimeError("TIME0 zero-time balance not achieved after 100 iterations")
        # TIME0 puts the speed back; its control pass is the first thing the next step does
        # (ctrl_elapsed_s = 0 makes it due after one native step).
        return new._replace(hold_speed=True, ctrl_elapsed_s=0.0), out

    def _state_of(self, x, t2_degR: float) -> GexxState:
        p = self.p
        x = [float(v) for v in x]        # Python floats on the hot path, not numpy scalars
        pnrm = x[0] * p.corrected_speed_gain / math.sqrt(t2_degR)
        return GexxState(n_rpm=x[0], ndot_rpm_s=0.0, qpc_btu_s=0.0, gh_guess=x[1],
                         hl41r_guess=x[2], p5q_guess=x[3], tm_burner_degR=x[4], w7_lbm_s=x[5],
                         h7_btu_lbm=x[6], p7_psia=x[7], wf_pph=x[8], a8_in2=x[9],
                         vsv_deg=p.compressor.nominal_vsv_deg(pnrm), trb_idx=(0, 0, 0, 0, 0))

    def _residuals(self, x, inp: EngineInputs, fixed: dict[int, float]):
        """Steady-state residuals: every state stationary under one step, both loops nulled."""
        p = self.p
        dt = p.native_dt_s
        s = self._state_of(x, inp.flight.t2_degR)
        try:
            new, out = self._evaluate(s.n_rpm, s.tm_burner_degR, s, inp, dt, False, True)
        except OFF_MAP:
            return np.full(len(x), np.inf), None     # off every map: the line search backs off
        pnrm = out.pnrm_pct
        e_n, e_pr = p.control.errors(inp.command.lever, pnrm, new.n_rpm, new.ndot_rpm_s,
                                     out.p3_psia / inp.flight.p2_psia)
        r = [new.ndot_rpm_s / 100.0,
             (new.gh_guess - s.gh_guess),
             (new.hl41r_guess - s.hl41r_guess) * 100.0,
             (new.p5q_guess - s.p5q_guess) / s.p5q_guess,
             new.qpc_btu_s / out.w2_lbm_s / x[4],
             (new.w7_lbm_s - s.w7_lbm_s) / s.w7_lbm_s,
             (new.h7_btu_lbm - s.h7_btu_lbm) / s.h7_btu_lbm,
             (new.p7_psia - s.p7_psia) / s.p7_psia,
             e_n + e_pr, e_n - e_pr]
        for i, v in fixed.items():
            r[i] = (x[i] - v) / v
        return np.array(r), out

    def initial_state(self, inp: EngineInputs, *, running: bool = True,
                      tol: float = 1e-10) -> tuple[GexxState, GexxOutputs]:
        with np.errstate(all="ignore"):          # trial points off the maps are rejected anyway
            return self._initial_state(inp, running, tol)

    def _initial_state(self, inp: EngineInputs, running: bool,
                       tol: float) -> tuple[GexxState, GexxOutputs]:
        """Steady state at this flight condition and lever, solved directly (Newton on the
        stationarity of one step; no marching in time). Actuator limits are honoured: if the fuel
        or nozzle loop cannot null its error inside its limits, it rests on the limit."""
        if not running:
            raise ValueError(f"{self.p.name}: an engine at rest needs the sub-idle regimes, "
                             "which this model does not have yet")
        p = self.p
        g = self._guess(inp)
        # volume at the turbine-exit state of the guess, nozzle area that passes its flow
        _, o = self._evaluate(g.n_rpm, g.tm_burner_degR, g, inp, 0.0, True, True)
        a8 = p.nozzle.area_for_flow(o.w7_lbm_s, o.t7_degR, o.p7_psia, inp.flight.pamb_psia) \
            / inp.health.core_nozzle_area
        h7 = p.gas.h_products(o.t5_degR, o.wf_pph / S_PER_H / (o.w5_lbm_s - o.wf_pph / S_PER_H))
        x = np.array([g.n_rpm, g.gh_guess, g.hl41r_guess, g.p5q_guess, g.tm_burner_degR,
                      o.w7_lbm_s, h7, o.p7_psia, g.wf_pph, a8])
        c = p.control
        limits = {8: (c.fuel_min_pph, c.fuel_max_pph), 9: (c.a8_min_in2, c.a8_max_in2)}
        fixed: dict[int, float] = {}
        for _ in range(3):
            x = self._newton(x, inp, fixed, tol)
            moved = False
            for i, (lo, hi) in limits.items():
                if i not in fixed and not (lo <= x[i] <= hi):
                    fixed[i] = lo if x[i] < lo else hi
                    x[i] = fixed[i]
                    moved = True
            if not moved:
                break
        s = self._state_of(x, inp.flight.t2_degR)
        new, out = self._evaluate(s.n_rpm, s.tm_burner_degR, s, inp, p.native_dt_s, False, True)
        s = s._replace(trb_idx=new.trb_idx, ndot_rpm_s=new.ndot_rpm_s, qpc_btu_s=new.qpc_btu_s,
                    p3q2=new.p3q2, ctrl_elapsed_s=0.0, last_out=out)
        return s, out

    def _newton(self, x, inp: EngineInputs, fixed: dict[int, float], tol: float):
        positive = [0, 3, 4, 5, 6, 7, 8, 9]       # speed, P5Q, temperatures, flows, P, WF, A8
        try:
            return newton(lambda z: self._residuals(z, inp, fixed)[0], x, tol, accept=1e-6,
                          admissible=lambda z: bool(np.all(z[positive] > 0)))
        except RuntimeError as exc:
            raise RuntimeError(f"{self.p.name}: {exc} at {inp.describe()}") from None
