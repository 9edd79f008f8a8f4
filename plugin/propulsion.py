"""The installed engines of an aircraft: their models and states, the choice of model for each,
the fuel each draws from its feed tank, and the forces they give.

Model choice (AIR4548B 3.5.2, 4.1.2, 4.2.1): aerothermo (AT), transfer-function (TF), or by frame
budget. With a budget, the propulsion measures each model's cost on this host at start (a short
calibration flown at the initial condition, as the seed's benchmark programs do), gives the
aerothermo model to as many engines as fit with at least 50 % margin (first-of-a-kind models exceed
estimates by up to 2x) and the TF model to the rest, and says so. While flying it watches the
measured engine work per frame: after sustained overruns it demotes one aerothermo engine to TF,
and after sustained margin promotes one back (hysteresis: promotion needs the promoted engine's
extra cost to fit with 50 % margin for 10 s; demotion needs 1 s of overruns). Switching is
bumpless: the new model continues the old one's state (the model layer's `continue_from`), and the
thrust and EGT it shows are blended from the old model's (lowspeed.toml [handover] blend_tau_s).

Fuel, as JSBSim's own propulsion does it: starvation is recomputed every frame. An engine whose
feed tank holds nothing gets no fuel (Supply.fuel False: it flames out as if cut off); when the
tank is refilled, fuel reaches it again and it can be relit. Each engine's burn is drawn from its
tank in engine order; a tank that cannot give the whole burn gives what it has.
"""

from __future__ import annotations

import time
from .atmosphere import engine_face
from .engines import load_engine, systems_folder
from .installed import InstalledEngine, alert_changes, load_systems
from .interfaces import (NO_EFFECTS, AircraftSide, Ambient, Controls, EngineCommand,
                         EngineInputs, EngineOutputs, FlightCondition, Loads, Supply, outputs)
from .malfunctions import Command, FrameContext, load_bus
from .systems import start_air
from .systems.indications import alert_text

MODELS = ("aerothermo", "tf")
MODEL_CODES = {"aerothermo": 0, "tf": 1}    # propulsion/engine[i]/model (docs/ICD.md)
MARGIN = 1.5                  # budget >= 1.5 x the measured cost (50 % margin)
DEMOTE_AFTER_S = 1.0          # sustained overruns before an engine is demoted
PROMOTE_AFTER_S = 10.0        # sustained margin before one is promoted back
S_PER_H = 3600.0
# the duct with no start drawing on it is recomputed at the engine data bus rate (its only
# reader is the cockpit and the next start's first frame)
DUCT_PERIOD_S = 0.05


class Propulsion:
    """Engines by position. model: aerothermo, tf or auto (by budget_ms of engine work per
    frame); feed_tanks: the tank index each engine burns from (None: no fuel accounting, every
    engine supplied)."""

    def __init__(self, engine_types: list[str], feed_tanks: list[int] | None = None,
                 model: str = "aerothermo", budget_ms: float | None = None, report=print,
                 slow_hook=None, warn=None, seed: int = 0) -> None:
        check_model_choice(model, budget_ms)
        n = len(engine_types)
        if feed_tanks is not None and len(feed_tanks) != n:
            raise ValueError(f"{n} engines but {len(feed_tanks)} feed tanks")
        self.mode = model
        self.budget_s = None if budget_ms is None else budget_ms / 1000.0
        self.report = report
        self.warn = warn                    # told once per engine and input of a clamped input
        self._clamped: set = set()
        self._commands: list = [None] * len(engine_types)   # (controls, model, EngineCommand)
        self.slow_hook = slow_hook          # test hook: (sim time s) -> extra seconds per AT step
        self.types = list(engine_types)
        self.n = n
        names = sorted(set(engine_types))
        need = MODELS if model == "auto" else (model,)
        self.models = {(t, m): load_engine(t, model=m) for t in names for m in need}
        if model == "auto":
            for key, eng in self.models.items():
                if not eng.capabilities.model_switch:
                    raise ValueError(f"{key[0]}/{key[1]}: --model auto needs engines that can "
                                     "switch models (low-speed data)")
        self.active = [model if model != "auto" else "aerothermo"] * n
        # each engine's core (N2) speed at 100 %, rpm (EFI_STATUS on the instructor's link)
        self.core_rpm_100 = [float(getattr(self.models[(t, need[0])], "n2_design_rpm", 0.0))
                             for t in engine_types]
        self.model_codes = [MODEL_CODES[m] for m in self.active]
        self._faces()
        data = {t: load_systems(systems_folder(t), self.models[(t, need[0])]) for t in names}
        self.installed = [InstalledEngine(data[t], noise_seed=i)
                          for i, t in enumerate(engine_types)]
        # malfunctions: every source submits to this bus (submit); the effects per engine
        self.bus = load_bus(engine_types, {t: systems_folder(t) for t in names}, seed)
        self.effects = [NO_EFFECTS] * n
        self.pinned = [False] * n          # on its aerothermo model while it carries a fault
        self.leaked_lbm = [0.0] * n        # fuel lost from the feed tanks by leaks
        self.duct_data = data[engine_types[0]].start_air   # one pneumatic manifold
        self.sys_states: list = [None] * n
        self.systems: list = [None] * n             # InstalledOutputs per engine
        self.duct_psig = 0.0
        self.side = AircraftSide()
        # the EECs' discretes (on the ground, approach idle), and approach idle's hold after
        # touchdown (installation.toml [approach_idle] hold_after_touchdown_s; set by the flight)
        self.approach_hold_s = 0.0
        self._hold_left_s = 0.0
        self._eec = (False, False)
        self._duct_side = None                      # the side the duct was last computed for
        self._donor = _NO_DONOR                     # (engine, air lbm/s) bled for the starters
        self._duct_age_s = 0.0
        self.feed_tanks = None if feed_tanks is None else list(feed_tanks)
        self.tanks = sorted(set(feed_tanks)) if feed_tanks is not None else []
        self._tank_slot = [self.tanks.index(j) for j in feed_tanks] if feed_tanks else []
        self.cost_s: dict = {}
        self.over_s = self.under_s = 0.0
        self.events: list[tuple[float, str]] = []
        self.states: list = [None] * n
        self.inputs: list = [None] * n
        self.outs: list[EngineOutputs] = [None] * n
        self.forces_lbf = [0.0] * n
        self.burned_lbm = [0.0] * n
        self.starved = [False] * n
        self.t_s = 0.0

    # ------------------------------------------------------------- queries
    def engine(self, i: int):
        return self.models[(self.types[i], self.active[i])]

    def codes(self) -> list[int]:
        return self.model_codes

    def low_speed(self, i: int) -> bool:
        return self.engine(i).capabilities.low_speed

    # ------------------------------------------------------------- inputs
    def _faces(self) -> None:
        """After any change of model: the model each engine runs on, and which engines share an
        inlet recovery (the engine face is computed once for each)."""
        self._running_on = [self.engine(i) for i in range(self.n)]
        recs = [m.p.inlet_recovery for m in self._running_on]
        self._recoveries = tuple(sorted(set(recs)))
        self._face_of = [self._recoveries.index(r) for r in recs]

    def _flight(self, amb: Ambient) -> list[FlightCondition]:
        """The flight condition at each engine's face."""
        fcs = []
        for rec in self._recoveries:
            p2, t2 = engine_face(amb.pamb_psia, amb.tamb_degR, amb.mach, rec)
            fcs.append(FlightCondition(p2, t2, amb.pamb_psia, amb.v_ft_s, amb.mach))
        return [fcs[k] for k in self._face_of]

    def _inputs(self, i: int, m, fc: FlightCondition, c: Controls, fuel: bool,
                loads: Loads = Loads()) -> EngineInputs:
        last = self._commands[i]
        eec = self._eec
        if last is None or last[1] is not m or last[0] != c or last[3] != eec:
            # the crew moved something, or the airplane's discretes changed
            cmd = EngineCommand(m.lever_from_throttle(c.throttle_norm), c.starter, c.ignition,
                                c.cutoff or c.fire_handle,      # the handle shuts the fuel off
                                eec[0], eec[1])
            self._commands[i] = (c, m, cmd, eec)
        else:
            cmd = last[2]
        inp = EngineInputs(fc, cmd, loads, _SUPPLIED if fuel else _DRY)
        out, msgs = m.clamp_inputs(inp)
        if msgs and self.warn is not None:
            for msg in msgs:                      # once per engine and input, not per frame
                key = (i, msg.split(" ", 1)[0])
                if key not in self._clamped:
                    self._clamped.add(key)
                    self.warn(f"engine {i}: {msg} (said once)")
        return out

    def _eec_discretes(self, side: AircraftSide, dt_s: float) -> tuple[bool, bool]:
        """(on the ground, approach idle) for the EECs: approach idle as the airplane selects it
        in the air, held approach_hold_s after a touchdown with it selected, then ground idle."""
        if not side.on_ground:
            self._hold_left_s = self.approach_hold_s if side.approach else 0.0
            return False, side.approach
        held = self._hold_left_s > 0.0
        self._hold_left_s = max(0.0, self._hold_left_s - dt_s)
        return True, held

    # ------------------------------------------------------------- start
    def start(self, amb: Ambient, controls: list[Controls], running: list[bool],
              tank_lbm: list[float] | None = None,
              side: AircraftSide | None = None) -> list[EngineOutputs]:
        """Every engine's initial state: balanced at its throttle where running, else at rest
        with its fuel lever at cutoff (until the crew opens it); its systems settled on it."""
        side = self.side = side or self.side
        self._hold_left_s = 0.0
        self._eec = self._eec_discretes(side, 0.0)
        for i in range(self.n):
            if not running[i] and not self.low_speed(i):
                raise ValueError(f"engine {i}: set-running is 0, and {self.engine(i).p.name} has "
                                 "no low-speed data (lowspeed.toml) to start from rest")
        fcs = self._flight(amb)
        fuel = self._fuel_available(tank_lbm)
        for i in range(self.n):
            m = self.engine(i)
            c = controls[i] if running[i] else controls[i]._replace(cutoff=True)
            inp = self._inputs(i, m, fcs[i], c, fuel[i])
            self.inputs[i] = inp
            self.states[i], d = m.initial_state(inp, running=running[i])
            self.outs[i] = outputs(d)
            self.forces_lbf[i] = self.outs[i].thrust_lbf
            self.sys_states[i] = self.installed[i].initial_state(self.outs[i], inp, side,
                                                                 running[i], i / self.n)
            self.systems[i] = self.sys_states[i].out
        self.duct_psig = self._duct(amb, side)
        return self.outs

    def calibrate(self, dt_s: float, steps: int = 240) -> None:
        """Cost of one step of each model on this host at the initial condition (median of
        three runs of `steps` steps of the first engine's inputs), then the assignment. Call
        after start(); start() again afterwards (the models may have changed)."""
        if self.mode != "auto":
            return
        for (t, m), eng in self.models.items():
            inp = self.inputs[self.types.index(t)]
            inp = inp._replace(command=inp.command._replace(cutoff=False))
            s0, _ = eng.initial_state(inp, running=True)
            runs = []
            for _ in range(3):
                s = s0
                t0 = time.perf_counter()
                for _ in range(steps):
                    s, _ = eng.step(s, inp, dt_s)
                runs.append((time.perf_counter() - t0) / steps)
            self.cost_s[(t, m)] = sorted(runs)[1]
        k = self.n
        while k > 0 and MARGIN * self._cost(k) > self.budget_s:
            k -= 1
        self.active = ["aerothermo" if i < k else "tf" for i in range(self.n)]
        self.model_codes = [MODEL_CODES[m] for m in self.active]
        self._faces()
        at_us = 1e6 * max(self.cost_s[(t, "aerothermo")] for t in set(self.types))
        tf_us = 1e6 * max(self.cost_s[(t, "tf")] for t in set(self.types))
        self.report(f"propulsion: budget {1e3 * self.budget_s:.2f} ms per frame; measured "
                    f"{at_us:.0f} us per aerothermo engine step, {tf_us:.0f} us per TF step on "
                    f"this host: {k} aerothermo, {self.n - k} TF ("
                    + ", ".join(f"engine {i} {m}" for i, m in enumerate(self.active)) + ")")

    def _cost(self, k_at: int) -> float:
        """Estimated engine work per frame with the first k_at engines aerothermo."""
        return sum(self.cost_s[(t, "aerothermo" if i < k_at else "tf")]
                   for i, t in enumerate(self.types))

    # ------------------------------------------------------------- per frame
    def _fuel_available(self, tank_lbm) -> list[bool]:
        if tank_lbm is None or self.feed_tanks is None:
            return [True] * self.n
        return [tank_lbm[self._tank_slot[i]] > 0.0 for i in range(self.n)]

    def _duct(self, amb: Ambient, side: AircraftSide, controls=None) -> float:
        """The pneumatic duct from the sources open and the engines' last outputs (an engine
        whose fire handle is pulled gives no bleed)."""
        n = self.n
        bleed = side.engine_bleed if side.engine_bleed is not None else (True,) * n
        if controls is not None and any(c.fire_handle for c in controls):
            bleed = tuple(b and not c.fire_handle for b, c in zip(bleed, controls))
        outs = self.outs
        psig, source, w_lbm_s = start_air.duct_supply(self.duct_data, start_air.DuctInputs(
            amb.pamb_psia, side.apu_bleed, side.ground_air, side.at_rest and side.on_ground,
            tuple(bleed), tuple(o.p3_psia for o in outs),
            tuple(o.lit and o.phase == "run" for o in outs),
            sum(s.valve.valve_open_norm for s in self.systems)))
        # a donor engine that sets the duct gives the starters' air: customer bleed from it
        self._donor = (source, w_lbm_s) if source >= 0 and w_lbm_s > 0.0 else _NO_DONOR
        return psig

    def step(self, t_s: float, dt_s: float, amb: Ambient, controls: list[Controls],
             tank_lbm: list[float] | None = None,
             side: AircraftSide | None = None) -> list[float] | None:
        """One frame of every engine and its systems. tank_lbm: the contents of self.tanks (in
        that order) at the frame's start; returns their contents after this frame's burn (None
        without fuel accounting); side: what the aircraft tells the systems (on the ground,
        pneumatic sources; the last given when None). Outputs in self.outs, self.systems,
        forces in self.forces_lbf."""
        self.t_s = t_s
        side = self.side = side or self.side
        self._eec = self._eec_discretes(side, dt_s)
        self._duct_age_s += dt_s
        if self._duct_age_s >= DUCT_PERIOD_S or side != self._duct_side or any(
                c.starter for c in controls) or any(
                s.valve.valve_open_norm > 0.0 for s in self.systems):
            self.duct_psig = self._duct(amb, side, controls)   # a start draws: every frame
            self._duct_age_s = 0.0
            self._duct_side = side
        duct = self.duct_psig
        effs = self._malfunctions(t_s, dt_s, controls)
        fcs = self._flight(amb)
        fuel = self._fuel_available(tank_lbm)
        left = list(tank_lbm) if tank_lbm is not None and self.feed_tanks is not None else None
        for i, m in enumerate(self._running_on):
            if fuel[i] == self.starved[i]:              # starvation changes: said once
                self.starved[i] = not fuel[i]
                self.events.append((t_s, f"engine {i}: feed tank {self.feed_tanks[i]} "
                                         + ("empty: no fuel reaches the engine" if not fuel[i]
                                            else "has fuel again")))
            c = controls[i]
            if self._donor[0] == i:                     # it supplies a cross-bleed start
                loads = Loads(bleed_frac=self._donor[1] / max(self.outs[i].w_core_lbm_s, 1.0))
                inp = self._inputs(i, m, fcs[i], c, fuel[i], loads)
            else:
                inp = self._inputs(i, m, fcs[i], c, fuel[i])
            before = self.systems[i]
            self.states[i], self.sys_states[i], o, sysout, self.inputs[i] = \
                self.installed[i].step(m, self.states[i], self.sys_states[i], inp, c,
                                       self.outs[i], side, duct, dt_s, effs[i], t_s)
            if self.slow_hook is not None and self.active[i] == "aerothermo":
                _busy(self.slow_hook(t_s))
            self.outs[i] = o
            if sysout is not before:                    # the systems' outputs changed
                self.systems[i] = sysout
                self._system_events(t_s, i, before, sysout)
            self.forces_lbf[i] = o.thrust_lbf
            want = o.fuel_flow_pph / S_PER_H * dt_s
            if left is not None:
                k = self._tank_slot[i]
                got = min(left[k], want)
                left[k] -= got
            else:
                got = want
            self.burned_lbm[i] += got
            leak = effs[i].systems.fuel_leak_pph
            if leak > 0.0 and fuel[i]:            # lost upstream of the flowmeter
                lost = leak / S_PER_H * dt_s
                if left is not None:
                    lost = min(left[self._tank_slot[i]], lost)
                    left[self._tank_slot[i]] -= lost
                self.leaked_lbm[i] += lost
        return left

    # ------------------------------------------------------------- malfunctions
    def submit(self, cmd: Command) -> None:
        """A malfunction command from any source (ValueError when it cannot be carried out);
        it acts from the next frame's engine step."""
        self.bus.submit(cmd)

    def _malfunctions(self, t_s: float, dt_s: float, controls: list[Controls]) -> list:
        """The bus's effects for this frame; an engine that must carry a model fault runs on its
        aerothermo model while it does (a TF engine is switched, with an event, and back)."""
        bus = self.bus
        if bus.idle():
            bus.changed = False
            return bus.effects
        ctx = [FrameContext(o.n1_pct, o.n2_pct, o.lit, o.phase, o.fuel_flow_pph,
                            c.throttle_norm, s.oil.pressure_psid)
               for o, c, s in zip(self.outs, controls, self.systems)]
        effs = bus.update(t_s, dt_s, ctx)
        if bus.events:
            self.events.extend(bus.events)
            bus.events.clear()
        for i, e in enumerate(effs):
            model = e.acts_on_model
            if model and self.active[i] == "tf" and not self.pinned[i]:
                self._carry(i, "aerothermo", t_s, "to carry its malfunction")
                self.pinned[i] = self.active[i] == "aerothermo"
            elif not model and self.pinned[i]:
                self.pinned[i] = False
                if self.mode == "tf":
                    self._carry(i, "tf", t_s, "its malfunctions no longer act on the model")
        return effs

    def _carry(self, i: int, to: str, t_s: float, why: str) -> None:
        if self._tried_switch(i, to, t_s):
            self.events.append((t_s, f"engine {i}: switched to its {to} model ({why})"))

    def _tried_switch(self, i: int, to: str, t_s: float) -> bool:
        """switch(), said as an event when it cannot be done (the engine stays)."""
        try:
            self.switch(i, to)
        except (RuntimeError, ValueError, ZeroDivisionError, OverflowError) as exc:
            self.events.append((t_s, f"engine {i}: switch to {to} failed ({exc}); stays"))
            return False
        return True

    def _system_events(self, t_s: float, i: int, before, now) -> None:
        """Alerts set and cleared, the autostart's messages, the starter's duty cycle."""
        if now.alerts != before.alerts:
            self._alert_events(t_s, i, before.alerts, now.alerts)
        if now.autostart is not None and now.autostart is not before.autostart \
                and now.autostart.event:
            self.events.append((t_s, f"engine {i}: autostart: {now.autostart.event}"))
        if now.eec_alternate != before.eec_alternate:
            self.events.append((t_s, f"engine {i}: EEC " + (
                "alternate mode: N1 governor lost, governing N2 on the lever's schedule"
                if now.eec_alternate else "normal mode: N1 governor restored")))
        if now.valve.starter_failed != before.valve.starter_failed:
            self.events.append((t_s, f"engine {i}: starter " + (
                "failed (overspeed: the start valve stayed open)" if now.valve.starter_failed
                else "serviceable again")))
        if now.fire is not None and before.fire is not None \
                and now.fire.burning != before.fire.burning:
            self.events.append((t_s, f"engine {i}: nacelle fire "
                                     + ("burning" if now.fire.burning else "out")))
        if now.valve.duty_exceeded != before.valve.duty_exceeded:
            self.events.append((t_s, f"engine {i}: starter " + (
                "past its duty-cycle limit: torque reduced until it cools"
                if now.valve.duty_exceeded else "cooled: duty cycle restored")))

    def _alert_events(self, t_s: float, i: int, before, after) -> None:
        for name, on in alert_changes(before, after):
            text = alert_text(name)
            self.events.append((t_s, f"engine {i}: {text}" + ("" if on else " cleared")))

    def watch(self, t_s: float, engine_cost_s: float, dt_s: float) -> None:
        """After each frame: demote or promote one engine when the budget says so."""
        if self.mode != "auto":
            return
        if engine_cost_s > self.budget_s:
            self.over_s += dt_s
            self.under_s = 0.0
        else:
            self.over_s = 0.0
            k = self.active.count("aerothermo")
            if k < self.n:
                extra = self._cost(k + 1) - self._cost(k)
                # promotion only if the measured frame plus the extra the promotion adds fits
                # with margin
                if MARGIN * (engine_cost_s + extra) <= self.budget_s:
                    self.under_s += dt_s
                else:
                    self.under_s = 0.0
        free = [i for i in range(self.n) if self.active[i] == "aerothermo" and not self.pinned[i]]
        if self.over_s >= DEMOTE_AFTER_S and free:
            self._switch(free[-1], "tf", t_s, engine_cost_s)   # not one carrying a fault
            self.over_s = 0.0
        elif self.under_s >= PROMOTE_AFTER_S and "tf" in self.active:
            self._switch(i=self.active.index("tf"), to="aerothermo", t_s=t_s,
                         cost_s=engine_cost_s)
            self.under_s = 0.0

    def _switch(self, i: int, to: str, t_s: float, cost_s: float) -> None:
        if not self._tried_switch(i, to, t_s):
            return
        why = "sustained overrun" if to == "tf" else "margin regained"
        self.events.append((t_s, f"engine {i}: {'demoted' if to == 'tf' else 'promoted'} to "
                                 f"{to} ({why}: frame engine work {1e3 * cost_s:.2f} ms, "
                                 f"budget {1e3 * self.budget_s:.2f} ms)"))

    def switch(self, i: int, to: str) -> None:
        """Engine i continues on model `to` from now (budget, tests, instructor)."""
        if to not in MODELS:
            raise ValueError(f"model {to!r}: one of {', '.join(MODELS)}")
        key = (self.types[i], to)
        if key not in self.models:
            self.models[key] = load_engine(self.types[i], model=to)
        src, dst = self.engine(i), self.models[key]
        self.states[i] = dst.continue_from(self.states[i], src, self.inputs[i])
        self.active[i] = to
        self.model_codes[i] = MODEL_CODES[to]
        self._faces()


def check_model_choice(model: str, budget_ms: float | None) -> None:
    """The one rule for a model choice: aerothermo, tf, or auto with a positive budget (and a
    budget only with auto)."""
    if model not in MODELS + ("auto",):
        raise ValueError(f"model {model!r}: one of aerothermo, tf, auto")
    if model == "auto" and (budget_ms is None or not budget_ms > 0.0):
        raise ValueError("--model auto needs a positive --budget-ms (engine work per frame)")
    if model != "auto" and budget_ms is not None:
        raise ValueError("--budget-ms goes with --model auto only")


_NO_DONOR = (-1, 0.0)
_SUPPLIED = Supply()
_DRY = Supply(fuel=False)


def _busy(extra_s: float) -> None:
    """The test hook's slower host: spin for extra_s seconds."""
    if extra_s > 0.0:
        t_end = time.perf_counter() + extra_s
        while time.perf_counter() < t_end:
            pass
