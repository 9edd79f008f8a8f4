"""The compiled kernels (plugin/jit.py) are the same functions as the interpreter runs: the Table A3
run and a regression set of runs through every compiled model, each flown by the engine command
line in a process of its own, once compiled and once with NUMBA_DISABLE_JIT=1, give the same
figures to 1e-9 relative (what the two may differ by: the libm calls the compiler inlines)."""

from __future__ import annotations

import csv
import io
import math
import os
import subprocess
import sys

import pytest

from conftest import ROOT

REL = 1e-9
ABS = 1e-9          # for figures that are zero (a rate at rest, a closed valve)

RUNS = {
    # Table A2 through the seed's TIME0: the GEXX kernels (cycle, volume, control)
    "table_a3": ["engine", "gexx", "--init", "time0", "--at", "0", "pla=100", "--at", "1.04",
                 "pla=70", "--at", "10.02", "pla=100", "--until", "20.04"],
    # the cf6-class turbofan: a slam and a chop at FL200 with bleed (cycle, balance passes,
    # Broyden updates, the EEC and its ratings), and its TF model through the same levers
    "cf6_aerothermo": ["engine", "cf6-class", "--alt-ft", "20000", "--mach", "0.7", "--at", "0",
                       "throttle=0", "bleed=0.04", "--at", "1", "throttle=1", "--at", "6",
                       "throttle=0.2", "--until", "9"],
    "cf6_tf": ["engine", "cf6-class", "--model", "tf", "--alt-ft", "20000", "--mach", "0.7",
               "--at", "0", "throttle=0", "bleed=0.04", "--at", "1", "throttle=1", "--at", "6",
               "throttle=0.2", "--until", "9"],
    # a ground start from rest: the low-speed gas path, then the hand-up to the running engine
    "cf6_start": ["engine", "cf6-class", "--init", "off", "--at", "0", "starter=1", "ignition=1",
                  "--at", "12", "cutoff=0", "--until", "45", "--every", "10"],
    # the TF model's start on its sub-idle tables, and a windmill from rest at FL200
    "cf6_tf_start": ["engine", "cf6-class", "--model", "tf", "--init", "off", "--at", "0",
                     "starter=1", "ignition=1", "--at", "12", "cutoff=0", "--until", "50",
                     "--every", "10"],
    "cf6_windmill": ["engine", "cf6-class", "--alt-ft", "20000", "--mach", "0.7", "--init", "off",
                     "--until", "20", "--every", "10"],
}


# the engine command line with its CSV written at full precision (repr: every bit of a float)
RUNNER = ("import sys, plugin.cli.engine as e; e.fmt = lambda v: str(int(v)) if "
          "isinstance(v, bool) else repr(float(v)) if isinstance(v, float) else str(v); "
          "from plugin.__main__ import main; sys.exit(main(sys.argv[1:]))")


def _run(args: list[str], disable: bool) -> list[dict]:
    env = dict(os.environ)
    env["NUMBA_DISABLE_JIT"] = "1" if disable else "0"
    proc = subprocess.run([sys.executable, "-c", RUNNER, *args, "--csv", "-"], cwd=ROOT,
                          env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    return list(csv.DictReader(io.StringIO(proc.stdout)))


def _number(v: str):
    try:
        return float(v)
    except ValueError:
        return v


@pytest.mark.parametrize("name", sorted(RUNS))
def test_compiled_equals_interpreted(name):
    compiled = _run(RUNS[name], disable=False)
    interpreted = _run(RUNS[name], disable=True)
    assert len(compiled) == len(interpreted) > 10
    worst = (0.0, None)
    for k, (a, b) in enumerate(zip(compiled, interpreted)):
        assert a.keys() == b.keys()
        for col in a:
            x, y = _number(a[col]), _number(b[col])
            if isinstance(x, str) or isinstance(y, str):
                assert x == y, f"row {k} {col}: {x!r} != {y!r}"
                continue
            if math.isnan(x) and math.isnan(y):
                continue
            err = abs(x - y) / max(abs(y), ABS / REL)
            if err > worst[0]:
                worst = (err, (k, col, x, y))
    print(f"{name}: {len(compiled)} rows, worst relative difference {worst[0]:.2e} at {worst[1]}")
    assert worst[0] <= REL, worst


def test_the_kernels_are_compiled_here():
    """The suite runs the kernels compiled (the equality above would hold trivially if numba
    were off in both runs)."""
    code = ("from plugin import jit; from plugin.cycle import turbofan_kernel as K; "
            "print(jit.compiled(), type(K.cycle).__name__)")
    env = dict(os.environ)
    env.pop("NUMBA_DISABLE_JIT", None)
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True,
                         text=True, check=True).stdout.split()
    assert out == ["True", "CPUDispatcher"]
