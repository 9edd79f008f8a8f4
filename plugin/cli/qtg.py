"""`python -m plugin qtg`: the validation report, in the manner of a Qualification Test Guide
(14 CFR Part 60): every objective test of plugin/qtg/catalogue.py run against its reference, a
summary table on stdout, DIR/results.json (one entry per result) and DIR/index.html (static,
offline: the summary at the top, then each result with its figures and plots).

In process: run_catalogue(only, models, quick) -> results of the registered tests, as `qtg` runs
them; select(tests, only) -> the tests to run; run_tests(tests, ctx) -> results (a test that raises
becomes a failed result, the run goes on); write_report(results, out) -> (json, html);
records(results) -> the JSON entries exactly as results.json holds them.
"""

from __future__ import annotations

import argparse
import datetime
import html
import json
import math
import sys
import time
from pathlib import Path

from .. import paths
from ..qtg import MODELS, Context, QtgTest, Result, catalogue
from ..svg import plot_svg
from .common import UsageError, guarded

MODEL_CHOICES = {"aerothermo": ("aerothermo",), "tf": ("tf",), "both": MODELS}
SIG_DIGITS = 6                      # floats in results.json


def add_parser(sub) -> None:
    ap = sub.add_parser("qtg", help="run the objective tests and write the validation report",
                        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", metavar="DIR", help="report folder (default logs/qtg/ of the "
                    "current folder)")
    ap.add_argument("--only", nargs="+", metavar="ID", default=None,
                    help="run only the tests whose id starts with one of these (e.g. part60-1f1)")
    ap.add_argument("--model", choices=tuple(MODEL_CHOICES), default="both",
                    help="engine model(s) to test (default both)")
    ap.add_argument("--quick", action="store_true",
                    help="a reduced set of conditions (for the test suite)")
    ap.set_defaults(func=guarded(main))


# --- the runner -------------------------------------------------------------------------------

def _matches(test: QtgTest, o: str) -> bool:
    """o names this test: a prefix of its id, or its id and more (a prefix of its results' ids,
    as `part60-1f1` for the test `part60-1f`)."""
    return test.id.startswith(o) or o.startswith(test.id)


def select(tests: list[QtgTest], only: list[str] | None) -> list[QtgTest]:
    """The tests named by only (prefixes; all of them without only); an id that names nothing is
    a usage error listing the known ids."""
    if not only:
        return list(tests)
    unknown = [o for o in only if not any(_matches(t, o) for t in tests)]
    if unknown:
        known = ", ".join(t.id for t in tests) or "none registered"
        raise UsageError(f"unknown test id {', '.join(unknown)} (known: {known})")
    return [t for t in tests if any(_matches(t, o) for o in only)]


def _kept(test: QtgTest, results: list[Result], only: list[str] | None) -> list[Result]:
    """A test's results that only asks for: all of them when only names the whole test, else those
    whose id starts with what it names (and an error result, which carries the test's id)."""
    if not only or any(test.id.startswith(o) for o in only):
        return results
    return [r for r in results if r.id == test.id or any(r.id.startswith(o) for o in only)]


def error_result(test: QtgTest, exc: BaseException, ctx: Context) -> Result:
    """A test that raised: a failed result holding the exception's one-line text."""
    text = f"{type(exc).__name__}: {exc}".splitlines()[0] if str(exc) else type(exc).__name__
    return Result(id=test.id, title=test.title, condition="the test raised before its end",
                  measured={"error": text}, reference={}, tolerance="", source="", kind="error",
                  passed=False, model=",".join(ctx.models))


def run_tests(tests: list[QtgTest], ctx: Context, stream=None,
              only: list[str] | None = None) -> list[Result]:
    """Every test in order, progress on stream (stderr): a line as each test starts and one with
    its elapsed time as it ends; ctx.progress(text) lines in between. Returns the results (with
    only: those it names, see select)."""
    stream = stream or sys.stderr
    results: list[Result] = []
    n = len(tests)
    for i, test in enumerate(tests, 1):
        tag = f"[{i}/{n}] {test.id}"
        print(f"{tag}: {test.title}", file=stream, flush=True)
        t0 = time.perf_counter()
        ctx.progress = lambda text, t0=t0: print(
            f"      {text} ({time.perf_counter() - t0:.1f} s)", file=stream, flush=True)
        try:
            got = test.run(ctx)
            if not isinstance(got, list) or not all(isinstance(r, Result) for r in got):
                raise TypeError(f"run() returned {type(got).__name__}, not a list of Result")
        except Exception as exc:             # reported as a result, never swallowed
            got = [error_result(test, exc, ctx)]
        finally:
            ctx.progress = lambda text: None
        got = _kept(test, got, only)
        dt = time.perf_counter() - t0
        results.extend(got)
        print(f"{tag}: {dt:.1f} s, {_counts_text(got)}", file=stream, flush=True)
    return results


def run_catalogue(only: list[str] | None = None, models: tuple[str, ...] = MODELS,
                  quick: bool = False, stream=None) -> list[Result]:
    """The registered tests (those only names) run with a fresh Context: what `qtg` reports."""
    return run_tests(select(catalogue.tests(), only), Context(models=models, quick=quick),
                     stream, only)


def verdict(res: Result) -> str:
    if res.passed is None:
        return "—"
    if res.kind == "error":
        return "ERROR"
    return "PASS" if res.passed else "FAIL"


def counts(results: list[Result]) -> dict[str, int]:
    return {"pass": sum(r.passed is True for r in results),
            "fail": sum(r.passed is False for r in results),
            "no verdict": sum(r.passed is None for r in results)}


def _counts_text(results: list[Result]) -> str:
    c = counts(results)
    return (f"{len(results)} result{'s' * (len(results) != 1)}: {c['pass']} pass, "
            f"{c['fail']} fail, {c['no verdict']} without verdict")


# --- results.json -----------------------------------------------------------------------------

def json_safe(v):
    """v with floats rounded to SIG_DIGITS significant digits, NaN and infinities as None,
    tuples as lists, numpy scalars as Python numbers, anything else unknown as its text."""
    if v is None or isinstance(v, (bool, str)):
        return v
    if isinstance(v, int):
        return v
    if isinstance(v, float):
        return float(f"{v:.{SIG_DIGITS}g}") if math.isfinite(v) else None
    if isinstance(v, dict):
        return {str(k): json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    if hasattr(v, "item"):                   # numpy scalar
        return json_safe(v.item())
    if hasattr(v, "tolist"):                 # numpy array
        return json_safe(v.tolist())
    return str(v)


def records(results: list[Result]) -> list[dict]:
    """results.json's entries: Result.record(), JSON-safe."""
    return [json_safe(r.record()) for r in results]


# --- summary ----------------------------------------------------------------------------------

def _short(v) -> str:
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        return f"{v:.0f}" if 1e3 <= abs(v) < 1e7 else f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_short(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} {_short(x)}" for k, x in v.items()) + "}"
    return str(v)


def _clip(text: str, n: int) -> str:
    return text if len(text) <= n else text[:n - 1] + "…"


def measured_vs_reference(res: Result) -> str:
    parts = []
    for k, v in res.measured.items():
        if k in res.reference:
            parts.append(f"{k} {_short(v)} vs {_short(res.reference[k])}")
        else:
            parts.append(f"{k} {_short(v)}")
    for k, v in res.reference.items():
        if k not in res.measured:
            parts.append(f"{k} ref {_short(v)}")
    return "; ".join(parts)


def summary_table(results: list[Result]) -> str:
    head = ("id", "model", "measured vs reference", "tolerance", "result")
    rows = [(r.id, r.model or "", _clip(measured_vs_reference(r), 72), _clip(r.tolerance, 36),
             verdict(r)) for r in results]
    widths = [max([len(h)] + [len(row[i]) for row in rows]) for i, h in enumerate(head)]
    line = "  ".join("{:<%d}" % w for w in widths)
    out = [line.format(*head).rstrip(), line.format(*("-" * w for w in widths))]
    out += [line.format(*row).rstrip() for row in rows]
    return "\n".join(out)


# --- index.html -------------------------------------------------------------------------------

STYLE = """
body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 1100px; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; vertical-align: top;
         font-size: 13px; }
th { background: #f0f0f0; }
tr.pass td.verdict { background: #d8f0d8; color: #14601e; font-weight: bold; }
tr.fail td.verdict, tr.error td.verdict { background: #f6d5d5; color: #8a1414; font-weight: bold; }
tr.none td.verdict { background: #eeeeee; color: #555; }
span.pass { color: #14601e; font-weight: bold; } span.fail { color: #8a1414; font-weight: bold; }
section { border-top: 2px solid #ddd; margin-top: 1.5em; padding-top: 0.5em; }
section.fail h2, section.error h2 { color: #8a1414; }
.plots svg { margin: 0.3em 0.6em 0.3em 0; border: 1px solid #eee; }
.meta { color: #555; font-size: 13px; }
"""


def _row_class(res: Result) -> str:
    return {"PASS": "pass", "FAIL": "fail", "ERROR": "error"}.get(verdict(res), "none")


def _cell(v) -> str:
    return html.escape(_short(v)) if v is not None else ""


def html_report(results: list[Result], *, title: str = "Engine validation report",
                info: str = "") -> str:
    """The report page: standalone, no network resource of any kind (styles and plots inline)."""
    e = html.escape
    c = counts(results)
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           f"<title>{e(title)}</title>", f"<style>{STYLE}</style></head><body>",
           f"<h1>{e(title)}</h1>"]
    if info:
        out.append(f'<p class="meta">{e(info)}</p>')
    out.append(f'<p><b>{len(results)}</b> results: <span class="pass">{c["pass"]} pass</span>, '
               f'<span class="fail">{c["fail"]} fail</span>, {c["no verdict"]} without verdict '
               "(peer or no public reference).</p>")
    out.append("<table><tr><th>id</th><th>title</th><th>model</th><th>measured vs reference</th>"
               "<th>tolerance</th><th>result</th></tr>")
    for k, r in enumerate(results):
        out.append(f'<tr class="{_row_class(r)}"><td><a href="#r{k}">{e(r.id)}</a></td>'
                   f"<td>{e(r.title)}</td><td>{e(r.model or '')}</td>"
                   f"<td>{e(measured_vs_reference(r))}</td><td>{e(r.tolerance)}</td>"
                   f'<td class="verdict">{e(verdict(r))}</td></tr>')
    out.append("</table>")
    for k, r in enumerate(results):
        out.append(f'<section id="r{k}" class="{_row_class(r)}">')
        out.append(f"<h2>{e(r.id)}: {e(r.title)} — {e(verdict(r))}</h2>")
        out.append(f'<p class="meta">model: {e(r.model or "—")}; reference: {e(r.kind)}</p>')
        out.append(f"<p><b>Condition:</b> {e(r.condition)}</p>")
        out.append("<table><tr><th>quantity</th><th>measured</th><th>reference</th></tr>")
        for key in list(r.measured) + [k2 for k2 in r.reference if k2 not in r.measured]:
            out.append(f"<tr><td>{e(str(key))}</td><td>{_cell(r.measured.get(key))}</td>"
                       f"<td>{_cell(r.reference.get(key))}</td></tr>")
        out.append(f"<tr><th>tolerance</th><td colspan=\"2\">{e(r.tolerance)}</td></tr>")
        out.append(f"<tr><th>source</th><td colspan=\"2\">{e(r.source)}</td></tr></table>")
        if r.plots:
            out.append('<div class="plots">')
            out.extend(plot_svg(p) for p in r.plots)
            out.append("</div>")
        out.append("</section>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def write_report(results: list[Result], out: Path, info: str = "") -> tuple[Path, Path]:
    """DIR/results.json and DIR/index.html; returns their paths."""
    out.mkdir(parents=True, exist_ok=True)
    js, page = out / "results.json", out / "index.html"
    js.write_text(json.dumps(records(results), indent=1, ensure_ascii=False, allow_nan=False)
                  + "\n", encoding="utf-8")
    page.write_text(html_report(results, info=info), encoding="utf-8")
    return js, page


# --- the command ------------------------------------------------------------------------------

def main(args) -> int:
    tests = select(catalogue.tests(), args.only)
    out = Path(args.out) if args.out else paths.logs_dir() / "qtg"
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: not a folder")
    ctx = Context(models=MODEL_CHOICES[args.model], quick=args.quick)
    t0 = time.perf_counter()
    if not tests:
        print("no tests registered", file=sys.stderr)
    results = run_tests(tests, ctx, only=args.only)
    for o in args.only or ():
        if not any(t.id.startswith(o) for t in tests) and not any(r.id.startswith(o)
                                                                 for r in results):
            print(f"warning: --only {o}: no result of that id", file=sys.stderr)
    wall = time.perf_counter() - t0
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    info = (f"{stamp}; models: {', '.join(ctx.models)}; {'quick set; ' if args.quick else ''}"
            f"{len(tests)} tests in {wall:.0f} s")
    js, page = write_report(results, out, info)
    print(summary_table(results))
    print(f"\n{_counts_text(results)}; {len(tests)} test{'s' * (len(tests) != 1)} in {wall:.1f} s")
    print(f"wrote {js} and {page}")
    return 0
