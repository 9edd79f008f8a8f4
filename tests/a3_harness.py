"""Reproduces how the GEXX program MAIN ran Table A2 (the harness's semantics, not the model's).

MAIN prints one row after TIME0, then per iteration runs CLM and CNTRL, prints when
MOD(ITER, 10) = 0 (ITER restarting at 0 for every &INPUT record), adds DT to a REAL*4 TIME and
loops while TIME < FTIME. A new record prints the current state once before its loop.
"""

from __future__ import annotations

import numpy as np

RECORDS = ((1.0, 100.0), (10.0, 70.0), (20.0, 100.0))   # Table A2: (FTIME, PLA)
DT = np.float32(0.02)


def step_counts() -> list[int]:
    """Steps MAIN ran per record with single-precision TIME accumulation."""
    t = np.float32(0.0)
    counts = []
    for ftime, _ in RECORDS:
        n = 0
        while True:
            n += 1
            t = np.float32(t + DT)
            if not t < np.float32(ftime):
                break
        counts.append(n)
    return counts


def printed_rows(history: list[dict]) -> list[dict]:
    """Rows Table A3 prints, picked from a full step history (row 0 = initial state, row k =
    end of step k) with the PLA of each record."""
    rows = []
    g = 0   # global step index of the last completed step
    for rec, ((_, pla), n) in enumerate(zip(RECORDS, step_counts())):
        rows.append(dict(history[g], PLA=pla, phase=rec))
        for it in range(n):
            g += 1
            if it % 10 == 0:
                rows.append(dict(history[g], PLA=pla, phase=rec))
    return rows
