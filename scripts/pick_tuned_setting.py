#!/usr/bin/env python3
"""Picks one inference setting from the validation scores of a grid (scripts/evaluate-corpus.sh).

  pick_tuned_setting.py [--accel_limit A] < CANDIDATES

CANDIDATES: one line per setting, tab-separated: a label, its validation MPJPE (mm) and its
validation acceleration error (m/s^2). Prints the chosen line's label.

Without --accel_limit: the lowest MPJPE (the first of equals). With it: the lowest MPJPE among
the settings whose acceleration error is at most A; when none is, the lowest acceleration error.
Why a limit: MPJPE alone prefers a narrow decoder fusion window that follows the noisy input
closely, which raises the acceleration error above the smoother's it is compared against
(docs/evaluation.md, "Tuning"); the limit makes "no jerkier than the tuned smoother" part of
the choice instead of a figure read off afterwards.
"""
import argparse
import math
import sys


def parse(lines):
    """[(label, mpjpe, accel)] of the non-blank lines; a malformed line is a ValueError."""
    out = []
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        parts = line.rstrip("\n").split("\t")
        if len(parts) != 3:
            raise ValueError(f"line {n}: want label<TAB>mpjpe<TAB>accel, got {line.strip()!r}")
        label, m, a = parts
        try:
            mpjpe, accel = float(m), float(a)
        except ValueError:
            raise ValueError(f"line {n}: scores of {label!r} are not numbers: {m!r}, {a!r}") from None
        if not (math.isfinite(mpjpe) and math.isfinite(accel)):
            raise ValueError(f"line {n}: scores of {label!r} are not finite: {m}, {a}")
        out.append((label, mpjpe, accel))
    return out


def pick(candidates, accel_limit=None):
    """The chosen candidate (see the module's comment); ties keep the first."""
    if not candidates:
        raise ValueError("no candidates")
    if accel_limit is None:
        return min(candidates, key=lambda c: c[1])
    within = [c for c in candidates if c[2] <= accel_limit]
    if within:
        return min(within, key=lambda c: c[1])
    return min(candidates, key=lambda c: c[2])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--accel_limit", type=float, default=None,
                        help="most acceleration error (m/s^2) a chosen setting may have")
    args = parser.parse_args()
    try:
        chosen = pick(parse(sys.stdin), args.accel_limit)
    except ValueError as e:
        print(f"pick_tuned_setting: {e}", file=sys.stderr)
        return 1
    print(chosen[0])
    return 0


if __name__ == "__main__":
    sys.exit(main())
