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
    """Rows Table A3 prints, picked from a full step history of the model.

    The model's row 0 is the TIME0 evaluation; its row k is the end of its step k: the cycle
    evaluated for GEXX iteration k - 1 (TIME0 put the speed back, so the model's step 1 evaluates
    where iteration 0 does), with the fuel, A8 and VSV that evaluation used. MAIN prints an
    iteration's evaluation beside the speed CLM has just integrated and the commands CNTRL has just
    issued: those are the model's next row. Needs sum(steps) + 2 rows.
    """
    def printed(it: int, pla: float, rec: int) -> dict:
        row = dict(history[it + 1], PLA=pla, phase=rec)
        nxt = history[it + 2]
        for key in ("n_rpm", "wf_pph", "a8_in2", "vsv_deg"):
            row[key] = nxt[key]
        return row

    rows = []
    g = -1   # GEXX iteration last run (-1 = TIME0)
    for rec, ((_, pla), n) in enumerate(zip(RECORDS, step_counts())):
        rows.append(printed(g, pla, rec))
        for it in range(n):
            g += 1
            if it % 10 == 0:
                rows.append(printed(g, pla, rec))
    return rows
