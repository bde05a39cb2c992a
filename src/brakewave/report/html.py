"""The shared page of every report: template, style sheet, the little JavaScript of the toggles,
and small HTML helpers.

Everything is a pure function of its arguments returning a string. The page is self-contained:
no external style sheet, script, font or image, so it opens offline and can be sent as one
file. Every piece of user text (scenario and vehicle names, descriptions) passes through
:func:`esc`.
"""

from __future__ import annotations

import html
import math
from collections.abc import Iterable, Sequence

__all__ = [
    "card",
    "cards",
    "esc",
    "fmt",
    "page",
    "section",
    "table",
]

#: Style sheet of every report (inlined).
CSS = """
:root { --ink:#1f2933; --muted:#616e7c; --line:#d9e2ec; --accent:#1f6feb; --bg:#f7f9fb; }
* { box-sizing: border-box; }
body { margin:0; font:15px/1.5 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;
  color:var(--ink); background:var(--bg); }
header { background:#102a43; color:#f0f4f8; padding:1.2rem 2rem; }
header h1 { margin:0; font-size:1.5rem; } header p { margin:.3rem 0 0; color:#bcccdc; }
main { max-width:1180px; margin:0 auto; padding:1rem 2rem 3rem; }
section { background:#fff; border:1px solid var(--line); border-radius:8px; padding:1rem 1.3rem;
  margin:1rem 0; }
section h2 { margin:.1rem 0 .6rem; font-size:1.15rem; }
.lead { color:var(--muted); margin-top:0; }
section.notes { border-color:#f0b429; background:#fffbea; }
section.notes li { margin:.2rem 0; }
.cards { display:grid; grid-template-columns:repeat(auto-fill,minmax(170px,1fr)); gap:.7rem; }
.card { border:1px solid var(--line); border-radius:6px; padding:.55rem .7rem; }
.card .v { font-size:1.35rem; font-weight:600; } .card .k { color:var(--muted); font-size:.82rem; }
.card .n { color:var(--muted); font-size:.78rem; }
table { border-collapse:collapse; font-size:.88rem; margin:.4rem 0; }
th, td { border-bottom:1px solid var(--line); padding:.25rem .6rem; text-align:left; }
td.num, th.num { text-align:right; font-variant-numeric:tabular-nums; }
figure.chart { margin:.6rem 0 1rem; } figure.chart svg { width:100%; height:auto; display:block; }
figcaption { color:var(--muted); font-size:.85rem; }
.legend { display:flex; flex-wrap:wrap; gap:.3rem; margin:.3rem 0; }
.legend button { font:inherit; font-size:.8rem; border:1px solid var(--line); background:#fff;
  border-radius:4px; padding:.1rem .45rem; cursor:pointer; }
.legend button i { display:inline-block; width:.9em; height:.25em; margin-right:.35em;
  vertical-align:middle; }
.legend button[aria-pressed="false"] { opacity:.4; text-decoration:line-through; }
.legend .all { font-weight:600; }
.grid2 { display:grid; grid-template-columns:repeat(auto-fit,minmax(460px,1fr)); gap:1rem; }
.series-off { display:none; }
svg text { font-family:system-ui,sans-serif; }
pre { background:var(--bg); padding:.6rem; overflow:auto; font-size:.78rem; max-height:28rem; }
details summary { cursor:pointer; color:var(--accent); }
footer { color:var(--muted); font-size:.8rem; text-align:center; padding:1rem; }
@media print { body { background:#fff; } section { break-inside:avoid; } .legend { display:none; } }
"""

#: The only script of a report: legend buttons show and hide the series with the same key in
#: their toggle scope (the closest ``[data-toggle-scope]``).
SCRIPT = """
(function () {
  function scopeOf(el) { return el.closest('[data-toggle-scope]') || document; }
  function setSeries(scope, key, on) {
    scope.querySelectorAll('svg [data-series="' + key + '"]').forEach(function (g) {
      g.classList.toggle('series-off', !on);
    });
    scope.querySelectorAll('button[data-toggle="' + key + '"]').forEach(function (b) {
      b.setAttribute('aria-pressed', on ? 'true' : 'false');
    });
  }
  document.querySelectorAll('button[data-toggle]').forEach(function (button) {
    button.addEventListener('click', function () {
      var on = button.getAttribute('aria-pressed') !== 'true';
      setSeries(scopeOf(button), button.getAttribute('data-toggle'), on);
    });
  });
  document.querySelectorAll('button[data-toggle-all]').forEach(function (button) {
    button.addEventListener('click', function () {
      var scope = scopeOf(button), on = button.getAttribute('data-toggle-all') === 'on';
      scope.querySelectorAll('button[data-toggle]').forEach(function (b) {
        setSeries(scope, b.getAttribute('data-toggle'), on);
      });
    });
  });
  document.documentElement.setAttribute('data-report-ready', 'true');
})();
"""


def esc(text: object) -> str:
    """``text`` as HTML text, quotes included (safe in element content and attribute values)."""
    return html.escape(str(text), quote=True)


def fmt(value: float | None, spec: str = ",.1f", scale: float = 1.0, unit: str = "") -> str:
    """``value / scale`` formatted with ``spec`` and a unit; "n/a" for None or NaN."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    text = format(value if scale == 1.0 else value / scale, spec)
    return f"{text}\u202f{unit}" if unit else text


def card(label: str, value: str, note: str = "") -> str:
    """One key figure: ``value`` (already formatted) with its label and an optional note."""
    extra = f'<div class="n">{esc(note)}</div>' if note else ""
    return (
        f'<div class="card"><div class="v">{esc(value)}</div>'
        f'<div class="k">{esc(label)}</div>{extra}</div>'
    )


def cards(items: Iterable[str]) -> str:
    """A grid of :func:`card` blocks."""
    return f'<div class="cards">{"".join(items)}</div>'


def table(header: Sequence[str], rows: Iterable[Sequence[str]], numeric: Sequence[bool]) -> str:
    """A table of already formatted cells (escaped here); ``numeric`` right-aligns columns."""
    align = ['class="num"' if n else "" for n in numeric]
    head = "".join(f"<th {a}>{esc(h)}</th>" for h, a in zip(header, align, strict=True))
    body = "".join(
        "<tr>" + "".join(f"<td {a}>{esc(c)}</td>" for c, a in zip(r, align, strict=True)) + "</tr>"
        for r in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def section(title: str, body: str, lead: str = "", anchor: str = "") -> str:
    """A titled block of the page; ``body`` is HTML, ``lead`` plain text under the title."""
    ident = f' id="{esc(anchor)}"' if anchor else ""
    intro = f'<p class="lead">{esc(lead)}</p>' if lead else ""
    return f"<section{ident}><h2>{esc(title)}</h2>{intro}{body}</section>"


def page(title: str, subtitle: str, sections: Iterable[str], footer: str = "") -> str:
    """The whole self-contained HTML document (style and script inlined, no external URL)."""
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        '<link rel="icon" href="data:,">'
        f"<title>{esc(title)}</title><style>{CSS}</style></head>\n"
        f"<body><header><h1>{esc(title)}</h1><p>{esc(subtitle)}</p></header>\n"
        f"<main>{''.join(sections)}</main>\n"
        f"<footer>{esc(footer)}</footer>\n"
        f"<script>{SCRIPT}</script></body></html>\n"
    )
