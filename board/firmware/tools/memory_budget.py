#!/usr/bin/env python3
"""Flash and RAM budgets of a Cortex-M7 firmware image, from arm-none-eabi-size -A.

flash = every section stored in flash (.isr_vector, .text with .rodata, the unwind tables,
        and .data's initial values): the ".text + .data" of the budget;
RAM   = .data + .bss (the statically allocated controller is in .bss); the fixed heap kept
        for newlib's stdio and the main stack are reported next to it, not in it.

  memory_budget.py image.elf [--flash-budget 524288] [--ram-budget 262144]
"""
import argparse
import subprocess
import sys

FLASH_SECTIONS = (".isr_vector", ".text", ".ARM.extab", ".ARM.exidx", ".data")
RAM_SECTIONS = (".data", ".bss")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("elf")
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--flash-budget", type=int, default=512 * 1024)
    ap.add_argument("--ram-budget", type=int, default=256 * 1024)
    args = ap.parse_args()
    out = subprocess.run([args.size, "-A", args.elf], check=True, capture_output=True, text=True).stdout
    sections = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            sections[parts[0]] = int(parts[1])
    flash = sum(sections.get(s, 0) for s in FLASH_SECTIONS)
    ram = sum(sections.get(s, 0) for s in RAM_SECTIONS)
    failed = False
    for name, used, budget, parts in (("flash", flash, args.flash_budget, FLASH_SECTIONS),
                                      ("RAM", ram, args.ram_budget, RAM_SECTIONS)):
        detail = " + ".join(f"{s} {sections.get(s, 0)}" for s in parts if s in sections)
        verdict = "ok" if used <= budget else f"OVER BUDGET by {used - budget} B"
        print(f"{name}: {used} B = {detail} (budget {budget} B, {100.0 * used / budget:.1f} %): {verdict}")
        failed = failed or used > budget
    print(f"reserved besides: .heap {sections.get('.heap', 0)} B (newlib stdio, outside the cycle), "
          f".stack {sections.get('.stack', 0)} B (main stack)")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
