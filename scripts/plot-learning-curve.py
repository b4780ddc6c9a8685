#!/usr/bin/env python3
"""Learning curve of a prior's training run as a standalone SVG (no third-party modules).

    scripts/plot-learning-curve.py [LABEL=]RUN_DIR/metrics.csv OUT.svg [LABEL=METRICS.csv ...]

Plots the validation joint error (mm, posterior mean, clean windows) against cumulative
training hours (the csv's per-epoch seconds, summed), one line per run; the first run is
drawn in the strongest colour. Written to OUT.svg.tmp and renamed.
"""
import csv
import os
import sys


def read_curve(path):
    hours, err = [], []
    total = 0.0
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            total += float(row["seconds"])
            value = row["val_joint_error_mm"]
            if value in ("", "nan"):
                continue
            hours.append(total / 3600.0)
            err.append(float(value))
    if not hours:
        sys.exit(f"{path}: no epoch with a validation joint error")
    return hours, err


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    first = tuple(argv[1].split("=", 1)) if "=" in argv[1] else ("this run", argv[1])
    runs = [first] + [tuple(a.split("=", 1)) for a in argv[3:]]
    curves = [(label, *read_curve(path)) for label, path in runs]
    out = argv[2]
    w, h, left, right, top, bottom = 640, 360, 60, 20, 20, 50
    max_x = max(max(c[1]) for c in curves) * 1.05
    max_y = max(max(c[2]) for c in curves) * 1.05
    sx = lambda x: left + (w - left - right) * x / max_x
    sy = lambda y: top + (h - top - bottom) * (1 - y / max_y)
    colours = ["#1f5fbf", "#d9822b", "#3a9a4a", "#9a3a8a"]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<line x1="{left}" y1="{sy(0)}" x2="{w - right}" y2="{sy(0)}" stroke="black"/>',
             f'<line x1="{left}" y1="{sy(0)}" x2="{left}" y2="{top}" stroke="black"/>']
    for i in range(6):
        y = max_y * i / 5
        parts.append(f'<text x="{left - 6}" y="{sy(y) + 4}" text-anchor="end">{y:.0f}</text>')
        x = max_x * i / 5
        parts.append(f'<text x="{sx(x)}" y="{sy(0) + 16}" text-anchor="middle">{x:.2f}</text>')
    parts.append(f'<text x="{(left + w - right) / 2}" y="{h - 10}" text-anchor="middle">training hours (2-core CPU)</text>')
    parts.append(f'<text x="14" y="{(top + h - bottom) / 2}" text-anchor="middle" '
                 f'transform="rotate(-90 14 {(top + h - bottom) / 2})">validation joint error (mm)</text>')
    for k, (label, xs, ys) in enumerate(curves):
        c = colours[k % len(colours)]
        pts = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in zip(xs, ys))
        parts.append(f'<polyline fill="none" stroke="{c}" stroke-width="2" points="{pts}"/>')
        parts.append(f'<text x="{w - right - 4}" y="{top + 14 + 16 * k}" text-anchor="end" fill="{c}">'
                     f'{label}: {ys[-1]:.1f} mm after {xs[-1]:.2f} h</text>')
    parts.append("</svg>\n")
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(parts))
    os.replace(out + ".tmp", out)


if __name__ == "__main__":
    main(sys.argv)
