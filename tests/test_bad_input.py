"""Bad input: out-of-range inputs are clamped with a warning naming the limit; malformed engine data
and bad options are refused with exit status 2 and a message naming file and key, no traceback."""

from __future__ import annotations

import shutil

import pytest

from conftest import ROOT, cli, csv_rows


def test_out_of_range_inputs_are_clamped_and_warned():
    proc = cli("engine", "gexx", "--p2-psia", "40", "--t2-degR", "300", "--pamb-psia", "0.5",
                   "--at", "0", "pla=120", "bleed=0.3", "--until", "0.1", "--csv", "-")
    err = proc.stderr
    for text in ("pla = 120 exceeds the maximum 100", "p2 = 40 psia exceeds the maximum 36 psia",
                 "t2 = 300 degR is below the minimum 390 degR",
                 "pamb = 0.5 psia is below the minimum 1 psia",
                 "bleed = 0.3 exceeds the maximum 0.1"):
        assert text in err, err
    rows = csv_rows(proc.stdout)
    assert float(rows[0]["pla"]) == 100.0
    assert float(rows[0]["p2_psia"]) == 36.0
    assert float(rows[0]["t2_degR"]) == 390.0
    assert float(rows[0]["pamb_psia"]) == 1.0
    assert abs(float(rows[0]["bleed_lbm_s"]) - 0.1 * float(rows[0]["w2_lbm_s"])) < 1e-6
    assert len(rows) == 6


def test_lever_clamped_mid_run_warns_once():
    proc = cli("engine", "gexx", "--at", "0.04", "pla=60", "--at", "0.08", "pla=50",
                   "--until", "0.1", "--csv", "-")
    assert proc.stderr.count("is below the minimum 70; set to 70") == 2   # one per distinct value
    rows = csv_rows(proc.stdout)
    assert {float(r["pla"]) for r in rows[3:]} == {70.0}


def copy_gexx(tmp_path):
    dst = tmp_path / "broken"
    shutil.copytree(ROOT / "engines" / "gexx", dst)
    return dst


def edit(path, old, new):
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


@pytest.mark.parametrize("file,old,new,expect", [
    ("engine.toml", "inertia_slug_ft2 = 1.87", "inertia_slug_ft2 = -1.87",
     "key 'shaft.inertia_slug_ft2': -1.87 is outside the allowed range"),
    ("engine.toml", "inertia_slug_ft2 = 1.87", "inertia_slugft2 = 1.87",
     "key 'shaft.inertia_slug_ft2': missing"),
    ("engine.toml", "[nozzle]", "[nozzle]\nthrust_coef = 0.98",
     "key 'nozzle.thrust_coef': unknown key"),
    ("compressor.toml", "wqn = [0.213, ", "wqn = [",
     "key 'xm_ll': expected 14 values, got 15"),
    ("turbine.toml", "x = [26.4, 52.8, 79.2", "x = [26.4, 79.2, 52.8",
     "key 'flow_vs_speed.x': values must be strictly increasing"),
    ("control.toml", "fuel_min_pph = 200.0", "fuel_min_pph = \"200\"",
     "key 'fuel_min_pph': expected a number"),
    ("gas.toml", "gamma_dh = 100.0", "gamma_dh = 100.0\ngamma_dh = 1.0", "not valid TOML"),
])
def test_malformed_engine_data_is_refused(tmp_path, file, old, new, expect):
    folder = copy_gexx(tmp_path)
    edit(folder / file, old, new)
    proc = cli("engine", str(folder), check=False)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert str(folder / file) in proc.stderr
    assert expect in proc.stderr, proc.stderr


def test_missing_file_named(tmp_path):
    folder = copy_gexx(tmp_path)
    (folder / "turbine.toml").unlink()
    proc = cli("engine", str(folder), check=False)
    assert proc.returncode == 2 and "files.turbine" in proc.stderr and "not found" in proc.stderr


@pytest.mark.parametrize("args,expect", [
    (["engine", "no-such-engine"], "no engine.toml there"),
    (["engine", "gexx", "--at", "1", "pla"], "is not KEY=VALUE"),
    (["engine", "gexx", "--at", "soon", "pla=70"], "is not a time"),
    (["engine", "gexx", "--at", "1", "thrust=5"], "is not KEY=VALUE"),
    (["engine", "gexx", "--at", "1", "pla=fast"], "is not a number"),
    (["engine", "gexx", "--dt", "0"], "--dt 0.0: must be between"),
    (["engine", "gexx", "--every", "0"], "--every 0: must be 1 or more"),
    (["engine", "gexx", "--alt-ft", "1000", "--p2-psia", "14"], "not both"),
    (["engine", "gexx", "--alt-ft", "200000"], "outside the standard atmosphere"),
    (["engine", "gexx", "--model", "tf"], "turbofan engines only"),
    (["engine", "cf6-class", "--model", "auto"], "--model auto needs a positive --budget-ms"),
    (["fly", "scripts/b747p_takeoff_roll.xml", "--model", "tf", "--budget-ms", "5"],
     "--budget-ms goes with --model auto only"),
    (["engine", "cf6-class", "--budget-ms", "1"], "--budget-ms goes with --model auto only"),
    (["engine", "gexx", "--at", "1", "starter=2"], "a switch is 0 or 1"),
    (["engine", "gexx", "--at", "1", "start_air_psia=500"], "between 0 and 200 psia"),
    (["engine", "gexx", "--at", "1", "ignition=yes"], "not a number"),
    (["engine", "gexx", "--model", "piston"], "invalid choice"),
    (["engine", "gexx", "--until", "ten"], "invalid float value"),
])
def test_bad_options_exit_2_without_traceback(args, expect):
    proc = cli(*args, check=False)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert expect in proc.stderr, proc.stderr


@pytest.mark.parametrize("args,expect", [
    (["engine", "gexx", "--csv", "/proc/no/such/dir.csv"], "--csv /proc/no/such/dir.csv: cannot write"),
    (["engine", "gexx", "--p2-psia", "2", "--pamb-psia", "14"], "no steady state at this condition"),
    (["engine", "cf6-class", "--p2-psia", "2", "--pamb-psia", "14"], "no steady state at this condition"),
    (["engine", "gexx", "--at", "nan", "pla=80"], "must be a finite number"),
    (["engine", "gexx", "--until", "1e6", "--dt", "1e-4"], "at most 10,000,000 per run"),
    (["engine", "gexx", "--at", "0", "offtake=100"], "no shaft power offtake input"),
    (["engine", "cf6-class", "--init", "time0"], "only the GEXX engine"),
])
def test_more_bad_options(args, expect):
    proc = cli(*args, check=False)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and "Warning" not in proc.stderr
    assert expect in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_events_after_the_end_are_warned():
    proc = cli("engine", "gexx", "--until", "1", "--at", "5", "pla=80")
    assert "fall after the last step" in proc.stderr


def copy_cf6(tmp_path):
    dst = tmp_path / "engines"
    shutil.copytree(ROOT / "engines" / "cf6-class", dst / "cf6-class")
    shutil.copytree(ROOT / "engines" / "gexx", dst / "gexx")    # its maps are shared
    return dst / "cf6-class"


@pytest.mark.parametrize("file,old,new,expect", [
    ("control.toml", "ru_decel = [", "ru_decel = [99.0, ", "expected 7 values, got 8"),
    ("control.toml", "ru_decel = [24.0,", "ru_decel = [60.0,", "must lie below ru_accel"),
    ("engine.toml", "passes = 3 ", "passes = 2.5 ", "must be a whole number of passes"),
    ("engine.toml", "thrust_target_lbf = 58000.0", "thrust_target_lbf = 158000.0",
     "not reachable with this cycle"),
    ("engine.toml", "bpr = 5.15", "bpr = -5.15", "key 'design.bpr': -5.15 is outside"),
])
def test_malformed_turbofan_data_is_refused(tmp_path, file, old, new, expect):
    folder = copy_cf6(tmp_path)
    edit(folder / file, old, new)
    proc = cli("engine", str(folder), check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert expect in proc.stderr, proc.stderr


def test_scaling_a_turbofan_is_refused_clearly(tmp_path):
    folder = tmp_path / "big-fan"
    folder.mkdir()
    (folder / "engine.toml").write_text('kind = "scaled"\nname = "big"\nbase = "cf6-class"\n'
                                        'flow_factor = 1.2\n')
    proc = cli("engine", str(folder), check=False)
    assert proc.returncode == 2 and "sized from its own design data" in proc.stderr
