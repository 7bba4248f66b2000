#!/usr/bin/env python3
"""Draws docs/random-walk-convergence.svg from the photon angular distributions measured by
`cargo run --release -p cherenkov-physics --example walk_convergence` and tabulated in
docs/validation.md ("Random-walk convergence"): one line per step-limit factor, before and after the
Geant4-like step limits. Standard library only: `python3 docs/figures/walk_convergence_svg.py`."""
import pathlib
import re

root = pathlib.Path(__file__).resolve().parents[2]
text = (root / "docs/validation.md").read_text()
section = text[text.index("## Random-walk convergence"):]
section = section[: section.index("\n## ", 5)]


def tables(md):
    """The angle tables of the section (rows '| a-b | x % | ... |'), with their header factors."""
    out, cur, head = [], None, None
    for line in md.splitlines():
        if line.startswith("| angle to the initial direction"):
            head = [c.strip() for c in line.strip("|").split("|")[1:]]
            cur = {"head": head, "rows": []}
            out.append(cur)
        elif cur is not None and re.match(r"\| \d+-\d+ \|", line):
            cells = [c.strip() for c in line.strip("|").split("|")]
            lo, hi = map(float, cells[0].split("-"))
            cur["rows"].append(((lo + hi) / 2, [float(c.rstrip(" %")) for c in cells[1:]]))
        elif cur is not None and line.strip() == "" and cur["rows"]:
            cur = None
    return out


W, H, M = 760, 300, 50
panels = tables(section)
titles = ["after (Geant4-like step limits)", "before (commit 51af09f)"]
colours = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e"]
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="11">',
       '<rect width="100%" height="100%" fill="white"/>']
pw = (W - 3 * M) / 2
ymax = max(v for p in panels for _, vs in p["rows"] for v in vs) * 1.1
for k, p in enumerate(panels[:2]):
    x0 = M + k * (pw + M)
    y0, ph = 30, H - 80
    svg.append(f'<text x="{x0 + pw / 2}" y="18" text-anchor="middle">{titles[k]}</text>')
    svg.append(f'<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="black"/>')
    for a in range(0, 181, 30):
        x = x0 + pw * a / 180
        svg.append(f'<text x="{x}" y="{y0 + ph + 14}" text-anchor="middle">{a}</text>')
    svg.append(f'<text x="{x0 + pw / 2}" y="{y0 + ph + 30}" text-anchor="middle">photon angle to the initial direction (degrees)</text>')
    for v in range(0, int(ymax) + 1, 5):
        y = y0 + ph * (1 - v / ymax)
        svg.append(f'<text x="{x0 - 4}" y="{y + 4}" text-anchor="end">{v}%</text>')
    for j, name in enumerate(p["head"]):
        pts = " ".join(f'{x0 + pw * a / 180:.1f},{y0 + ph * (1 - vs[j] / ymax):.1f}' for a, vs in p["rows"])
        svg.append(f'<polyline points="{pts}" fill="none" stroke="{colours[j % 5]}" stroke-width="1.5"/>')
        svg.append(f'<text x="{x0 + pw - 8}" y="{y0 + 14 + 13 * j}" text-anchor="end" fill="{colours[j % 5]}">step limits {name}</text>')
svg.append("</svg>")
(root / "docs/random-walk-convergence.svg").write_text("\n".join(svg) + "\n")
print("wrote docs/random-walk-convergence.svg from", len(panels), "tables")
