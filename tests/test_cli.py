"""The engine command line as a user runs it: CSV layout, keys, the README's commands, bench."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT, cli, csv_rows, run_cli


def test_csv_rows_and_times():
    proc = cli("engine", "gexx", "--dt", "0.01", "--until", "1", "--every", "5",
                   "--at", "0", "throttle=1", "--at", "0.5", "throttle=0.5", "--csv", "-")
    rows = csv_rows(proc.stdout)
    assert [float(r["time_s"]) for r in rows] == pytest.approx([0.05 * k for k in range(21)])
    for col in ("time_s", "pla", "throttle_norm", "phase", "n1_pct", "n2_pct", "thrust_lbf",
                "fuel_flow_pph", "egt_degR", "pnrm_pct", "p3q2", "wf_pph", "a8_in2", "vsv_deg",
                "n_rpm", "ndot_rpm_s", "p3_psia", "w2_lbm_s"):
        assert col in rows[0]
    assert float(rows[0]["pla"]) == 100.0 and float(rows[-1]["pla"]) == 85.0
    assert float(rows[-1]["throttle_norm"]) == 0.5
    assert rows[0]["n1_pct"] == rows[0]["n2_pct"]
    assert float(rows[0]["n1_pct"]) == pytest.approx(100.0 * float(rows[0]["n_rpm"]) / 11652.0)
    assert {r["phase"] for r in rows} == {"run"}
    # the lever step at 0.5 s decelerates the engine; thrust falls
    assert float(rows[-1]["thrust_lbf"]) < float(rows[10]["thrust_lbf"]) - 50.0


def test_summary_and_file_output(tmp_path):
    out = tmp_path / "run.csv"
    proc = cli("engine", "gexx", "--alt-ft", "20000", "--mach", "0.6", "--until", "0.2",
                   "--csv", str(out))
    assert "20000 ft, M0.6" in proc.stdout and "thrust" in proc.stdout
    assert len(out.read_text().splitlines()) == 12


def readme_commands():
    text = (ROOT / "README.md").read_text()
    block = re.search(r"```\n(.*?)```", text, re.S).group(1)
    return [ln for ln in block.splitlines() if ln.strip()]


def test_readme_starts_with_two_commands_and_ci_runs_the_second():
    cmds = readme_commands()
    assert len(cmds) == 2
    ci = [ln for ln in (ROOT / ".ci" / "run").read_text().splitlines()
          if ln.strip() and not ln.startswith("#") and not ln.startswith(("set ", "cd "))]
    assert ci == [cmds[1]]


@pytest.mark.slow
def test_readme_first_command_runs_the_main_job(tmp_path):
    """The README's first command as written, run from a temporary folder (its outputs go to
    logs/ there, not into the checkout's logs/ someone may be reading)."""
    cmd = readme_commands()[0].split()
    assert cmd[0] == "python3" and cmd[1] == "scripts/dev.py"
    proc = subprocess.run([sys.executable, str(ROOT / cmd[1]), *cmd[2:]], cwd=tmp_path,
                          capture_output=True, text=True, timeout=600, env=dict(os.environ))
    assert proc.returncode == 0, proc.stderr
    assert "420.0 s flown" in proc.stdout
    assert "t = " in proc.stderr and "s flown of 420 s" in proc.stderr     # progress lines
    assert len(list((tmp_path / "logs").glob("*_b747p_cold_start_takeoff.rrd"))) == 1
    rows = csv_rows((tmp_path / "logs" / "b747p_cold_start_takeoff.csv").read_text())
    assert float(rows[-1]["time_s"]) == pytest.approx(420.0, abs=0.01)
    ph = "propulsion/engine[{}]/phase"
    assert all(float(rows[0][ph.format(i)]) == 0.0 for i in range(4))      # cold and dark
    # started one after the other, 3, 2, 1, 0, each within 90 s of the previous one running
    t_run = [next(float(r["time_s"]) for r in rows if float(r[ph.format(i)]) == 4.0)
             for i in range(4)]
    assert t_run[3] < t_run[2] < t_run[1] < t_run[0]
    for prev, i in ((None, 3), (3, 2), (2, 1), (1, 0)):
        assert t_run[i] - (2.0 if prev is None else t_run[prev]) < 90.0
    # then a take-off and a climb at climb thrust to 5,000 ft, levelled off near 250 kt, as the
    # README says
    last = rows[-1]
    assert all(float(last[ph.format(i)]) == 4.0 for i in range(4))
    assert float(last["position/h-sl-ft"]) == pytest.approx(5000.0, abs=200.0)
    assert 220.0 < float(last["velocities/vc-kts"]) < 280.0
    climb = [r for r in rows if 1500.0 < float(r["position/h-sl-ft"]) < 4000.0]
    n1 = "propulsion/engine[{}]/n1"             # climb thrust: the rating's N1 (about 94-95 %)
    assert climb and all(93.0 < float(r[n1.format(i)]) < 97.0 for r in climb for i in range(4))
    assert "altitude 49" in proc.stdout or "altitude 50" in proc.stdout    # the summary says so


@pytest.mark.slow
def test_bench_reports_medians_and_machine():
    import json
    proc = cli("bench", "--repeats", "3", "--steps", "100", "--regime-s", "0.6", "--json",
               "--no-startup", "--no-main-job")
    r = json.loads(proc.stdout)
    assert "startup" not in r and "main_job" not in r
    assert r["machine"] and r["repeats"] == 3
    assert r["jsbsim_b747_step_us"] > 0 and r["frame_us"]["aerothermo"] > 0
    assert set(r["engine_step_us"]) == {"gexx/aerothermo", "cf6-class/aerothermo", "cf6-class/tf"}
    # the compiled step kernels alone: all three, each cheaper than its model's whole step
    assert set(r["engine_kernel_us"]) == set(r["engine_step_us"])
    assert all(0 < r["engine_kernel_us"][k] < r["engine_step_us"][k] for k in r["engine_step_us"])
    assert r["frame_us"]["tf"] > 0
    for model in ("aerothermo", "tf"):           # fly's own frame, split per layer
        lay = r["frame_layers_us"][model]
        assert set(lay) == {"bridge", "engines", "rest", "jsbsim"} and all(v > 0 for v in
                                                                            lay.values())
        assert lay["engines"] > lay["bridge"]
    assert r["engine_details"]["cf6-class"]["passes"] == 3
    # below idle the TF engine's regimes are timed too (its table-based torque integration)
    assert {"crank", "start", "run", "windmill", "rundown"} <= \
        set(r["engine_regime_step_us"]["cf6-class/tf"])
    # the readable table, printed from the same result
    import contextlib
    import io
    from plugin.cli.bench import print_table
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        print_table(r)
    table = buf.getvalue()
    assert "machine:" in table and "stock JSBSim B747 step" in table and " x" in table
    assert "four cf6-class TF engines" in table and "per regime" in table
    assert "TF step / aerothermo step" in table and "frame without JSBSim's step" in table
    # every figure in microseconds carries its ratio to the JSBSim step
    lines = [ln for ln in table.splitlines() if " us " in ln and "per layer" not in ln]
    assert lines and all(" x" in ln for ln in lines), lines


@pytest.mark.slow
def test_bench_start_up_compiles_once_then_loads():
    """bench's start-up figures: the main job into a fresh kernel cache says it compiles, and a
    second run, loading that cache, reaches its first frame sooner."""
    from plugin.cli.bench import startup
    st = startup()
    assert st["first_run_said_compiling"] and not st["later_run_said_compiling"], st
    assert 0.0 < st["later_run_s"] < st["first_run_s"], st


@pytest.mark.slow
def test_table_a3_plot_script(tmp_path):
    out = tmp_path / "a3.svg"
    proc = subprocess.run([sys.executable, str(ROOT / "scripts" / "plot_table_a3.py"), str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    svg = out.read_text()
    assert svg.startswith("<svg") and svg.count("<polyline") == 6
    assert svg.count("<circle") == 6 * 104


@pytest.mark.slow
def test_csv_on_stdout_stays_clean_of_jsbsim_messages(tmp_path):
    """fly --csv - in a real process: JSBSim's own console lines (its script events, printed by
    the C++ library) go to stderr, the CSV on stdout is header and numbers only."""
    script = tmp_path / "ad.xml"
    script.write_text((ROOT / "scripts" / "b747p_accel_decel.xml").read_text()
                      .replace('end="45.0"', 'end="6.0"'))
    assert 'end="6.0"' in script.read_text()
    proc = run_cli("fly", "--no-rerun", str(script), "--csv", "-", "--every", "12", cwd=tmp_path)
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("time_s,") and len(lines) == 61
    assert all(ln[0].isdigit() for ln in lines[1:]), [ln for ln in lines if not ln[:1].isdigit()]
    assert "executed" in proc.stderr
