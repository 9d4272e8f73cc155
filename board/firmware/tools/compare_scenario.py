#!/usr/bin/env python3
"""Compares the firmware scenario's printout (QEMU) with the host build's, line by line.

Every line the host prints ("q_cmd <cycle> q1..q7", "min_distance x", "state stay", the
verdict) must appear in the firmware's with the same key; numbers must agree within --tol
(absolute: radians and metres of order 1), words exactly. Lines only the firmware prints
(FPU, stack, ticks) are not compared.

  compare_scenario.py host.txt firmware.txt [--tol 1e-9]
"""
import argparse
import sys


def parse(path):
    lines = {}
    for line in open(path, encoding="utf-8", errors="replace"):
        t = line.split()
        if not t:
            continue
        key = " ".join(t[:2]) if t[0] == "q_cmd" and len(t) > 1 else t[0]
        lines[key] = t[2:] if t[0] == "q_cmd" else t[1:]
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("host")
    ap.add_argument("firmware")
    ap.add_argument("--tol", type=float, default=1e-9)
    args = ap.parse_args()
    host, firmware = parse(args.host), parse(args.firmware)
    if not any(k.startswith("q_cmd") for k in host):
        sys.exit(f"compare: no q_cmd lines in {args.host}")
    errors, worst, compared = [], 0.0, 0
    for key, values in host.items():
        other = firmware.get(key)
        if other is None or len(other) != len(values):
            errors.append(f"{key}: missing or different length in the firmware's output")
            continue
        for a, b in zip(values, other):
            try:
                x, y = float(a), float(b)
            except ValueError:
                if a != b:
                    errors.append(f"{key}: host '{a}', firmware '{b}'")
                continue
            compared += 1
            d = abs(x - y)
            worst = max(worst, d)
            if not d <= args.tol:
                errors.append(f"{key}: host {a}, firmware {b}, |difference| {d:.3g} > {args.tol:g}")
    print(f"compare: {compared} numbers on {len(host)} lines, largest |difference| {worst:.3g} (tolerance {args.tol:g})")
    for e in errors[:20]:
        print("  " + e)
    sys.exit(1 if errors else 0)


if __name__ == "__main__":
    main()
