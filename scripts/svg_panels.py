"""One SVG panel of time traces (standard library only), for the scripts/plot_*.py pictures:
lines (name -> [(t, y)]) in their colours, optional dots, y labels at the bottom, middle and top,
time labels at quarters of t_end."""

from __future__ import annotations

W, H, PAD = 420, 230, 60


def panel(x0: float, y0: float, title: str, t_end: float, lines: dict, colours: dict,
          dots: list[tuple[float, float]] = (), unit: str = "") -> str:
    ys = [y for line in lines.values() for _, y in line] + [y for _, y in dots]
    lo, hi = min(ys), max(ys)
    span = (hi - lo) or 1.0
    lo, hi = lo - 0.05 * span, hi + 0.05 * span

    def px(t: float, y: float) -> tuple[float, float]:
        return (x0 + PAD + (W - PAD - 10) * t / t_end,
                y0 + H - 30 - (H - 50) * (y - lo) / (hi - lo))

    parts = [f'<rect x="{x0 + PAD}" y="{y0 + 20}" width="{W - PAD - 10}" height="{H - 50}" '
             'fill="none" stroke="#999"/>',
             f'<text x="{x0 + PAD}" y="{y0 + 14}" font-size="13">{title}</text>']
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
                     f'text-anchor="end">{v:.6g}{suffix}</text>')
    for k in range(5):
        t = t_end * k / 4
        a, _ = px(t, lo)
        parts.append(f'<text x="{a:.1f}" y="{y0 + H - 14}" font-size="10" '
                     f'text-anchor="middle">{t:g} s</text>')
    return "\n".join(parts)
