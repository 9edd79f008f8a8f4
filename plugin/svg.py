"""SVG pictures, standard library only, nothing external (no fonts, scripts or links):

plot_svg(plot)  a qtg Plot (plugin/qtg) as one <svg> element: axes with tick labels, the axis labels
                (they carry the units), the title, every Series as a line (or markers), every Band
                as a translucent region (a line where lo == hi), a legend; autoscaled over both.
panel(...)      one panel of time traces for the scripts/plot_*.py pictures (PANEL_W x PANEL_H).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING
from xml.sax.saxutils import escape

if TYPE_CHECKING:
    from .qtg import Band, Plot

SVG_NS = "http://www.w3.org/2000/svg"
SERIES_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                  "#7f7f7f", "#bcbd22", "#17becf")
BAND_COLOURS = ("#2ca02c", "#7f7f7f", "#9467bd", "#bcbd22", "#17becf", "#8c564b")
FONT = 'font-family="sans-serif"'


def _attr(text: str) -> str:
    return escape(str(text), {'"': "&quot;"})


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def nice_ticks(lo: float, hi: float, n: int = 5,
               expand: bool = True) -> tuple[float, float, list[float]]:
    """About n round-numbered ticks over lo..hi: (lo, hi, ticks), the range widened to the outer
    ticks when expand, else kept (ticks inside it)."""
    if not (math.isfinite(lo) and math.isfinite(hi)):
        lo, hi = 0.0, 1.0
    if hi < lo:
        lo, hi = hi, lo
    if hi - lo <= 1e-12 * max(1.0, abs(lo), abs(hi)):
        d = abs(lo) * 0.05 or 0.5
        lo, hi = lo - d, hi + d
    raw = (hi - lo) / n
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1.0, 2.0, 2.5, 5.0, 10.0) if m * mag >= raw * (1 - 1e-9))
    if expand:
        a, b = math.floor(lo / step + 1e-9), math.ceil(hi / step - 1e-9)
        lo, hi = a * step, b * step
    else:
        a, b = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
    ticks = [k * step for k in range(a, b + 1)]
    return lo, hi, [0.0 if abs(t) < 1e-9 * step else t for t in ticks]


def tick_label(v: float, step: float) -> str:
    """A tick value with as many decimals as its step needs; thousands grouped."""
    decimals = next((d for d in range(7) if abs(round(step, d) - step) <= 1e-9 * step), 6) \
        if step > 0 else 0
    if abs(v) >= 1e6 or (v != 0 and abs(v) < 1e-4):
        return f"{v:.3g}"
    return f"{v:,.{decimals}f}"


def _band_columns(band: "Band", x_range: tuple[float, float], series_x: list[float] | None):
    """The band as [(x, lo, hi)], None values dropped."""
    lo, hi = band.lo, band.hi
    if not isinstance(lo, (list, tuple)) and not isinstance(hi, (list, tuple)):
        xs = [v for v in (band.x or []) if _finite(v)]
        x0, x1 = (min(xs), max(xs)) if xs else x_range
        return [(x0, lo, hi), (x1, lo, hi)]
    n = len(lo) if isinstance(lo, (list, tuple)) else len(hi)
    los = list(lo) if isinstance(lo, (list, tuple)) else [lo] * n
    his = list(hi) if isinstance(hi, (list, tuple)) else [hi] * n
    xs = band.x
    if xs is None or len(xs) != n:
        if series_x is not None and len(series_x) == n:
            xs = series_x
        else:
            xs = [x_range[0] + (x_range[1] - x_range[0]) * k / max(1, n - 1) for k in range(n)]
    return [(x, a, b) for x, a, b in zip(xs, los, his) if _finite(x) and _finite(a) and _finite(b)]


def _ranges(plot: "Plot"):
    xs = [x for s in plot.series for x in s.x if _finite(x)]
    xs += [x for b in plot.bands for x in (b.x or []) if _finite(x)]
    ys = [y for s in plot.series for x, y in zip(s.x, s.y) if _finite(x) and _finite(y)]
    for b in plot.bands:
        for v in (b.lo, b.hi):
            ys += [y for y in (v if isinstance(v, (list, tuple)) else [v]) if _finite(y)]
    x_range = (min(xs), max(xs)) if xs else (0.0, 1.0)
    if any(s.points for s in plot.series):       # markers clear of the frame
        d = 0.05 * (x_range[1] - x_range[0]) or 0.5
        x_range = (x_range[0] - d, x_range[1] + d)
    if not ys:
        return x_range, (0.0, 1.0)
    lo, hi = min(ys), max(ys)
    pad = 0.02 * (hi - lo)                  # off the frame, but not across zero
    lo = 0.0 if 0.0 <= lo < pad else lo - pad
    hi = 0.0 if -pad < hi <= 0.0 else hi + pad
    return x_range, (lo, hi)


def _legend_rows(names: list[str], width: float, char_px: float = 6.2) -> list[list[tuple]]:
    """Legend entries (index, name, entry width) wrapped into rows no wider than width."""
    rows: list[list[tuple]] = [[]]
    used = 0.0
    for i, name in enumerate(names):
        w = 26 + char_px * len(name) + 14
        if rows[-1] and used + w > width:
            rows.append([])
            used = 0.0
        rows[-1].append((i, name, w))
        used += w
    return rows if rows[0] else []


def plot_svg(plot: "Plot", width: int = 640, height: int = 360, xmlns: bool = False) -> str:
    """plot as an <svg> element (inline in HTML as it is; xmlns=True for a file of its own)."""
    (x_lo, x_hi), (y_lo, y_hi) = _ranges(plot)
    x_lo, x_hi, xticks = nice_ticks(x_lo, x_hi, 6, expand=False)
    y_lo, y_hi, yticks = nice_ticks(y_lo, y_hi, 5)
    xstep = xticks[1] - xticks[0] if len(xticks) > 1 else 1.0
    ystep = yticks[1] - yticks[0] if len(yticks) > 1 else 1.0
    ylabels = [tick_label(v, ystep) for v in yticks]

    entries = ([(s.name, "series", k) for k, s in enumerate(plot.series)]
               + [(b.name, "band", k) for k, b in enumerate(plot.bands)])
    left = 22 + 6.2 * max((len(t) for t in ylabels), default=3) + 8
    right, top = 14, 30
    legend = _legend_rows([e[0] for e in entries], width - left - right)
    bottom = 44 + 16 * len(legend)
    pw, ph = width - left - right, height - top - bottom
    if ph < 40:                                 # many legend rows: grow rather than squash
        height += int(40 - ph)
        ph = 40

    def px(x: float) -> float:
        return left + pw * (x - x_lo) / (x_hi - x_lo)

    def py(y: float) -> float:
        return top + ph - ph * (y - y_lo) / (y_hi - y_lo)

    ns = f' xmlns="{SVG_NS}"' if xmlns else ""
    out = [f'<svg{ns} class="qtg-plot" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" {FONT} font-size="11" role="img">',
           f'<title>{escape(plot.title)}</title>',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text class="title" x="{left:.1f}" y="18" font-size="13" font-weight="bold">'
           f'{escape(plot.title)}</text>']
    # grid and ticks
    for v, lab in zip(yticks, ylabels):
        y = py(v)
        out.append(f'<line x1="{left:.1f}" y1="{y:.1f}" x2="{left + pw:.1f}" y2="{y:.1f}" '
                   'stroke="#e4e4e4"/>')
        out.append(f'<text class="ytick" x="{left - 5:.1f}" y="{y + 4:.1f}" '
                   f'text-anchor="end">{escape(lab)}</text>')
    for v in xticks:
        x = px(v)
        out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{top + ph:.1f}" '
                   'stroke="#e4e4e4"/>')
        out.append(f'<text class="xtick" x="{x:.1f}" y="{top + ph + 15:.1f}" '
                   f'text-anchor="middle">{escape(tick_label(v, xstep))}</text>')
    out.append(f'<rect x="{left:.1f}" y="{top}" width="{pw:.1f}" height="{ph:.1f}" fill="none" '
               'stroke="#666"/>')
    out.append(f'<text class="x-label" x="{left + pw / 2:.1f}" y="{top + ph + 32:.1f}" '
               f'text-anchor="middle">{escape(plot.x_label)}</text>')
    yc = top + ph / 2
    out.append(f'<text class="y-label" x="12" y="{yc:.1f}" text-anchor="middle" '
               f'transform="rotate(-90 12 {yc:.1f})">{escape(plot.y_label)}</text>')

    # bands under the traces (the ranges hold every band and trace: nothing to clip)
    sx = plot.series[0].x if plot.series else None
    band_cols = [_band_columns(b, (x_lo, x_hi), sx) for b in plot.bands]
    is_line = [bool(c) and all(abs(a - b) <= 1e-12 * max(1.0, abs(a)) for _, a, b in c)
               for c in band_cols]
    for k, band in enumerate(plot.bands):
        colour = BAND_COLOURS[k % len(BAND_COLOURS)]
        cols = band_cols[k]
        out.append(f'<g class="band" data-name="{_attr(band.name)}">')
        if is_line[k]:
            pts = " ".join(f"{px(x):.1f},{py(a):.1f}" for x, a, _ in cols)
            out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" '
                       'stroke-width="1.5" stroke-dasharray="6 3"/>')
        elif cols:
            ring = [(x, b) for x, _, b in cols] + [(x, a) for x, a, _ in reversed(cols)]
            pts = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in ring)
            out.append(f'<polygon points="{pts}" fill="{colour}" fill-opacity="0.18" '
                       f'stroke="{colour}" stroke-opacity="0.6" stroke-width="0.8"/>')
        out.append('</g>')
    for k, s in enumerate(plot.series):
        colour = SERIES_COLOURS[k % len(SERIES_COLOURS)]
        out.append(f'<g class="series" data-name="{_attr(s.name)}">')
        if s.points:
            for x, y in zip(s.x, s.y):
                if _finite(x) and _finite(y):
                    out.append(f'<circle cx="{px(x):.1f}" cy="{py(y):.1f}" r="3" '
                               f'fill="{colour}" fill-opacity="0.85"/>')
        else:
            for run in _runs(s.x, s.y):
                if len(run) == 1:                   # a lone point between gaps
                    out.append(f'<circle cx="{px(run[0][0]):.1f}" cy="{py(run[0][1]):.1f}" '
                               f'r="1.6" fill="{colour}"/>')
                    continue
                pts = " ".join(f"{a:.1f},{b:.1f}" for a, b in _thin([(px(x), py(y))
                                                                     for x, y in run]))
                out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" '
                           'stroke-width="1.6"/>')
        out.append('</g>')

    # legend, below the x label
    y = top + ph + 50
    for row in legend:
        x = left
        for i, name, w in row:
            what, k = entries[i][1], entries[i][2]
            if what == "series":
                colour = SERIES_COLOURS[k % len(SERIES_COLOURS)]
                if plot.series[k].points:
                    mark = f'<circle cx="{x + 10:.1f}" cy="{y - 4:.1f}" r="3" fill="{colour}"/>'
                else:
                    mark = (f'<line x1="{x:.1f}" y1="{y - 4:.1f}" x2="{x + 20:.1f}" '
                            f'y2="{y - 4:.1f}" stroke="{colour}" stroke-width="2"/>')
            elif is_line[k]:
                colour = BAND_COLOURS[k % len(BAND_COLOURS)]
                mark = (f'<line x1="{x:.1f}" y1="{y - 4:.1f}" x2="{x + 20:.1f}" '
                        f'y2="{y - 4:.1f}" stroke="{colour}" stroke-width="1.5" '
                        'stroke-dasharray="6 3"/>')
            else:
                colour = BAND_COLOURS[k % len(BAND_COLOURS)]
                mark = (f'<rect x="{x:.1f}" y="{y - 9:.1f}" width="20" height="10" '
                        f'fill="{colour}" fill-opacity="0.25" stroke="{colour}"/>')
            out.append(f'<g class="legend">{mark}<text x="{x + 26:.1f}" y="{y:.1f}">'
                       f'{escape(name)}</text></g>')
            x += w
        y += 16
    out.append('</svg>')
    return "\n".join(out)


def _thin(pts: list[tuple[float, float]], min_px: float = 0.5) -> list[tuple[float, float]]:
    """A line's points less those within min_px of the last one kept (the ends always kept):
    the same picture from a trace of thousands of frames, in a fraction of the text."""
    if len(pts) <= 2:
        return pts
    out = [pts[0]]
    for a, b in pts[1:-1]:
        if abs(a - out[-1][0]) >= min_px or abs(b - out[-1][1]) >= min_px:
            out.append((a, b))
    out.append(pts[-1])
    return out


def _runs(xs, ys):
    """The finite stretches of a trace (a NaN or None breaks the line)."""
    run: list[tuple[float, float]] = []
    for x, y in zip(xs, ys):
        if _finite(x) and _finite(y):
            run.append((x, y))
        elif run:
            yield run
            run = []
    if run:
        yield run


# One panel of time traces (scripts/plot_table_a3.py, scripts/plot_tf_vs_aerothermo.py): lines
# (name -> [(t, y)]) in their colours, optional dots, y labels at the bottom, middle and top, time
# labels at quarters of t_end. The scripts tile panels of PANEL_W x PANEL_H into one <svg>.

PANEL_W, PANEL_H, PANEL_PAD = 420, 230, 60


def panel(x0: float, y0: float, title: str, t_end: float, lines: dict, colours: dict,
          dots: list[tuple[float, float]] = (), unit: str = "") -> str:
    W, H, PAD = PANEL_W, PANEL_H, PANEL_PAD
    ys = [y for line in lines.values() for _, y in line] + [y for _, y in dots]
    lo, hi = min(ys), max(ys)
    span = (hi - lo) or 1.0
    lo, hi = lo - 0.05 * span, hi + 0.05 * span

    def px(t: float, y: float) -> tuple[float, float]:
        return (x0 + PAD + (W - PAD - 10) * t / t_end,
                y0 + H - 30 - (H - 50) * (y - lo) / (hi - lo))

    parts = [f'<rect x="{x0 + PAD}" y="{y0 + 20}" width="{W - PAD - 10}" height="{H - 50}" '
             'fill="none" stroke="#999"/>',
             f'<text x="{x0 + PAD}" y="{y0 + 14}" font-size="13">{escape(title)}</text>']
    for name, line in lines.items():
        pts = " ".join(f"{a:.1f},{b:.1f}" for a, b in (px(t, y) for t, y in line))
        parts.append(f'<polyline points="{pts}" fill="none" stroke="{colours[name]}" '
                     'stroke-width="1.2"/>')
    for t, y in dots:
        a, b = px(t, y)
        parts.append(f'<circle cx="{a:.1f}" cy="{b:.1f}" r="2.2" fill="#d62728"/>')
    suffix = f" {unit}" if unit else ""
    for frac in (0.0, 0.5, 1.0):
        v = lo + frac * (hi - lo)
        _, b = px(0.0, v)
        parts.append(f'<text x="{x0 + PAD - 4}" y="{b + 4:.1f}" font-size="10" '
                     f'text-anchor="end">{v:.6g}{escape(suffix)}</text>')
    for k in range(5):
        t = t_end * k / 4
        a, _ = px(t, lo)
        parts.append(f'<text x="{a:.1f}" y="{y0 + H - 14}" font-size="10" '
                     f'text-anchor="middle">{t:g} s</text>')
    return "\n".join(parts)


def panels_svg(body: list[str], columns: int, rows: int, caption: str) -> str:
    """Panels tiled columns x rows into one standalone SVG file, a caption line below (caption is
    SVG markup: it may hold <tspan>s)."""
    w, h = columns * PANEL_W, rows * PANEL_H
    return (f'<svg xmlns="{SVG_NS}" width="{w}" height="{h + 24}" '
            f'font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>\n'
            + "\n".join(body)
            + f'\n<text x="10" y="{h + 16}" font-size="11">{caption}</text></svg>\n')
