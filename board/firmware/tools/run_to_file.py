#!/usr/bin/env python3
"""Runs a command (QEMU with the firmware, or the host scenario), writes its output to a file
and echoes it; fails when it exits non-zero, exceeds --timeout seconds or misses an --expect pattern.

  run_to_file.py --out firmware.txt --timeout 120 -- qemu-system-arm ... -kernel image.elf
"""
import argparse
import re
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--expect", action="append", default=[], help="a regular expression the output must match")
    ap.add_argument("command", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    try:
        r = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=args.timeout)
    except subprocess.TimeoutExpired:
        sys.exit(f"run_to_file: {command[0]} did not finish within {args.timeout:g} s")
    with open(args.out, "wb") as f:
        f.write(r.stdout)
    sys.stdout.write(r.stdout.decode(errors="replace"))
    if r.returncode != 0:
        sys.exit(f"run_to_file: {command[0]} exited with {r.returncode}")
    text = r.stdout.decode(errors="replace")
    for pattern in args.expect:
        if not re.search(pattern, text, re.MULTILINE):
            sys.exit(f"run_to_file: the output does not match {pattern!r}")


if __name__ == "__main__":
    main()
