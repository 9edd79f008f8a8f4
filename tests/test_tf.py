"""Transfer-function model of the cf6-class turbofan (issue 5, in part): generated data, steady and
transient agreement with the aerothermo engine it comes from, update-rate consistency, its use in
the engine command line and in fly."""

from __future__ import annotations

import shutil

import pytest

from conftest import ROOT, csv_rows, cli
from plugin.interfaces import with_lever, with_loads
from plugin.metrics import response_times

RATED_LBF = 58000.0


@pytest.fixture(scope="module")
def models():
    from plugin.engines import load_engine
    from plugin.tf.model import load_tf
    at = load_engine("cf6-class").running_model
    return at, load_tf(ROOT / "engines" / "cf6-class", at)


def condition(at, alt, mach, lever=0.0):
    from plugin.atmosphere import flight_condition
    from plugin.interfaces import engine_inputs
    fc = flight_condition(alt, mach, 0.0, at.p.inlet_recovery)
    # weight on wheels only when static: in an airstream the EEC's idle is flight idle (ground
    # idle at M0.8 is no condition an engine meets)
    return engine_inputs(lever, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach,
                         on_ground=mach == 0.0)


# the steady agreement at idle (test_steady_state_against_the_aerothermo_engine's docstring)
IDLE_TOL = dict(egt=0.03, fuel=0.05, thrust=0.03)


def steady_pair_agrees(at, tf, inp, speeds=0.02, egt=0.02, fuel=0.02, thrust=0.02):
    """Both models' steady states at inp: N1, N2, EGT, fuel flow within their relative
    tolerances, net thrust within `thrust` of the larger of itself and a tenth of rated (at part
    power in flight net thrust is a small difference of gross thrust and ram drag)."""
    _, a = at.initial_state(inp)
    _, b = tf.initial_state(inp)
    assert b.n1_pct == pytest.approx(a.n1_pct, rel=speeds), (inp, "N1")
    assert b.n2_pct == pytest.approx(a.n2_pct, rel=speeds), (inp, "N2")
    assert b.t45_degR == pytest.approx(a.t45_degR, rel=egt), (inp, "EGT")
    assert b.wf_pph == pytest.approx(a.wf_pph, rel=fuel), (inp, "fuel")
    assert abs(b.thrust_lbf - a.thrust_lbf) <= thrust * max(abs(a.thrust_lbf), 0.1 * RATED_LBF)


@pytest.mark.slow
def test_committed_data_is_what_the_generator_makes(models):
    """One grid node regenerated from the aerothermo model equals the committed tf.toml's."""
    from plugin.tf.generate import ALT_FT, FIELDS, MACH, _node
    at, tf = models
    ia, im = 3, 4
    fresh = _node(at, ALT_FT[ia], MACH[im])
    stored = tf.p.nodes[ia * len(MACH) + im]
    for f in FIELDS:
        assert getattr(stored, f) == pytest.approx(fresh[f], rel=1e-8, abs=1e-9), f


def test_data_from_other_engine_data_is_refused(tmp_path, models):
    from plugin.config import ConfigError
    from plugin.tf.model import load_tf
    at, _ = models
    eng = tmp_path / "cf6-copy"
    shutil.copytree(ROOT / "engines" / "cf6-class", eng)
    text = (eng / "control.toml").read_text().replace("k_n1_per_s = 6.0", "k_n1_per_s = 6.5")
    (eng / "control.toml").write_text(text)
    with pytest.raises(ConfigError, match="regenerate"):
        load_tf(eng, at)


def test_data_made_from_other_maps_of_the_sibling_folder_are_refused(tmp_path, models):
    """cf6-class reads its HPC and turbine maps from ../gexx/: a change there makes the TF data
    stale too, and the loader says so."""
    from plugin.config import ConfigError
    from plugin.tf.model import load_tf
    at, _ = models
    eng = tmp_path / "cf6-class"
    shutil.copytree(ROOT / "engines" / "cf6-class", eng)
    shutil.copytree(ROOT / "engines" / "gexx", tmp_path / "gexx")
    load_tf(eng, at)                                   # the copy as it is: current
    text = (tmp_path / "gexx" / "turbine.toml").read_text()
    (tmp_path / "gexx" / "turbine.toml").write_text(text + "\n# edited\n")
    with pytest.raises(ConfigError, match="regenerate"):
        load_tf(eng, at)


@pytest.mark.parametrize("alt", [0.0, 20000.0, 35000.0])
@pytest.mark.parametrize("mach", [0.0, 0.5, 0.8])
def test_steady_state_against_the_aerothermo_engine(models, alt, mach):
    """Idle, mid and maximum: N1, N2, EGT and fuel flow within 2 % (AIR4548B: 5-10 % for TF
    models), net thrust within 2 % of the larger of itself and a tenth of rated (at part power in
    flight net thrust is a small difference of gross thrust and ram drag). At idle (IDLE_TOL) EGT
    within 3 %, fuel within 5 % (AIR4548B's own 5 %), thrust within 3 %: since issue 17 the
    engine's characteristics change steeply there (the low-speed map corrections fade out between
    N2c 63 and 72 %) and the TF model interpolates between grid altitudes whose Reynolds numbers
    move them (worst on the standard day: 20,000 ft static, EGT +2.3 %, fuel +3.5 %)."""
    at, tf = models
    for lever in (0.0, 0.5, 1.0):
        steady_pair_agrees(at, tf, condition(at, alt, mach, lever),
                           **(IDLE_TOL if lever == 0.0 else {}))


@pytest.mark.parametrize("bleed,offtake", [(0.03, 0.0), (0.0, 150.0), (0.05, 200.0)])
def test_bleed_and_offtake_offsets(models, bleed, offtake):
    """Customer bleed and HP offtake through the TF model's subsystem offsets (AIR4548B 4.5.1.3)
    against the aerothermo engine with them, idle to maximum at three flight conditions: N1 and
    N2 within 1 %, EGT within 1.5 %, fuel flow within 4 % (their effect on fuel is 10-20 %),
    net thrust within 3 % of the larger of itself and a tenth of rated (2.55 % at FL350's
    maximum climb with 5 % bleed and 200 hp, 2.2 % before issue 17's flow-scaled duct losses:
    since issue 16 that rating runs at corrected N1 108 %, where the offsets' linear scaling with
    bleed is least exact)."""
    at, tf = models
    for alt, mach in ((0.0, 0.0), (20000.0, 0.5), (35000.0, 0.8)):
        for lever in (0.0, 0.5, 1.0):
            inp, _ = at.clamp_inputs(with_loads(condition(at, alt, mach, lever),
                                                bleed_frac=bleed, offtake_hp=offtake))
            steady_pair_agrees(at, tf, inp, speeds=0.01, egt=0.015, fuel=0.04, thrust=0.03)


def slam(model, inp, dt, until=40.0):
    s, _ = model.initial_state(with_lever(inp, 0.0))
    out = []
    for k in range(int(round(until / dt))):
        t = k * dt
        s, o = model.step(s, with_lever(inp, 1.0 if 1.0 <= t < 20.0 else 0.0), dt)
        out.append((round((k + 1) * dt, 6), o.thrust_lbf, o.n1_pct, o.n2_pct))
    return out


def part60_times(trace, t0, t_end):
    """Ti, Tt of the thrust after a throttle move at t0 (plugin.metrics.response_times),
    interpolated between samples (a decelerating thrust reaches 10 % in a fraction of a second:
    a frame is several per cent of that)."""
    return response_times(t0, [p for p in trace if t0 <= p[0] <= t_end], 1, interpolate=True)


@pytest.mark.parametrize("alt,mach", [(0.0, 0.0), (35000.0, 0.8)])
def test_slams_follow_the_aerothermo_engine(models, alt, mach):
    """Idle -> maximum -> idle at sea-level static and 35,000 ft / M0.8: thrust within 5 % of
    rated at every instant, Part 60 Ti and Tt of both slams within Part 60's tolerances of the
    aerothermo engine's (Tt 10 %; Ti 10 % or 0.25 s: a deceleration's Ti is about 0.1 s, a dozen
    frames)."""
    at, tf = models
    inp = condition(at, alt, mach)
    a, b = slam(at, inp, 1 / 120), slam(tf, inp, 1 / 120)
    assert max(abs(x[1] - y[1]) for x, y in zip(a, b)) < 0.05 * RATED_LBF
    for t0, t1 in ((1.0, 20.0), (20.0, 40.0)):
        (ti_a, tt_a), (ti_b, tt_b) = part60_times(a, t0, t1), part60_times(b, t0, t1)
        assert abs(ti_b - ti_a) <= max(0.1 * ti_a, 0.25), (t0, ti_a, ti_b)
        assert tt_b == pytest.approx(tt_a, rel=0.1), (t0, tt_a, tt_b)


def test_update_rate_consistency(models):
    """The same slam at 30, 60 and 120 Hz against 240 Hz: within 0.5 % (thrust of rated, speeds)."""
    _, tf = models
    inp = condition(tf.at, 0.0, 0.0)
    ref = {t: (f, n1, n2) for t, f, n1, n2 in slam(tf, inp, 1 / 240, until=30.0)}
    for hz in (30, 60, 120):
        for t, f, n1, n2 in slam(tf, inp, 1 / hz, until=30.0):
            if t in ref:
                assert abs(f - ref[t][0]) < 0.005 * RATED_LBF
                assert abs(n2 - ref[t][2]) < 0.5 and abs(n1 - ref[t][1]) < 0.5


def _engine_cli(model, *args, init="running", alt=None, mach=None, until=120.0, every=10):
    cmd = ["engine", "cf6-class", "--model", model, "--init", init, "--until", str(until),
           "--every", str(every), "--csv", "-", "--dt", "0.02"]
    if alt is not None:
        cmd += ["--alt-ft", str(alt), "--mach", str(mach)]
    return csv_rows(cli(*cmd, *args).stdout)


def test_sub_idle_tables_reproduce_the_low_speed_gas_path(models):
    """Committed sub-idle tables equal the aerothermo low-speed gas path at table points (what
    the generator writes), and a lookup between points is flagged only where it should be."""
    import numpy as np
    from plugin.engines import load_engine
    from plugin.interfaces import engine_inputs
    from plugin.tf import subidle_tables as st
    from plugin.units import P_SL_PSIA, T_SL_DEGR
    at_eng = load_engine("cf6-class")
    tf_eng = load_engine("cf6-class", model="tf")
    tables = tf_eng.low
    rec = at_eng.low_params.inlet_recovery
    for i, j, k, m in ((0, 6, 1, 3), (3, 8, 4, 0), (4, 12, 5, 0), (1, 10, 3, 5)):
        ram, n2c, ratio, qc = st.RAM[i], st.N2C_PCT[j], st.N1_RATIO[k], st.QC_LBM_S[m]
        inp = engine_inputs(0.0, P_SL_PSIA * rec, T_SL_DEGR, P_SL_PSIA / ram)
        n1 = ratio * n2c / 100.0 * at_eng.n1_design_rpm
        n2 = n2c / 100.0 * at_eng.n2_design_rpm
        _, r, ok = at_eng.low.solve(at_eng._fresh_guesses(
            at_eng._at_rest(inp)[0], inp, n1, n2)[1], n1, n2, qc * rec, qc > 0, None, inp,
            0.0, 0.0, iterations=30, eta_fixed=1.0)
        assert ok
        v, off = tables.lookup(ram, n2c, ratio, qc)
        assert not off
        assert v[0] * rec == pytest.approx(r.pw_hpt - r.pw_hpc, rel=1e-5, abs=1e-3)
        assert v[4] * rec == pytest.approx(r.p3, rel=1e-6)
        assert v[8] == pytest.approx(r.t45, rel=1e-6)
    assert tables.lookup(1.0, 120.0, 0.5, 0.0)[1]            # beyond the tables: flagged
    assert np.isfinite(tables.values).all()


@pytest.mark.slow
def test_start_windmill_rundown_and_relight_against_the_aerothermo_engine():
    """Below idle the TF engine integrates torques from its tables: a ground start reaches idle
    within 10 % of the aerothermo start's time, the rundown to 5 % N2 within 15 %, windmill
    speeds within 10 %; a weak start-air supply hangs both; a windmill relight lights and reaches
    idle in both."""
    def start(model, supply="50"):
        rows = _engine_cli(model, "--at", "0", "throttle=0", "starter=1", "ignition=1",
                           f"start_air_psia={supply}", "--at", "10", "cutoff=0", init="off",
                           until=90.0, every=25)
        return rows, next((float(r["time_s"]) for r in rows if r["phase"] == "run"), None)

    for model in ("aerothermo", "tf"):
        rows, _ = start(model, "28")
        # hung: still starting at 90 s, N2 stagnating in the low thirties (plausibility.md: a
        # hung start stagnates, e.g. near 34 % N2; aerothermo 28 %, TF 30 % here)
        assert rows[-1]["phase"] == "start" and float(rows[-1]["n2_pct"]) < 35.0, model
    (rows, t_tf), (_, t_at) = start("tf"), start("aerothermo")
    assert t_tf == pytest.approx(t_at, rel=0.1)
    assert not any(r["off_map"] == "1" for r in rows)

    def rundown(model):
        rows = _engine_cli(model, "--at", "0", "throttle=0", "--at", "1", "cutoff=1",
                           every=10)
        return next(float(r["time_s"]) for r in rows if float(r["n2_pct"]) < 5.0)
    assert rundown("tf") == pytest.approx(rundown("aerothermo"), rel=0.15)

    for alt, mach in ((35000, 0.8), (10000, 0.5)):
        wm = {m: _engine_cli(m, "--at", "0", "throttle=0", "--at", "0.5", "cutoff=1", alt=alt,
                             mach=mach, until=100.0, every=50)[-1] for m in ("aerothermo", "tf")}
        assert wm["tf"]["phase"] == "windmill"
        for k in ("n1_pct", "n2_pct"):
            assert float(wm["tf"][k]) == pytest.approx(float(wm["aerothermo"][k]), rel=0.1), k

    rows = _engine_cli("tf", "--at", "0", "throttle=0", "--at", "0.5", "cutoff=1", "--at",
                       "60.5", "cutoff=0", "ignition=1", alt=20000, mach=0.75, until=110.0,
                       every=25)
    assert rows[-1]["phase"] == "run"


@pytest.mark.slow
def test_fly_with_tf_engines_matches_the_aerothermo_take_off_roll():
    script = str(ROOT / "scripts" / "b747p_takeoff_roll.xml")
    runs = {}
    for model in ("aerothermo", "tf"):
        rows = csv_rows(cli("fly", "--no-rerun", "--model", model, script, "--csv", "-",
                                "--quiet", "--every", "120").stdout)
        runs[model] = rows
        assert {float(rows[-1][f"propulsion/engine[{i}]/model"]) for i in range(4)} == \
            {0.0 if model == "aerothermo" else 1.0}
    vg = {m: float(r[-1]["velocities/vg-fps"]) for m, r in runs.items()}
    assert vg["tf"] == pytest.approx(vg["aerothermo"], rel=0.02)


@pytest.mark.slow
def test_tf_generate_writes_a_loadable_file(tmp_path, models):
    """The generator's command line on a small grid, into a copy of the engine folder: a file with
    its provenance that the TF model loads and flies (the full grid takes about a minute; the
    committed data are checked node by node above)."""
    from plugin.tf.model import load_tf
    at, _ = models
    eng = tmp_path / "cf6-copy"
    shutil.copytree(ROOT / "engines" / "cf6-class", eng)
    shutil.copytree(ROOT / "engines" / "gexx", tmp_path / "gexx")     # the maps it refers to
    (eng / "tf.toml").unlink()
    proc = cli("tf-generate", str(eng), "--alts", "0,20000", "--machs", "0,0.5")
    assert "4 flight conditions" in proc.stdout
    text = (eng / "tf.toml").read_text()
    assert "engine_data_sha256" in text and "generator_version" in text and "date" in text
    tf = load_tf(eng, at)
    inp = condition(at, 10000.0, 0.3, 0.7)
    _, a = at.initial_state(inp)
    _, b = tf.initial_state(inp)
    assert b.n1_pct == pytest.approx(a.n1_pct, rel=0.02)
    bad = cli("tf-generate", str(eng), "--alts", "0", check=False)
    assert bad.returncode == 2 and "at least two increasing" in bad.stderr


@pytest.mark.slow
def test_comparison_plot_script(tmp_path):
    """scripts/plot_tf_vs_aerothermo.py draws both engines' traces in six panels."""
    import subprocess
    import sys
    out = tmp_path / "tf.svg"
    proc = subprocess.run([sys.executable, str(ROOT / "scripts" / "plot_tf_vs_aerothermo.py"),
                           str(out)], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    svg = out.read_text()
    assert svg.startswith("<svg") and svg.count("<polyline") == 12
    assert svg.count('stroke="#1f77b4"') == 6 and svg.count('stroke="#ff7f0e"') == 6


@pytest.mark.parametrize("disa_degR", [-30.0, 30.0])
def test_off_standard_days_by_similarity(models, disa_degR):
    """Temperature is not a grid dimension: the baselines are corrected quantities (AIR4548B
    4.5.1.1: against corrected fuel flow and Mach), so a cold or hot day enters through theta2.
    At ISA -30 and +30 degR, idle to maximum at three flight conditions: N1, N2, EGT within 2 %,
    net thrust within 2 % (as the steady test), fuel within 2.5 % (2.2 % at 35,000 ft M0.8 idle on
    the cold day); at flight idle as the steady test (IDLE_TOL; worst here on the hot day: fuel
    +4.3 % at 20,000 ft M0.5, thrust 2.7 % at sea level M0.5, 158 lbf)."""
    from plugin.atmosphere import flight_condition
    from plugin.interfaces import engine_inputs
    at, tf = models
    for alt, mach in ((0.0, 0.5), (20000.0, 0.5), (35000.0, 0.8)):
        for lever in (0.0, 0.5, 1.0):
            fc = flight_condition(alt, mach, disa_degR, at.p.inlet_recovery)
            inp = engine_inputs(lever, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach,
                                on_ground=False)
            steady_pair_agrees(at, tf, inp, **(IDLE_TOL if lever == 0.0 else dict(fuel=0.025)))
