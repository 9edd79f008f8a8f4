"""The validation report (`python -m plugin qtg`): the runner, results.json, the offline HTML page
and its SVG plots, on a small fake registry (fast); and the real reduced set once (slow)."""

from __future__ import annotations

import json
import math
import re

import pytest
from conftest import cli

from plugin.cli import qtg as qtg_cli
from plugin.qtg import Band, Plot, QtgTest, Result, Series, catalogue
from plugin.svg import nice_ticks, plot_svg

KEYS = {"id", "title", "condition", "measured", "reference", "tolerance", "source", "pass"}


def _steady(ctx) -> list[Result]:
    ctx.progress("computing the fake figures")
    thrust = Plot("Fake slam: net thrust", "time s", "net thrust lbf",
                  [Series("aerothermo", [0.0, 1.0, 2.0, 3.0], [100.0, 900.0, 1000.0, 1000.0])],
                  [Band("take-off thrust +-5 %", 950.0, 1050.0)])
    grid = Plot("Fake grid: N1", "Mach", "N1 %",
                [Series("tf", [0.0, 0.4, 0.8], [90.0, 91.5, 93.0], points=True)],
                [Band("aerothermo +-2 %", [88.0, 89.5, 91.0], [92.0, 93.5, 95.0],
                      x=[0.0, 0.4, 0.8]),
                 Band("limit", 96.0, 96.0)])
    return [
        Result("fake-steady-thrust", "Fake thrust", "sea level, ISA", {"thrust_lbf": 1000.0,
               "tt_s": 1.23456789}, {"thrust_lbf": [950.0, 1050.0]}, "+-5 %", "made up",
               "public", True, [thrust], "aerothermo"),
        Result("fake-steady-peer", "Fake peer", "35,000 ft M0.8", {"n1_pct": 91.5,
               "nan_value": math.nan}, {"n1_pct": 92.0}, "shown beside", "stock B747", "peer",
               None, [grid], "tf"),
        Result("fake-steady-fail", "Fake failing figure", "idle", {"egt_degC": 500.0},
               {"egt_degC": [400.0, 450.0]}, "+-30 C", "made up", "regulatory", False,
               [Plot("Fake EGT", "time s", "EGT degC", [Series("EGT", [0.0, 1.0], [480.0, 500.0])],
                     [Band("limit", [400.0, 400.0], [450.0, 450.0], x=[0.0, 1.0])])],
               "aerothermo"),
    ]


def _boom(ctx) -> list[Result]:
    raise RuntimeError("the fake test broke\nwith a second line")


FAKE = [QtgTest("fake-boom", "A test that raises", _boom),
        QtgTest("fake-steady", "Deterministic fake figures", _steady)]


@pytest.fixture
def fake(monkeypatch):
    monkeypatch.setattr(catalogue, "tests", lambda: list(FAKE))
    return FAKE


def _report(tmp_path, *args, check=True):
    res = cli("qtg", "--out", tmp_path, *args, check=check)
    data = json.loads((tmp_path / "results.json").read_text()) if res.returncode == 0 else None
    page = (tmp_path / "index.html").read_text() if res.returncode == 0 else None
    return res, data, page


def test_results_json_is_what_the_runs_returned(fake, tmp_path):
    res, data, _ = _report(tmp_path)
    expected = _steady(qtg_cli.Context())
    assert [d["id"] for d in data] == ["fake-boom"] + [r.id for r in expected]
    for entry in data:
        assert KEYS <= set(entry)
    for entry, r in zip(data[1:], expected):
        rec = r.record()
        rec["measured"] = {k: (None if isinstance(v, float) and math.isnan(v) else v)
                           for k, v in rec["measured"].items()}
        rec["measured"] = {k: (round(v, 5) if k == "tt_s" else v)
                           for k, v in rec["measured"].items()}
        assert entry == rec
        assert entry["pass"] is r.passed
    assert data[1:] == qtg_cli.records(expected)
    assert data[2]["measured"]["nan_value"] is None       # JSON-safe: null, never NaN
    assert "NaN" not in (tmp_path / "results.json").read_text()


def test_a_raising_test_is_a_failed_result_and_the_run_goes_on(fake, tmp_path):
    res, data, page = _report(tmp_path)
    assert res.returncode == 0
    err = data[0]
    assert err["id"] == "fake-boom" and err["pass"] is False
    assert err["measured"] == {"error": "RuntimeError: the fake test broke"}
    assert len(data) == 4                                  # the next test ran
    lines = res.stdout.splitlines()
    assert any(ln.startswith("fake-boom") and ln.endswith("ERROR") for ln in lines)
    assert any(ln.startswith("fake-steady-thrust") and ln.endswith("PASS") for ln in lines)
    assert any(ln.startswith("fake-steady-fail") and ln.endswith("FAIL") for ln in lines)
    assert any(ln.startswith("fake-steady-peer") and ln.endswith("—") for ln in lines)
    # progress on stderr: a line per test with its elapsed time, and the test's sub-steps
    assert re.search(r"\[1/2\] fake-boom: \d+\.\d s", res.stderr)
    assert re.search(r"\[2/2\] fake-steady: \d+\.\d s, 3 results", res.stderr)
    assert "computing the fake figures" in res.stderr
    assert "RuntimeError: the fake test broke" in page


def test_html_is_offline_with_a_plot_per_figure(fake, tmp_path):
    _, data, page = _report(tmp_path)
    for bad in ("http://", "https://", "<script src", "<link", "<img", "@import", "url(http"):
        assert bad not in page
    plots = [p for r in _steady(qtg_cli.Context()) for p in r.plots]
    svgs = re.findall(r"<svg.*?</svg>", page, re.S)
    assert len(svgs) == len(plots) == page.count("<svg")
    for svg, plot in zip(svgs, plots):
        assert 'class="x-label"' in svg and f">{plot.x_label}</text>" in svg
        assert f">{plot.y_label}</text>" in svg
        assert svg.count('class="band"') == len(plot.bands)
        assert svg.count('class="series"') == len(plot.series)
        assert "<polygon" in svg or "stroke-dasharray" in svg          # the band
        assert "<polyline" in svg or "<circle" in svg                  # the trace
    # the summary at the top, counts, coloured verdicts
    top = page[:page.index("<section")]
    assert "1 pass" in top and "2 fail" in top and "1 without verdict" in top
    assert top.count('<tr class="pass">') == 1 and top.count('<tr class="fail">') == 1
    assert top.count('<tr class="error">') == 1 and top.count('<tr class="none">') == 1
    assert page.count("<section") == len(data)


def test_only_selects_by_prefix(fake, tmp_path):
    _, data, _ = _report(tmp_path / "a", "--only", "fake-st")
    assert [d["id"] for d in data] == ["fake-steady-thrust", "fake-steady-peer", "fake-steady-fail"]
    _, data, _ = _report(tmp_path / "b", "--only", "fake-steady-p", "fake-b")
    assert [d["id"] for d in data] == ["fake-boom", "fake-steady-peer"]


def test_unknown_ids_and_bad_options_exit_2(fake, tmp_path):
    res = cli("qtg", "--out", tmp_path, "--only", "fake-steady", "part99", check=False)
    assert res.returncode == 2 and not (tmp_path / "results.json").exists()
    assert res.stderr.count("\n") == 1
    assert "part99" in res.stderr and "fake-boom" in res.stderr and "fake-steady" in res.stderr
    assert cli("qtg", "--model", "neither", check=False).returncode == 2
    (tmp_path / "file").write_text("")
    assert cli("qtg", "--out", tmp_path / "file", check=False).returncode == 2


def test_models_and_quick_reach_the_context(monkeypatch, tmp_path):
    seen = []
    monkeypatch.setattr(catalogue, "tests", lambda: [
        QtgTest("ctx", "context", lambda ctx: seen.append((ctx.models, ctx.quick)) or [])])
    cli("qtg", "--out", tmp_path, "--model", "tf", "--quick")
    cli("qtg", "--out", tmp_path)
    assert seen == [(("tf",), True), (("aerothermo", "tf"), False)]
    assert json.loads((tmp_path / "results.json").read_text()) == []


def test_plot_svg_draws_axes_bands_traces_and_legend():
    plot = Plot("A & B <plot>", "KCAS kt", "altitude ft",
                [Series("line", [100.0, 200.0, 300.0], [1000.0, math.nan, 3000.0]),
                 Series("dots", [150.0, 250.0], [2000.0, 2500.0], points=True)],
                [Band("wide band", 0.0, 9000.0), Band("per x", [500.0, 600.0], [700.0, 800.0],
                                                         x=[100.0, 300.0]),
                 Band("a line", 4000.0, 4000.0)])
    svg = plot_svg(plot)
    assert svg.startswith("<svg") and svg.endswith("</svg>") and "xmlns" not in svg
    assert "A &amp; B &lt;plot&gt;" in svg
    assert ">KCAS kt</text>" in svg and ">altitude ft</text>" in svg
    assert svg.count("<polygon") == 2 and svg.count('stroke-dasharray="6 3"') == 2  # + legend
    assert svg.count('class="legend"') == 5
    for name in ("line", "dots", "wide band", "per x", "a line"):
        assert f">{name}</text>" in svg
    assert ">9,000</text>" in svg or ">10,000</text>" in svg        # scaled to hold the band
    assert 'xmlns="http://www.w3.org/2000/svg"' in plot_svg(plot, xmlns=True)
    for bad in ("<script", "href", "@font-face", "<image"):
        assert bad not in svg


def test_plot_svg_empty_and_flat():
    assert "<svg" in plot_svg(Plot("empty", "x s", "y m"))
    flat = plot_svg(Plot("flat", "t s", "y", [Series("s", [0.0, 1.0], [5.0, 5.0])]))
    assert "<polyline" in flat
    lo, hi, ticks = nice_ticks(0.0, 44000.0)
    assert (lo, hi) == (0.0, 50000.0) and ticks[1] - ticks[0] == 10000.0


def test_json_safe():
    assert qtg_cli.json_safe({"a": (1.23456789, math.inf), "b": [math.nan, True, None, "x"],
                              3: 7}) == {"a": [1.23457, None], "b": [None, True, None, "x"],
                                         "3": 7}


@pytest.mark.slow
def test_real_quick_report_matches_its_runs(monkeypatch, tmp_path):
    """qtg --quick with the catalogue as it is: results.json holds exactly the results of the
    runs the command made, and every result has a plot with a trace."""
    captured = []
    real = qtg_cli.run_tests

    def spy(*a, **kw):
        got = real(*a, **kw)
        captured.extend(got)
        return got

    monkeypatch.setattr(qtg_cli, "run_tests", spy)
    res = cli("qtg", "--quick", "--out", tmp_path)
    data = json.loads((tmp_path / "results.json").read_text())
    if not catalogue.tests():
        pytest.skip("no qtg test module registered yet")
    assert captured and data == qtg_cli.records(captured)
    for entry, r in zip(data, captured):
        assert KEYS <= set(entry)
        assert (entry["id"], entry["pass"], entry["model"]) == (r.id, r.passed, r.model)
        assert "error" not in r.measured or r.reference, f"{r.id} raised: {r.measured}"
        assert r.plots and any(p.series for p in r.plots), f"{r.id}: no plot with a trace"
    page = (tmp_path / "index.html").read_text()
    assert page.count("<svg") == sum(len(r.plots) for r in captured)
    for bad in ("http://", "https://", "<script src", "<link"):
        assert bad not in page
    assert all(r.id in res.stdout for r in captured)
