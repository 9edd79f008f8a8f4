"""One engine through every regime: at rest, cranking, light-off, start, running, windmilling,
running down and relighting.

The running engine (idle and above) is the full aerothermo model (GEXX or the turbofan) or the
transfer-function model (its adapter lives in plugin/tf/fullrange.py); below idle a low-speed
model takes over: the gas path of ``subidle.py`` by default, anchored on the full model's own
ground-idle steady state. Both share the physical states that cross the hand-over: spool speeds,
burner metal temperature, fuel flow. Every change of regime, phase, flame and starter engagement is
decided by one function, ``phases.transitions``; the outputs the cockpit sees (thrust, EGT) are
blended across a hand-over so that nothing jumps.

Malfunctions (the inputs' Faults record) act in both regimes: the fuel delivered is the control's
or the start schedule's command times ``fuel_scale``, capped at ``fuel_max_pph`` (the controls keep
their own command: a metering error they cannot see); ``start_fuel_scale`` multiplies the start
schedule's Wf/P3; the shaft drags add to the friction torques; flame and spark are the
transitions'. A running engine with faults whose step cannot be balanced (a seizing spool far
below the full model's maps) goes down to the low-speed regime.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from ..config import load, num, nums, open_section
from ..interfaces import NO_FAULTS, EngineInputs, engine_inputs, with_lever
from ..tables import fct
from ..units import (BTU_S_PER_HP, G_LBM_FT_PER_LBF_S2, J_FT_LBF_PER_BTU, P_SL_PSIA, S_PER_H,
                     T_SL_DEGR, degC_to_degR)
from .gas import STATION_EXIT
from .phases import FULL, LOW, RUNNING, PhaseLimits, transitions
from .subidle import (BurnerChar, CompressorChar, NozzleChar, SubIdleModel, SubIdleParams,
                      TurbineChar, RAD_S_PER_RPM, starter_power_btu_s)
from .turbofan import TurbofanOutputs
from .turbojet import GexxOutputs

START_AIR_MAX_PSIA = 200.0       # start-air duct pressures accepted (clamped outside)
RETRY_HANDUP_S = 2.0             # a failed hand-up to the full model is tried again after this
N1_MIN_FRAC_OF_IDLE = 0.5        # the full model runs with N1 at least this fraction of ground idle


# ------------------------------------------------------------------------------------ data
@dataclass(frozen=True, slots=True)
class CharData:
    euler_slope: float = num(0.0, 5.0)
    loss_curvature: float = num(0.0, 50.0)


@dataclass(frozen=True, slots=True)
class BurnerLimits:
    eta_ref: float = num(0.5, 0.9999)
    far_lightoff_lean: float = num(0.0, 0.2)
    far_lightoff_rich: float = num(0.0, 0.5)
    far_blowout_lean: float = num(0.0, 0.2)
    far_blowout_rich: float = num(0.0, 0.5)
    theta_lightoff_min: float = num(0.0, 10.0)
    theta_blowout_min: float = num(0.0, 10.0)
    lightoff_delay_s: float = num(0.0, 30.0)


@dataclass(frozen=True, slots=True)
class ShaftData:
    hp_friction_lbf_ft: float = num(0.0, 1e5)
    lp_friction_lbf_ft: float = num(0.0, 1e5)
    friction_speed_pct: float = num(0.01, 50.0)
    speed_floor_pct: float = num(0.01, 5.0)
    offtake_online_pct_of_idle: tuple[float, ...] = nums(2, lo=0.0, hi=150.0)


@dataclass(frozen=True, slots=True)
class StarterData:
    stall_torque_lbf_ft: float = num(0.0, 1e5)
    free_speed_pct: float = num(1.0, 150.0)
    ref_supply_psia: float = num(1.0, 200.0)
    normal_supply_psia: float = num(1.0, 200.0)
    cutout_pct: float = num(1.0, 100.0)


@dataclass(frozen=True, slots=True)
class StartFuel:
    ru_n2c0_pct: float = num(0.0, 100.0)
    ru_dn2c_pct: float = num(0.1, 100.0)
    ru_start: tuple[float, ...] = nums(min_len=2, lo=0.0, hi=1000.0)
    wf_min_pph: float = num(0.0, 1e5)
    governor_gain: float = num(0.0, 1000.0)
    pump_delivers_pct: float = num(0.0, 50.0)


@dataclass(frozen=True, slots=True)
class Handover:
    up_frac_of_idle: float = num(0.5, 1.0)
    down_frac_of_idle: float = num(0.3, 1.0)
    blend_tau_s: float = num(0.0, 10.0)


@dataclass(frozen=True, slots=True)
class LowSpeedData:
    hpc: CharData
    fan: CharData | None
    booster: CharData | None
    burner: BurnerLimits
    shafts: ShaftData
    starter: StarterData
    start_fuel: StartFuel
    handover: Handover
    start_egt_limit_degR: float


def load_lowspeed(path: Path, turbofan: bool) -> LowSpeedData:
    top = open_section(path)
    ch = top.section("characteristics")
    hpc = load(CharData, ch.section("hpc"))
    fan = load(CharData, ch.section("fan")) if turbofan else None
    booster = load(CharData, ch.section("booster")) if turbofan else None
    ch.finish()
    bl = load(BurnerLimits, top.section("burner"))
    if not bl.far_blowout_lean <= bl.far_lightoff_lean < bl.far_lightoff_rich \
            <= bl.far_blowout_rich:
        raise top.fail("burner", "needs far_blowout_lean <= far_lightoff_lean < far_lightoff_rich"
                       " <= far_blowout_rich (a flame holds where it can be lit)")
    st = load(StarterData, top.section("starter"))
    lim = top.section("limits")
    egt = lim.take_float("start_egt_limit_degC", 100.0, 2000.0)
    lim.finish()
    data = LowSpeedData(hpc, fan, booster, bl, load(ShaftData, top.section("shafts")), st,
                        load(StartFuel, top.section("start_fuel")),
                        load(Handover, top.section("handover")), degC_to_degR(egt))
    top.finish()
    return data


# ------------------------------------------------------------------------------------ state
class FullRangeState(NamedTuple):
    regime: int                 # LOW or FULL
    full: object                # full model's state (FULL), else None
    x: tuple                    # low-speed gas-path unknowns
    n1_rpm: float
    n2_rpm: float
    n1dot_rpm_s: float
    n2dot_rpm_s: float
    tm_burner_degR: float
    qpc_btu_s: float
    lit: bool
    starter_engaged: bool
    cutout_latched: bool        # the starter cut out: it re-arms when its switch is released
    ignite_s: float             # how long the light-off conditions have held
    wf_pph: float
    p3_psia: float
    w36_lbm_s: float
    theta_rel: float
    blend: tuple                # (thrust offset lbf, EGT offset degR, age s) or () when none
    blend_from: tuple           # outputs of the other model at a hand-over, waiting to be blended
    retry_s: float              # time until a failed hand-up is tried again
    last_out: object = None     # last field (step() rebuilds the state by position)


# ------------------------------------------------------------------------------------ engine
class FullRangeEngine:
    """The full-envelope engine model: a full model above idle, a low-speed model below, one set
    of transitions. Satisfies the engine-model interface.

    low_model: the low-speed model's factory, called with this engine once its low-speed
    parameters, anchor and design speeds are set (the transfer-function model's tables, plugin/tf);
    the gas path (subidle.SubIdleModel) by default."""

    def __init__(self, full, data: LowSpeedData, adapter, low_model=None) -> None:
        self.full = full
        self.running_model = full
        self.data = data
        self.ad = adapter
        self.p = full.p
        self.kind = full.kind
        self.spools = full.spools
        self.capabilities = full.capabilities._replace(low_speed=True, model_switch=True)
        self.extra_columns = tuple(full.extra_columns) + ("starter_engaged", "lit")
        # a flow-scaled engine: starter and friction torques scale with its loads (flow), metal
        # heat capacity and inertia with its mass (plugin/scaling.py)
        self.load_factor = adapter.flow_factor(full)
        self.low_params, self.anchor = adapter.anchor(full, data, adapter.mass_factor(full))
        self.n1_design_rpm, self.n2_design_rpm = adapter.design_speeds(full)
        # the full model's fan maps need a turning fan: below N1_MIN_FRAC_OF_IDLE of ground idle
        # N1 (a seized LP spool) the engine stays in, or goes down to, the low-speed regime
        n1_min = N1_MIN_FRAC_OF_IDLE * self.anchor["n1_idle_rpm"] if self.low_params.turbofan \
            else 0.0
        self._limits = PhaseLimits(data.burner, data.starter.cutout_pct, self.n2_design_rpm,
                                   n1_min)
        # the N2 below which the full model is left, when it does not depend on the inlet
        # temperature (turbofans: the EEC's physical minimum N2)
        self._n2_down_rpm = data.handover.down_frac_of_idle * adapter.idle_n2_rpm(self, None) \
            if adapter.idle_fixed else None
        self.low = SubIdleModel(self.low_params) if low_model is None else low_model(self)
        # the engine-driven fuel pump (HP gearbox): its delivery at design N2 is the control's
        # maximum fuel flow (pump_pph: nothing below pump_delivers_pct, in proportion above)
        self._wf_pump_pph = adapter.wf_max_pph(full)
        if data.starter.cutout_pct >= 100.0 * self.anchor["n2_idle_rpm"] / self.n2_design_rpm:
            raise ValueError(f"{full.p.name}: starter cut-out {data.starter.cutout_pct} % is not "
                             "below ground idle")

    # ------------------------------------------------------------- the interface of the full model
    lever_default = property(lambda self: self.full.lever_default)
    lever_range = property(lambda self: self.full.lever_range)

    def lever_from_throttle(self, t):
        return self.full.lever_from_throttle(t)

    def throttle_from_lever(self, lever):
        return self.full.throttle_from_lever(lever)

    def clamp_inputs(self, inp: EngineInputs):
        out, msgs = self.full.clamp_inputs(inp)
        sa = inp.supply.start_air_psia
        if sa is None or 0.0 <= sa <= START_AIR_MAX_PSIA:
            return out, msgs
        sa_new = min(max(sa, 0.0), START_AIR_MAX_PSIA)
        msgs.append(f"start_air_psia = {sa:g} is outside 0..{START_AIR_MAX_PSIA:g} psia; set to "
                    f"{sa_new:g}")
        return out._replace(supply=out.supply._replace(start_air_psia=sa_new)), msgs

    def time0_state(self, inp: EngineInputs):
        """The seed's TIME0 balance (capabilities.time0: the GEXX model)."""
        if not self.capabilities.time0:
            raise TypeError(f"{self.p.name}: {self.kind} engines have no TIME0 balance (the "
                            "seed's GEXX turbojet only); use initial_state")
        s, out = self.full.time0_state(inp)
        return self._wrap_full(s, out), out

    # ------------------------------------------------------------- initial states
    def initial_state(self, inp: EngineInputs, *, running: bool = True, **kw):
        if running:
            s, out = self.full.initial_state(inp, **kw)
            return self._wrap_full(s, out), out
        return self._at_rest(inp)

    def _wrap_full(self, s, out) -> FullRangeState:
        n1, n2 = self.ad.speeds(s)
        return FullRangeState(FULL, s, tuple(self.ad.x_from_full(self, out, inp=None)), n1, n2,
                              0.0, 0.0, self.ad.metal(s), 0.0, True, False, False, 0.0,
                              out.wf_pph, out.p3_psia, 0.0, 1.0, (), (), 0.0, out)

    def _at_rest(self, inp: EngineInputs):
        """Engine at rest, soaked at the engine-face temperature, no flame, fuel off."""
        x = self._x_rest(inp)
        f = inp.flight
        s = FullRangeState(LOW, None, tuple(x), 0.0, 0.0, 0.0, 0.0, f.t2_degR, 0.0, False,
                           False, False, 0.0, 0.0, f.p2_psia, 0.0, 0.0, (), (), 0.0)
        return self._low_step(s, inp, 0.0)

    def _x_rest(self, inp: EngineInputs):
        pr = inp.flight.p2_psia / inp.flight.pamb_psia
        if self.low_params.turbofan:
            return [0.0, 0.0, pr, pr]
        return [0.0, pr]

    # ------------------------------------------------------------- model switch
    def continue_from(self, s: FullRangeState, src: "FullRangeEngine",
                      inp: EngineInputs) -> FullRangeState:
        """This engine's state continuing the state s of src, the other model of the same engine
        (capabilities.model_switch): the same speeds, metal temperature, fuel, flame and starter;
        the outputs blended from src's last ones. May raise (RuntimeError, ValueError...) where
        this model cannot be balanced there."""
        o = s.last_out
        if s.regime != FULL:         # below idle: the same speeds, flame, starter; this gas path
            return s._replace(full=None, x=tuple(self._low_x_from(s, inp)),
                              blend=(), blend_from=(o.thrust_lbf, o.egt_degR))
        n1, n2 = src.ad.speeds(s.full)
        carry = s._replace(n1_rpm=n1, n2_rpm=n2, tm_burner_degR=src.ad.metal(s.full),
                           wf_pph=o.wf_pph, p3_psia=o.p3_psia, n1dot_rpm_s=o.n1dot_rpm_s,
                           n2dot_rpm_s=o.n2dot_rpm_s)
        fs = self.ad.full_state(self, inp, carry)
        return s._replace(full=fs, blend=(), blend_from=(o.thrust_lbf, o.egt_degR))

    # ------------------------------------------------------------- step
    def step(self, s: FullRangeState, inp: EngineInputs, dt_s: float):
        if s.regime == FULL:
            # the running engine's own state carries speeds, metal temperature and fuel; the
            # wrapper's copies are brought up to date only when it hands down (_to_low)
            n2_down = self._n2_down_rpm if self._n2_down_rpm is not None else \
                self.data.handover.down_frac_of_idle * self.ad.idle_n2_rpm(self, inp)
            if inp.faults is NO_FAULTS:
                ph = transitions(self._limits, s, inp, self.ad.n2(s.full), n2_down, 0.0, 0.0,
                                 dt_s)
            else:
                return self._full_step_faulted(s, inp, n2_down, dt_s)
            if ph is not RUNNING:
                return self._low_step(self._to_low(s, inp, ph), inp, dt_s)
            fs, out = self.full.step(s.full, inp, dt_s)
            if s.blend or s.blend_from:
                blend, out = self._blend(s, out, dt_s)
                return s._replace(full=fs, blend=blend, blend_from=(), last_out=out), out
            # s._replace(full=fs, last_out=out), built directly: this is the per-frame path
            return tuple.__new__(FullRangeState, (FULL, fs) + s[2:-1] + (out,)), out
        return self._low_step(s, inp, dt_s)

    def _full_step_faulted(self, s: FullRangeState, inp: EngineInputs, n2_down: float,
                           dt_s: float):
        """The running engine's step under faults: the transitions with both speeds; a step
        that the full model cannot balance (off its maps, held where it was) with a spool below
        its ground-idle speed, or with a drag torque on a spool (a seizing spool), hands the
        engine down to the low-speed regime, which runs anywhere."""
        n1, n2 = self.ad.speeds(s.full)
        ph = transitions(self._limits, s, inp, n2, n2_down, 0.0, 0.0, dt_s, n1)
        if ph is not RUNNING:
            return self._low_step(self._to_low(s, inp, ph), inp, dt_s)
        fs, out = self.full.step(s.full, inp, dt_s)
        a = self.anchor
        fa = inp.faults
        if out.off_map and self.ad.speeds(fs) == (n1, n2) and (
                n2 < a["n2_idle_rpm"] or n1 < a["n1_idle_rpm"]
                or fa.lp_drag_lbf_ft > 0.0 or fa.hp_drag_lbf_ft > 0.0):
            # the full model cannot go on from here (no N2 is enough for it, or a seizing
            # spool's drag leaves it no balance even above idle: held, it would never slow)
            ph = transitions(self._limits, s, inp, n2, math.inf, 0.0, 0.0, dt_s, n1)
            return self._low_step(self._to_low(s, inp, ph), inp, dt_s)
        if s.blend or s.blend_from:
            blend, out = self._blend(s, out, dt_s)
            return s._replace(full=fs, blend=blend, blend_from=(), last_out=out), out
        return s._replace(full=fs, last_out=out), out

    def _to_low(self, s: FullRangeState, inp: EngineInputs, ph) -> FullRangeState:
        """The low-speed regime's state from the running engine's: the same speeds, their rates,
        metal temperature and heat flux; the gas-path unknowns from its last flows; flame and
        starter as the transitions (ph) leave them."""
        out = s.last_out
        fs = s.full
        n1, n2 = self.ad.speeds(fs)
        if hasattr(out, "w2_lbm_s"):             # this model's own last outputs
            x = tuple(self.ad.x_from_full(self, out, inp))
            n1dot, n2dot, w36 = self.ad.n1dot(out), self.ad.n2dot(out), self.ad.w36(self, out, inp)
        else:
            # the other model's (a TF engine switched here in this frame, for a fault that
            # hands it down at once): the gas path's similarity guesses from the speeds
            x = tuple(self._fresh_guesses(s._replace(x=self._x_rest(inp)), inp, n1, n2)[1])
            n1dot, n2dot, w36 = out.n1dot_rpm_s, out.n2dot_rpm_s, s.w36_lbm_s
        return s._replace(regime=LOW, full=None, x=x,
                          n1_rpm=n1, n2_rpm=n2, n1dot_rpm_s=n1dot,
                          n2dot_rpm_s=n2dot, tm_burner_degR=self.ad.metal(fs),
                          qpc_btu_s=self.ad.qpc(fs), lit=ph.lit,
                          starter_engaged=ph.starter_engaged, cutout_latched=ph.cutout_latched,
                          ignite_s=ph.ignite_s, wf_pph=out.wf_pph, p3_psia=out.p3_psia,
                          w36_lbm_s=w36, theta_rel=1.0, blend=(),
                          blend_from=(out.thrust_lbf, out.egt_degR))

    def _blend(self, s: FullRangeState, out, dt_s: float):
        """Outputs of the model now in use, with the difference to the other model's last outputs
        at the hand-over decaying over blend_tau_s."""
        tau = self.data.handover.blend_tau_s
        if s.blend_from:
            blend = (s.blend_from[0] - out.thrust_lbf, s.blend_from[1] - out.egt_degR, 0.0)
        elif s.blend:
            blend = (s.blend[0], s.blend[1], s.blend[2] + dt_s)
        else:
            return (), out
        f = math.exp(-blend[2] / tau) if tau > 0.0 else 0.0
        if f < 1e-4:
            return (), out
        return blend, self.ad.offset(out, blend[0] * f, blend[1] * f)

    # ------------------------------------------------------------- the low-speed regime
    def _low_step(self, s: FullRangeState, inp: EngineInputs, dt_s: float):
        d = self.data
        lp = self.low_params
        n2 = max(0.0, s.n2_rpm + s.n2dot_rpm_s * dt_s)
        n1 = max(0.0, s.n1_rpm + s.n1dot_rpm_s * dt_s) if lp.turbofan else n2
        tm = s.tm_burner_degR + s.qpc_btu_s * dt_s / lp.burner.metal_capacity_btu_degR
        n_idle = self.ad.idle_n2_rpm(self, inp)
        wf = self._start_fuel(s, inp, n2, n_idle)
        ph = transitions(self._limits, s, inp, n2, 0.0, self._n2_up_rpm(inp, n_idle), wf, dt_s,
                         n1)
        engaged, lit = ph.starter_engaged, ph.lit
        sa = inp.supply.start_air_psia
        supply = d.starter.normal_supply_psia if sa is None else sa
        pamb = inp.flight.pamb_psia
        floor = lp.speed_floor_rpm
        st_pw = starter_power_btu_s(d.starter.stall_torque_lbf_ft * self.load_factor,
                                    d.starter.free_speed_pct / 100.0 * self.n2_design_rpm, supply,
                                    d.starter.ref_supply_psia, pamb, n2, floor) \
            if engaged else 0.0
        offtake = inp.loads.offtake_hp * BTU_S_PER_HP * self._offtake_online(n2)
        n1e, n2e = max(n1, floor), max(n2, floor)
        args = (n1e, n2e, wf / S_PER_H, lit, tm, inp, offtake, st_pw)
        x, r, ok = self.low.solve(s.x, *args)
        for guess in () if r is not None else self._fresh_guesses(s, inp, n1e, n2e):
            x, r, ok = self.low.solve(guess, *args)     # the last flows are off this model's
            if r is not None:                            # range (a cut at high power)
                break
        if not ok and self.low.x_start() is None:
            # the last flows are no start for this balance: at rest (no flow, where its
            # Jacobian is singular: without this an engine at rest in an airstream never turns)
            # or where a fault moves the spools apart faster than they can follow (a seizing
            # core under a windmilling fan). Start again from similarity. (The gas path only:
            # the TF tables have no flows to guess.)
            for guess in self._fresh_guesses(s, inp, n1e, n2e):
                xg, rg, okg = self.low.solve(guess, *args)
                if okg:
                    x, r, ok = xg, rg, okg
                    break
        if r is None:                 # nothing evaluates: hold the last outputs, flag off_map
            out = s.last_out._replace(off_map=True)
            return s._replace(n1_rpm=n1, n2_rpm=n2, tm_burner_degR=tm, last_out=out), out
        n1dot, n2dot = self.low.derivatives(r, n1e, n2e)
        if n2 <= 0.0 and n2dot < 0.0:
            n2dot = 0.0
        if n1 <= 0.0 and n1dot < 0.0:
            n1dot = 0.0
        if not lp.turbofan:
            n1dot = n2dot
        out = self.ad.outputs(self, r, inp, ph.phase, n1, n2, n1dot, n2dot, wf, engaged, lit,
                              not ok)
        new = s._replace(x=tuple(x), n1_rpm=n1, n2_rpm=n2, n1dot_rpm_s=n1dot, n2dot_rpm_s=n2dot,
                         tm_burner_degR=tm, qpc_btu_s=r.qpc, lit=lit, starter_engaged=engaged,
                         cutout_latched=ph.cutout_latched, ignite_s=ph.ignite_s, wf_pph=wf,
                         p3_psia=r.p3, w36_lbm_s=r.w36, theta_rel=r.theta_rel,
                         retry_s=max(0.0, s.retry_s - dt_s))
        blend, out = self._blend(s, out, dt_s)
        new = new._replace(blend=blend, blend_from=(), last_out=out)
        if ph.regime == FULL:
            new = self._to_full(new, inp, out)
        return new, out

    def _low_x_from(self, s: FullRangeState, inp: EngineInputs):
        """This engine's low-speed unknowns for a low-speed state that may come from the other
        model of the same engine (a switch below idle): kept when they are this model's kind,
        else the low model's own start or the gas path's similarity guess."""
        if len(s.x) == self.low.n_x:
            return s.x
        x0 = self.low.x_start()
        if x0 is not None:                       # the tables: efficiency, heat-soak flux
            return (x0[0], s.qpc_btu_s)
        return self._fresh_guesses(s._replace(x=self._x_rest(inp)), inp, s.n1_rpm, s.n2_rpm)[1]

    def _fresh_guesses(self, s: FullRangeState, inp: EngineInputs, n1: float, n2: float):
        """Gas-path starting points from similarity with the anchor: flows in proportion to the
        spool speeds, pressures the last ones or the engine-face pressure."""
        a = self.anchor
        r1 = n1 / a["n1_idle_rpm"]
        r2 = n2 / a["n2_idle_rpm"]
        pr = inp.flight.p2_psia / inp.flight.pamb_psia
        if self.low_params.turbofan:
            return ([r1, min(r1, r2), s.x[2], s.x[3]], [r1, min(r1, r2), pr, pr])
        return ([r2, s.x[1]], [r2, pr])

    def _n2_up_rpm(self, inp: EngineInputs, n_idle: float) -> float:
        """The N2 at which a lit engine joins the full model: up_frac_of_idle of the idle the
        control holds, or of the anchor's corrected idle speed at this inlet temperature if that
        comes first (on a cold day the start governor's droop leaves the physical N2 short of
        the first, while the full model's maps, which are in corrected speed, hold there)."""
        up = self.data.handover.up_frac_of_idle
        corrected = self.anchor["n2_idle_rpm"] * math.sqrt(inp.flight.t2_degR / T_SL_DEGR)
        return up * (n_idle if n_idle < corrected else corrected)

    def _to_full(self, s: FullRangeState, inp: EngineInputs, out) -> FullRangeState:
        """Hand the lit engine near idle to the full model: its steady idle at this flight
        condition with the speeds, metal temperature and fuel flow of now."""
        try:
            fs = self.ad.full_state(self, inp, s)
        except (RuntimeError, ValueError, ZeroDivisionError, OverflowError):
            return s._replace(retry_s=RETRY_HANDUP_S)   # not balanced here yet: stay low
        return s._replace(regime=FULL, full=fs, blend=(),
                          blend_from=(out.thrust_lbf, out.egt_degR))

    def _offtake_online(self, n2: float) -> float:
        lo, hi = self.data.shafts.offtake_online_pct_of_idle
        f = (100.0 * n2 / self.anchor["n2_idle_rpm"] - lo) / max(hi - lo, 1e-9)
        return 0.0 if f <= 0.0 else 1.0 if f >= 1.0 else f

    def _start_fuel(self, s: FullRangeState, inp: EngineInputs, n2: float,
                    n_idle: float) -> float:
        """The fuel delivered below idle: the EEC's start fuel, Wf/P3 against corrected N2
        (times the faults' start_fuel_scale; unlit, never less than the nominal light-off fuel),
        limited by the idle governor (idle N2 n_idle), then metered with the faults' fuel_scale
        and capped at their fuel_max_pph and at what the engine-driven pump delivers at this N2
        (pump_pph): nothing at rest, nothing when no fuel reaches the engine."""
        if not inp.fuel_on:
            return 0.0
        pump = self.pump_pph(n2)
        if pump <= 0.0:
            return 0.0
        f = self.data.start_fuel
        fl = inp.flight
        th = fl.t2_degR / T_SL_DEGR
        n2c = 100.0 * n2 / self.n2_design_rpm / math.sqrt(th)
        fa = inp.faults
        ru = fct(n2c, f.ru_n2c0_pct, f.ru_dn2c_pct, f.ru_start)
        if fa is not NO_FAULTS:
            # a schedule in error: unlit, the light-off fuel is at least the nominal one
            # (a lean error starves the acceleration: a hung start, not a failed light-off)
            sc = fa.start_fuel_scale
            ru *= sc if s.lit or sc > 1.0 else 1.0
        wf = ru * s.p3_psia
        gov = self.anchor["wf_idle_pph"] * (fl.p2_psia / P_SL_PSIA) * math.sqrt(th) \
            * (1.0 + f.governor_gain * (n_idle - n2) / n_idle)
        if gov < wf:
            wf = gov
        if wf < f.wf_min_pph:
            wf = f.wf_min_pph
        if fa is not NO_FAULTS:
            wf *= fa.fuel_scale
            if fa.fuel_max_pph < pump:
                pump = max(fa.fuel_max_pph, 0.0)
        return wf if wf < pump else pump

    def pump_pph(self, n2_rpm: float) -> float:
        """What the HP-gearbox-driven fuel pump delivers to the nozzles at N2 (pph): a
        positive-displacement pump, its flow in proportion to its speed less what its internal
        leakage and the nozzles' opening pressure take, which is all of it below
        pump_delivers_pct of design N2; the control's maximum fuel flow at design N2."""
        n0 = self.data.start_fuel.pump_delivers_pct / 100.0 * self.n2_design_rpm
        if n2_rpm <= n0:
            return 0.0
        return self._wf_pump_pph * (n2_rpm - n0) / (self.n2_design_rpm - n0)


# ------------------------------------------------------------------------------------ adapters
def _loads_less_friction(a2, a3, n_ref, friction_lbf_ft, friction_speed_rpm, what):
    """Accessory/parasitic power coefficients with the friction torque's share at the anchor taken
    out, so that their sum is the full model's load there."""
    pw_f = friction_lbf_ft * math.tanh(n_ref / friction_speed_rpm) * n_ref * RAD_S_PER_RPM \
        / J_FT_LBF_PER_BTU
    a2_new = a2 - pw_f / (n_ref * n_ref)
    if a2_new < 0.0:
        raise ValueError(f"{what} friction torque exceeds the full model's whole parasitic load "
                         "at idle")
    return a2_new, a3


class GexxAdapter:
    """What the full-range engine needs to know about the GEXX model."""

    @staticmethod
    def flow_factor(full):
        return full.p.scaling.flow_factor

    @staticmethod
    def wf_max_pph(full):
        return full.p.control.fuel_max_pph

    @staticmethod
    def mass_factor(full):
        return full.p.scaling.mass_factor

    @staticmethod
    def qpc(s):
        return s.qpc_btu_s

    @staticmethod
    def design_speeds(full):
        return full.p.design_speed_rpm, full.p.design_speed_rpm

    @staticmethod
    def anchor(full, data: LowSpeedData, mf: float):
        p = full.p
        gas = p.gas
        k = p.scaling.flow_factor
        p2 = P_SL_PSIA * p.inlet_recovery
        inp = engine_inputs(p.ranges.pla_min, p2, T_SL_DEGR, P_SL_PSIA)
        s, o = full.initial_state(inp)
        n, w2, t2 = o.n_rpm, o.w2_lbm_s, T_SL_DEGR
        p3, t3 = o.p3_psia, o.t3_degR
        c1, c2 = p.cool_chargeable_frac, p.cool_nonchargeable_frac
        w36 = w2 * (1.0 - c1 - c2)
        wf = o.wf_pph / S_PER_H
        p4 = p3 - p.burner.pressure_loss_coeff / (k * k) * w36 * w36 * t3 / p3
        w4 = w36 + wf
        w41 = w4 + c1 * w2
        far41 = wf / (w41 - wf)
        h41 = gas.h_products(o.t41_degR, far41)
        t5p = gas.t_products(h41 - o.pw_turbine_btu_s / w41, far41, STATION_EXIT)
        cp_t = o.pw_turbine_btu_s / (w41 * (o.t41_degR - t5p))
        hpc = CompressorChar.anchored(w2, n, p2, t2, p3, t3, o.pw_compressor_btu_s,
                                      data.hpc.euler_slope, data.hpc.loss_curvature)
        cp_c = hpc.cp
        t4 = o.t4_degR
        t41 = (w4 * cp_t * t4 + c1 * w2 * cp_c * t3) / (w4 * cp_t + c1 * w2 * cp_c)
        t_out = t41 - o.pw_turbine_btu_s / (w41 * cp_t)
        turb = TurbineChar.anchored(w41, n, p4, t41, o.p5_psia, t_out, o.pw_turbine_btu_s)
        w5 = w41 + c2 * w2
        t5 = (w41 * cp_t * t_out + c2 * w2 * cp_c * t3) / (w41 * cp_t + c2 * w2 * cp_c)
        p5 = o.p5_psia
        p7 = o.p7_psia
        q5 = w5 * math.sqrt(t5) / p5
        k_ex = (1.0 - p7 / p5) / (q5 * q5)
        noz = NozzleChar.anchored(w5, t5, p7, P_SL_PSIA, p.nozzle.thrust_coeff,
                                  gas.gamma_of_h(s.h7_btu_lbm))
        q3 = w36 * math.sqrt(t3) / p3
        eta = data.burner.eta_ref
        burner = BurnerChar(cp_t * (t4 - t3) * w4 / (wf * eta), eta,
                            p3 ** 1.75 * math.exp(t3 / 300.0) / w36, (1.0 - p4 / p3) / (q3 * q3),
                            cp_t, p.burner.soak_h_gain,
                            mf / p.burner.soak_metal_gain)
        sh = data.shafts
        fs = sh.friction_speed_pct / 100.0 * p.design_speed_rpm
        hp_load = _loads_less_friction(k * p.accessory_scale * p.accessory_c2,
                                       k * p.accessory_scale * p.accessory_c3, n,
                                       sh.hp_friction_lbf_ft * k, fs, p.name + ": HP")
        params = SubIdleParams(
            turbofan=False, inlet_recovery=p.inlet_recovery, w2_ref=w2, w21_ref=w2,
            fan_bypass=None, fan_hub=None, booster=None, hpc=hpc, hpt=turb, lpt=None, core_nozzle=noz,
            bypass_nozzle=None, k_hub_duct=0.0, k_booster_duct=0.0, k_interturbine_duct=0.0,
            k_exhaust_duct=k_ex, k_bypass_duct=0.0, burner=burner, cool1_frac=c1, cool2_frac=c2,
            lp_inertia_slug_ft2=p.inertia_slug_ft2 * mf,
            hp_inertia_slug_ft2=p.inertia_slug_ft2 * mf,
            lp_load=(0.0, 0.0), hp_load=hp_load, lp_friction_lbf_ft=0.0,
            hp_friction_lbf_ft=sh.hp_friction_lbf_ft * k, friction_speed_rpm=fs,
            speed_floor_rpm=sh.speed_floor_pct / 100.0 * p.design_speed_rpm)
        anchor = dict(n1_idle_rpm=n, n2_idle_rpm=n, wf_idle_pph=o.wf_pph, a8_in2=s.a8_in2,
                      state=s, out=o)
        return params, anchor

    idle_fixed = False          # idle is a corrected speed: it moves with the inlet temperature

    @staticmethod
    def idle_n2_rpm(eng, inp: EngineInputs) -> float:
        p = eng.full.p
        return p.ranges.pla_min * math.sqrt(inp.flight.t2_degR) / p.corrected_speed_gain

    @staticmethod
    def speeds(s):
        return s.n_rpm, s.n_rpm

    @staticmethod
    def n2(s):
        return s.n_rpm

    @staticmethod
    def metal(s):
        return s.tm_burner_degR

    @staticmethod
    def n1dot(out):
        return out.ndot_rpm_s

    n2dot = n1dot

    @staticmethod
    def w36(eng, out, inp):
        p = eng.full.p
        return out.w2_lbm_s * (1.0 - p.cool_chargeable_frac - p.cool_nonchargeable_frac
                               - inp.loads.bleed_frac)

    @staticmethod
    def x_from_full(eng, out, inp):
        lp = eng.low_params
        return [out.w2_lbm_s / lp.w2_ref,
                out.p5_psia / (inp.flight.pamb_psia if inp else P_SL_PSIA)]

    @staticmethod
    def full_state(eng, inp: EngineInputs, s: FullRangeState):
        full = eng.full
        lo = full.p.ranges.pla_min
        fs, _ = full.initial_state(with_lever(inp, lo))
        c = full.p.control
        wf = s.wf_pph
        fa = inp.faults
        if fa is not NO_FAULTS and fa.fuel_scale > 1e-3:
            wf /= fa.fuel_scale       # the control's command: what it delivered, metering undone
        wf = min(max(wf, c.fuel_min_pph), c.fuel_max_pph)
        # the control measures what the engine has now (P3/P2, speed rate), not the idle values
        return fs._replace(n_rpm=s.n2_rpm, ndot_rpm_s=s.n2dot_rpm_s,
                           tm_burner_degR=s.tm_burner_degR, qpc_btu_s=s.qpc_btu_s, wf_pph=wf,
                           p3q2=s.p3_psia / inp.flight.p2_psia)

    @staticmethod
    def offset(out, d_thrust, d_egt):
        return out._replace(thrust_lbf=out.thrust_lbf + d_thrust, t5_degR=out.t5_degR + d_egt)

    @staticmethod
    def outputs(eng, r, inp, phase, n1, n2, n1dot, n2dot, wf_pph, engaged, lit, off_map):
        p = eng.full.p
        pnrm = n2 * p.corrected_speed_gain / math.sqrt(inp.flight.t2_degR)
        fg = r.fg_core
        return GexxOutputs(
            lever=inp.command.lever, phase=phase, n_rpm=n2,
            n_pct=100.0 * n2 / p.design_speed_rpm, ndot_rpm_s=n2dot, pnrm_pct=pnrm,
            p3q2=r.p3 / inp.flight.p2_psia, wf_pph=wf_pph,
            a8_in2=eng.anchor["a8_in2"], vsv_deg=p.compressor.nominal_vsv_deg(pnrm),
            w2_lbm_s=r.w2, p3_psia=r.p3, t3_degR=r.t3, t4_degR=r.t4, t41_degR=r.t41,
            p5_psia=r.p5, t5_degR=r.t5, w5_lbm_s=r.w_core, p7_psia=r.p7, t7_degR=r.t5,
            w7_lbm_s=r.w_core, bleed_lbm_s=inp.loads.bleed_frac * r.w2, pw_turbine_btu_s=r.pw_hpt,
            pw_compressor_btu_s=r.pw_hpc, pw_accessory_btu_s=0.0, thrust_gross_lbf=fg,
            ram_drag_lbf=r.ram_drag, thrust_lbf=fg - r.ram_drag, off_map=off_map,
            starter_engaged=engaged, lit=lit)


class TurbofanAdapter:
    """What the full-range engine needs to know about the turbofan model."""

    @staticmethod
    def flow_factor(full):
        return 1.0              # sized from its own design data, never flow-scaled

    @staticmethod
    def wf_max_pph(full):
        return full.p.control.wf_max_pph

    mass_factor = flow_factor

    @staticmethod
    def qpc(s):
        return s.qpc_btu_s

    @staticmethod
    def design_speeds(full):
        return full.p.n1_design_rpm, full.p.n2_design_rpm

    @staticmethod
    def anchor(full, data: LowSpeedData, mf: float):
        p = full.p
        gas = p.gas
        p2 = P_SL_PSIA * p.inlet_recovery
        inp = engine_inputs(0.0, p2, T_SL_DEGR, P_SL_PSIA)
        s, o = full.initial_state(inp)
        st: dict = {}
        full.evaluate(s.x, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR, s.hl_hpt, s.hl_lpt,
                      s.idx_hpt, s.idx_lpt, inp, steady=True, stations=st)
        g = st.get
        n1, n2 = s.n1_rpm, s.n2_rpm
        w2, w13, w21, t2 = g("w2"), g("w13"), g("w21"), T_SL_DEGR
        pr21 = g("pr_21")
        fan_b = CompressorChar.anchored(w2, n1, p2, t2, g("p13"), g("t13"), w2 * g("dh_fan"),
                                        data.fan.euler_slope, data.fan.loss_curvature)
        fan_h = CompressorChar.anchored(w2, n1, p2, t2, p2 * pr21, g("t21"), w2 * g("dh_hub"),
                                        data.fan.euler_slope, data.fan.loss_curvature)
        p25 = g("p24") * g("pr_b")
        boost = CompressorChar.anchored(w21, n1, g("p24"), g("t21"), p25, g("t25"),
                                        g("pw_boost"), data.booster.euler_slope,
                                        data.booster.loss_curvature)
        hpc = CompressorChar.anchored(w21, n2, g("p26"), g("t25"), g("p3"), g("t3"), g("pw_hpc"),
                                      data.hpc.euler_slope, data.hpc.loss_curvature)
        cp_c = hpc.cp
        t3, p3, w31, wf = g("t3"), g("p3"), g("w31"), g("wf")
        w4, w41, wc1, wc2 = g("w4"), g("w41"), g("wc1"), g("wc2")
        far41 = g("far41")
        t45p_full = gas.t_products(g("h41") - g("dh_h"), far41, STATION_EXIT)
        cp_h = g("dh_h") / (g("t41") - t45p_full)
        t4 = g("t4")
        t41 = (w4 * cp_h * t4 + wc1 * cp_c * t3) / (w4 * cp_h + wc1 * cp_c)
        t45p = t41 - g("pw_hpt") / (w41 * cp_h)
        hpt = TurbineChar.anchored(w41, n2, g("p4"), t41, g("p45"), t45p, g("pw_hpt"))
        w45 = g("w45")
        t45 = (w41 * cp_h * t45p + wc2 * cp_c * t3) / (w41 * cp_h + wc2 * cp_c)
        cp_l = g("dh_l") / (g("t45") - g("t5"))
        t5 = t45 - g("pw_lpt") / (w45 * cp_l)
        lpt = TurbineChar.anchored(w45, n1, g("p48"), t45, g("p5"), t5, g("pw_lpt"))
        pamb = P_SL_PSIA
        core = NozzleChar.anchored(w45, t5, g("p7"), pamb, p.core_thrust_coeff, g("g7"))
        byp = NozzleChar.anchored(w13, g("t13"), g("p17"), pamb, p.bypass_thrust_coeff, g("g17"))

        def dk(w, t, pin, pout):
            q = w * math.sqrt(t) / pin
            return (1.0 - pout / pin) / (q * q)
        q3 = w31 * math.sqrt(t3) / p3
        eta = data.burner.eta_ref
        burner = BurnerChar(cp_h * (t4 - t3) * w4 / (wf * eta), eta,
                            p3 ** 1.75 * math.exp(t3 / 300.0) / w31,
                            (1.0 - g("p4") / p3) / (q3 * q3), cp_h, p.soak_h_gain,
                            p.soak_metal_capacity_btu_degR)
        sh = data.shafts
        fs = sh.friction_speed_pct / 100.0 * p.n2_design_rpm
        hp_load = _loads_less_friction(p.hp_parasitic_btu_s / p.n2_design_rpm ** 2, 0.0, n2,
                                       sh.hp_friction_lbf_ft, fs, p.name + ": HP")
        lp_load = _loads_less_friction(p.lp_parasitic_btu_s / p.n1_design_rpm ** 2, 0.0, n1,
                                       sh.lp_friction_lbf_ft, fs, p.name + ": LP")
        params = SubIdleParams(
            turbofan=True, inlet_recovery=p.inlet_recovery, w2_ref=w2, w21_ref=w21,
            fan_bypass=fan_b, fan_hub=fan_h, booster=boost, hpc=hpc, hpt=hpt, lpt=lpt, core_nozzle=core,
            bypass_nozzle=byp, k_hub_duct=dk(w21, g("t21"), p2 * pr21, g("p24")),
            k_booster_duct=dk(w21, g("t25"), p25, g("p26")),
            k_interturbine_duct=dk(w45, g("t45"), g("p45"), g("p48")),
            k_exhaust_duct=dk(w45, g("t5"), g("p5"), g("p7")),
            k_bypass_duct=dk(w13, g("t13"), g("p13"), g("p17")), burner=burner,
            cool1_frac=p.hpt_cooling_frac, cool2_frac=p.lpt_cooling_frac,
            lp_inertia_slug_ft2=p.lp_inertia_slug_ft2, hp_inertia_slug_ft2=p.hp_inertia_slug_ft2,
            lp_load=lp_load, hp_load=hp_load, lp_friction_lbf_ft=sh.lp_friction_lbf_ft,
            hp_friction_lbf_ft=sh.hp_friction_lbf_ft, friction_speed_rpm=fs,
            speed_floor_rpm=sh.speed_floor_pct / 100.0 * p.n2_design_rpm)
        anchor = dict(n1_idle_rpm=n1, n2_idle_rpm=n2, wf_idle_pph=s.wf_pph, state=s, out=o,
                      w36=w31)
        return params, anchor

    idle_fixed = True           # the EEC's minimum physical N2 (ground idle) for the hand-down

    @staticmethod
    def idle_n2_rpm(eng, inp: EngineInputs | None) -> float:
        """The idle in force (ground, flight or approach idle); without inputs ground idle."""
        c = eng.full.p.control
        pct = c.n2_min_pct if inp is None else c.idle_n2_pct(inp)
        return pct / 100.0 * eng.full.p.n2_design_rpm

    @staticmethod
    def speeds(s):
        return s.n1_rpm, s.n2_rpm

    @staticmethod
    def n2(s):
        return s.n2_rpm

    @staticmethod
    def metal(s):
        return s.tm_burner_degR

    @staticmethod
    def n1dot(out):
        return out.n1dot_rpm_s

    @staticmethod
    def n2dot(out):
        return out.n2dot_rpm_s

    @staticmethod
    def w36(eng, out, inp):
        p = eng.full.p
        w21 = out.w2_lbm_s / (1.0 + out.bpr)
        return w21 * (1.0 - p.hpt_cooling_frac - p.lpt_cooling_frac - inp.loads.bleed_frac)

    @staticmethod
    def x_from_full(eng, out, inp):
        lp = eng.low_params
        pamb = inp.flight.pamb_psia if inp else P_SL_PSIA
        w21 = out.w2_lbm_s / (1.0 + out.bpr)
        p4 = out.p3_psia * (1.0 - eng.full.p.burner_dp)
        return [out.w2_lbm_s / lp.w2_ref, w21 / lp.w21_ref, p4 / out.hpt_pr / pamb,
                out.p5_psia / pamb]

    @staticmethod
    def full_state(eng, inp: EngineInputs, s: FullRangeState):
        full = eng.full
        c = full.p.control
        wf = min(max(s.wf_pph, c.wf_min_pph), c.wf_max_pph)
        cmd = wf
        fa = inp.faults
        if fa is not NO_FAULTS:
            # s.wf_pph was delivered: the EEC's command is that with the metering error undone
            if fa.fuel_scale > 1e-3:
                cmd = min(max(s.wf_pph / fa.fuel_scale, c.wf_min_pph), c.wf_max_pph)
            wf = min(cmd * fa.fuel_scale, fa.fuel_max_pph)
        # the ground-idle steady state as the starting point, the cycle balanced at these
        # speeds, fuel and metal temperature
        fs = eng.anchor["state"]._replace(n1_rpm=s.n1_rpm, n2_rpm=s.n2_rpm,
                                          tm_burner_degR=s.tm_burner_degR, wf_pph=wf)
        fs, out = full.rebalance(fs, inp)
        # the EEC carries on from the fuel it commands, against what it now measures
        return fs._replace(ctrl_ru=cmd / out.p3_psia, ctrl_elapsed_s=0.0)

    @staticmethod
    def offset(out, d_thrust, d_egt):
        return out._replace(thrust_lbf=out.thrust_lbf + d_thrust, t45_degR=out.t45_degR + d_egt)

    @staticmethod
    def net_thrusts(r, inp) -> tuple[float, float]:
        """Core and bypass net thrusts of a low-speed result: each stream's gross thrust less
        its own ram drag."""
        v = inp.flight.v0_ft_s / G_LBM_FT_PER_LBF_S2
        return r.fg_core - r.w21 * v, r.fg_bypass - r.w13 * v

    @staticmethod
    def outputs(eng, r, inp, phase, n1, n2, n1dot, n2dot, wf_pph, engaged, lit, off_map):
        p = eng.full.p
        f_core, f_byp = TurbofanAdapter.net_thrusts(r, inp)
        nan = math.nan
        return TurbofanOutputs(
            inp.command.lever, phase, n1, n2, 100.0 * n1 / p.n1_design_rpm,
            100.0 * n2 / p.n2_design_rpm,
            n1dot, n2dot, wf_pph, r.w2, r.w13 / r.w21 if r.w21 > 1e-9 else nan,
            r.p3 / inp.flight.p2_psia, r.p3, r.t3, r.t4, r.t41, r.t45, r.t5, r.p5, f_core, f_byp,
            f_core + f_byp, r.ram_drag, inp.loads.bleed_frac * r.w21, r.w_core, r.w13, r.pw_fan,
            r.pw_booster, r.pw_hpc, r.pw_hpt, r.pw_lpt, 0.0, 0.0, 0.0,
            r.p13 / inp.flight.p2_psia, nan, r.p4 / r.p45 if r.p45 > 0 else nan, nan, 0.0, 0,
            off_map,
            0.0, engaged, lit)


def wrap(full, folder: Path):
    """The full-range engine of a full model whose data folder holds lowspeed.toml."""
    turbofan = full.kind == "turbofan"
    data = load_lowspeed(folder / "lowspeed.toml", turbofan)
    return FullRangeEngine(full, data, TurbofanAdapter if turbofan else GexxAdapter)
