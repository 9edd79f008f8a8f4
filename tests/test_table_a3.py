"""Table A3: the GEXX engine, driven through Table A2 by the engine command line, reproduces every
printed row of AIR4548B's sample output within the issue's tolerances."""

from __future__ import annotations

import csv

import pytest

from a3_harness import printed_rows, step_counts
from conftest import ROOT, csv_rows, cli

# (Table A3 column, CSV column, tolerance, relative?)
CHECKS = [("PNRM", "pnrm_pct", 0.01, False), ("P3Q2", "p3q2", 0.01, False),
          ("ZVSV2", "vsv_deg", 0.01, False), ("P3", "p3_psia", 0.01, False),
          ("W2", "w2_lbm_s", 0.01, False), ("XNH", "n_rpm", 0.5, False),
          ("ZWFM", "wf_pph", 0.001, True), ("ZA8", "a8_in2", 0.001, True),
          ("XNHDOT", "ndot_rpm_s", 2.0, False)]


@pytest.fixture(scope="module")
def history():
    # Table A2: PLA 100 from TIME0, 70 from TIME = 1.02 (51 steps), 100 from TIME = 10.00.
    # The TIME0 evaluation is the model's t = 0 and the seed evaluates once more at its TIME 0,
    # so the seed's TIME T is the model's T + 0.02 s (see a3_harness.printed_rows).
    proc = cli("engine", "gexx", "--init", "time0", "--at", "0", "pla=100",
                   "--at", "1.04", "pla=70", "--at", "10.02", "pla=100", "--until", "20.04",
                   "--csv", "-")
    return csv_rows(proc.stdout)


def test_single_precision_time_gives_the_seed_step_counts():
    assert step_counts() == [51, 449, 500]


def test_every_printed_row(history):
    with open(ROOT / "tests" / "data" / "table_a3.csv") as fh:
        ref = list(csv.DictReader(fh))
    rows = printed_rows(history)
    assert len(rows) == len(ref) == 104
    failures = []
    for i, (r, h) in enumerate(zip(ref, rows)):
        assert float(r["PLA"]) == h["PLA"] and int(r["phase"]) == h["phase"]
        for a3, col, tol, rel in CHECKS:
            want, got = float(r[a3]), float(h[col])
            err = abs(got - want) / abs(want) if rel else abs(got - want)
            if err > tol:
                failures.append(f"row {i} TIME {r['TIME']} {a3}: table {want}, model {got:.4f}")
    assert not failures, "\n".join(failures)
