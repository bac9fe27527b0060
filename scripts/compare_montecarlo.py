#!/usr/bin/env python3
"""Compare the Table IV/V rms of two `geoloc montecarlo --json` files.

    scripts/compare_montecarlo.py A.json B.json [--labels A B] [--max-ratio R] [--symmetric]

Prints a Markdown table (method, error, rms of A, rms of B, ratio A/B) for
the calibration methods (paper, joint, joint_fused): h and the yaw bias
(Table IV) and the target north/east/up (Table V). With --max-ratio, exits 1
when a ratio exceeds it (--symmetric: when a ratio lies outside
[1/R, R], for "within 5% of each other" use --max-ratio 1.05 --symmetric).
The two files must come from the same scenario, seed and run count.
"""
import argparse
import json
import sys

ERRORS = [("h_m", "h, m"), ("yaw_bias_deg", "δψ, deg"), ("north_m", "north, m"),
          ("east_m", "east, m"), ("up_m", "up, m")]
METHODS = ["paper", "joint", "joint_fused"]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{path}: cannot read the Monte Carlo JSON: {e}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--labels", nargs=2, default=["A", "B"])
    p.add_argument("--max-ratio", type=float)
    p.add_argument("--symmetric", action="store_true")
    args = p.parse_args()
    a, b = load(args.a), load(args.b)
    for key in ("scenario", "seed", "runs"):
        if a.get(key) != b.get(key):
            sys.exit(f"{args.a} and {args.b} differ in {key}: {a.get(key)} vs {b.get(key)}")
    la, lb = args.labels
    print(f"| method | error | {la} rms | {lb} rms | ratio |")
    print("|---|---|---|---|---|")
    worst = []
    for m in METHODS:
        if m not in a or m not in b:
            continue
        for key, name in ERRORS:
            if key not in a[m] or key not in b[m]:
                continue
            ra, rb = a[m][key]["rms"], b[m][key]["rms"]
            ratio = ra / rb if rb > 0 else float("inf")
            print(f"| {m} | {name} | {ra:.3f} | {rb:.3f} | {ratio:.3f} |")
            worst.append((ratio, m, name))
    if not worst:
        sys.exit("no method with Table IV/V errors in both files")
    lo, hi = min(worst)[0], max(worst)[0]
    print(f"\nratios in [{lo:.3f}, {hi:.3f}] over {len(worst)} figures, "
          f"{a.get('runs')} runs, seed {a.get('seed')}")
    if args.max_ratio:
        bad = [w for w in worst
               if w[0] > args.max_ratio or (args.symmetric and w[0] < 1.0 / args.max_ratio)]
        for ratio, m, name in bad:
            print(f"out of bounds: {m} {name} ratio {ratio:.3f}", file=sys.stderr)
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
