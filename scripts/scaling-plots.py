#!/usr/bin/env python3
"""Draws the scaling benchmarks as SVG line charts (no dependencies).

After `cargo bench --bench scaling` (criterion's estimates in
target/criterion/scaling_*) and, optionally, `scripts/bench-memory.sh`
(target/bench-memory.csv), writes docs/bench/scaling_*.svg and prints the
figures as a Markdown table for BENCHMARKS.md.

    python3 scripts/scaling-plots.py [--criterion DIR] [--out DIR]
"""

import argparse
import csv
import json
import math
import os
import sys

COLORS = {"zhu": "#2b7bba", "yang-wang": "#d95f02", "fused": "#1b9e77",
          "run": "#2b7bba", "run --out": "#d95f02", "file": "#7570b3"}

GROUPS = [
    ("scaling_beams", "beams per scan", "us per frame", True),
    ("scaling_mirrors", "mirrors in the room", "us per frame", False),
    ("scaling_clutter", "30 cm boxes in the room", "us per frame", False),
    ("scaling_length", "frames in the recording", "us per frame (detect + track)", False),
]


def read_group(root, group):
    """{series: [(x, us per element)]} from criterion's estimates."""
    series = {}
    base = os.path.join(root, group)
    if not os.path.isdir(base):
        return series
    for fn in sorted(os.listdir(base)):
        fdir = os.path.join(base, fn)
        if fn == "report" or not os.path.isdir(fdir):
            continue
        for param in os.listdir(fdir):
            new = os.path.join(fdir, param, "new")
            try:
                est = json.load(open(os.path.join(new, "estimates.json")))
                bench = json.load(open(os.path.join(new, "benchmark.json")))
            except (OSError, ValueError):
                continue
            n = (bench.get("throughput") or {}).get("Elements", 1)
            us = est["mean"]["point_estimate"] / 1e3 / n
            series.setdefault(fn, []).append((float(param), us))
    for pts in series.values():
        pts.sort()
    return series


def nice_ticks(lo, hi, log):
    if log:
        a, b = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
        return [10 ** k for k in range(a, b + 1)]
    span = hi - lo or 1.0
    step = 10 ** math.floor(math.log10(span / 5))
    for m in (1, 2, 5, 10):
        if span / (step * m) <= 6:
            step *= m
            break
    start = math.floor(lo / step) * step
    return [start + i * step for i in range(int((hi - start) / step) + 2)]


def svg_chart(path, title, xlabel, ylabel, series, logx=False, logy=False):
    w, h, ml, mr, mt, mb = 640, 400, 70, 130, 40, 50
    pts = [p for s in series.values() for p in s]
    if not pts:
        return False
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    x0, x1 = min(xs), max(xs)
    y0, y1 = (min(ys), max(ys)) if logy else (0.0, max(ys) * 1.1)
    if logy:
        y0, y1 = 10 ** math.floor(math.log10(y0)), 10 ** math.ceil(math.log10(y1))
    fx = (lambda v: math.log10(v)) if logx else (lambda v: v)
    fy = (lambda v: math.log10(v)) if logy else (lambda v: v)
    X = lambda v: ml + (fx(v) - fx(x0)) / ((fx(x1) - fx(x0)) or 1) * (w - ml - mr)
    Y = lambda v: h - mb - (fy(v) - fy(y0)) / ((fy(y1) - fy(y0)) or 1) * (h - mt - mb)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" '
           f'font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<text x="{w / 2}" y="22" text-anchor="middle" font-size="14">{title}</text>']
    for t in nice_ticks(y0, y1, logy):
        if y0 <= t <= y1:
            out.append(f'<line x1="{ml}" x2="{w - mr}" y1="{Y(t):.1f}" y2="{Y(t):.1f}" stroke="#ddd"/>')
            out.append(f'<text x="{ml - 6}" y="{Y(t) + 4:.1f}" text-anchor="end">{t:g}</text>')
    xt = sorted({p[0] for p in pts})
    for t in xt:
        out.append(f'<line x1="{X(t):.1f}" x2="{X(t):.1f}" y1="{mt}" y2="{h - mb}" stroke="#eee"/>')
        out.append(f'<text x="{X(t):.1f}" y="{h - mb + 16}" text-anchor="middle">{t:g}</text>')
    out.append(f'<rect x="{ml}" y="{mt}" width="{w - ml - mr}" height="{h - mt - mb}" fill="none" stroke="#444"/>')
    out.append(f'<text x="{(ml + w - mr) / 2}" y="{h - 12}" text-anchor="middle">{xlabel}</text>')
    out.append(f'<text transform="translate(16,{(mt + h - mb) / 2}) rotate(-90)" text-anchor="middle">{ylabel}</text>')
    for k, (name, s) in enumerate(series.items()):
        c = COLORS.get(name, "#666")
        d = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in s)
        out.append(f'<polyline points="{d}" fill="none" stroke="{c}" stroke-width="2"/>')
        for x, y in s:
            out.append(f'<circle cx="{X(x):.1f}" cy="{Y(y):.1f}" r="3" fill="{c}"/>')
        ly = mt + 16 + 18 * k
        out.append(f'<line x1="{w - mr + 10}" x2="{w - mr + 30}" y1="{ly - 4}" y2="{ly - 4}" stroke="{c}" stroke-width="2"/>')
        out.append(f'<text x="{w - mr + 36}" y="{ly}">{name}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--criterion", default="target/criterion")
    ap.add_argument("--memory", default="target/bench-memory.csv")
    ap.add_argument("--out", default="docs/bench")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for group, xlabel, ylabel, log in GROUPS:
        s = read_group(a.criterion, group)
        if not s:
            print(f"{group}: no estimates (run `cargo bench --bench scaling`)", file=sys.stderr)
            continue
        svg = os.path.join(a.out, f"{group}.svg")
        svg_chart(svg, group.replace("_", " "), xlabel, ylabel, s, logx=log, logy=log)
        xs = sorted({x for pts in s.values() for x, _ in pts})
        print(f"\n{group} ({ylabel}; {svg})\n")
        print("| " + xlabel + " | " + " | ".join(s) + " |")
        print("|---" * (len(s) + 1) + "|")
        for x in xs:
            row = [next((f"{y:.1f}" for px, y in s[n] if px == x), "") for n in s]
            print(f"| {x:g} | " + " | ".join(row) + " |")
    if os.path.exists(a.memory):
        rows = list(csv.DictReader(open(a.memory)))
        series = {}
        for r in rows:
            series.setdefault(r["command"], []).append((float(r["frames"]), float(r["peak_mb"])))
            series.setdefault("file", []).append((float(r["frames"]), float(r["file_mb"])))
        for k in series:
            series[k] = sorted(set(series[k]))
        svg = os.path.join(a.out, "memory.svg")
        svg_chart(svg, "peak memory against recording length", "frames", "MB", series)
        print(f"\nmemory (peak resident MB; {svg})\n")
        print("| frames | " + " | ".join(series) + " |")
        print("|---" * (len(series) + 1) + "|")
        for x in sorted({x for pts in series.values() for x, _ in pts}):
            row = [next((f"{y:.0f}" for px, y in series[n] if px == x), "") for n in series]
            print(f"| {x:g} | " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
