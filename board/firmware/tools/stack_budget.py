#!/usr/bin/env python3
"""Worst-case stack of one control cycle of the Cortex-M7 firmware, from the call graph.

Functions compiled by the project come with GCC's own frame sizes and call edges
(-fcallgraph-info=su: the .ci files); library functions that have none (newlib's libm,
memcpy, libgcc) are bounded from the linked image's disassembly: the prologue's push,
vpush and sub sp give the frame, bl / blx <label> and tail-call branches the callees. The
bound is the longest path from the entry (the periodic hook) plus the exception frame the
core pushes on entry. An indirect call, a dynamic frame or recursion on a reachable path
has no static bound: the script says so and fails instead of guessing.

  stack_budget.py --elf image.elf --ci-dir build/ --entry SysTick_Handler --budget 16384
"""
import argparse
import pathlib
import re
import subprocess
import sys

# The exception frame with the FP context (FPCCR.ASPEN, the reset default, with the FPU in
# use): r0-r3, r12, lr, pc, xpsr + s0-s15, fpscr, a reserved word = 26 words, plus up to 4
# bytes of alignment (CCR.STKALIGN).
EXCEPTION_FRAME = 26 * 4 + 4

NODE_RE = re.compile(r'^node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE_RE = re.compile(r'^edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
SIZE_RE = re.compile(r'\\n(\d+) bytes \((static|dynamic|bounded|dynamic,bounded)\)')


def symbol_of(title):
    # A static function's title is "file:symbol"; a global function's the symbol.
    return title.rsplit(":", 1)[-1] if ":" in title and not title.startswith("_Z") else title


def read_callgraph(ci_dir):
    frames, edges = {}, {}
    for ci in pathlib.Path(ci_dir).rglob("*.ci"):
        for line in ci.read_text().splitlines():
            m = NODE_RE.match(line)
            if m:
                s = SIZE_RE.search(m.group(2))
                if s:
                    frames[symbol_of(m.group(1))] = (int(s.group(1)), s.group(2))
                continue
            m = EDGE_RE.match(line)
            if m:
                edges.setdefault(symbol_of(m.group(1)), set()).add(symbol_of(m.group(2)))
    return frames, edges


FUNC_RE = re.compile(r"^[0-9a-f]+ <([^>]+)>:$")
INSN_RE = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")


def register_count(regs):
    n = 0
    for part in regs.split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(b[1:]) - int(a[1:]) + 1
        elif part:
            n += 1
    return n


def read_disassembly(objdump, elf):
    """Per function: (frame bytes or None when dynamic, callees, has_indirect_call)."""
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True, capture_output=True,
                         text=True).stdout
    functions, current = {}, None
    for line in out.splitlines():
        m = FUNC_RE.match(line)
        if m:
            current = functions.setdefault(m.group(1), {"frame": 0, "dynamic": False, "callees": set(),
                                                        "indirect": False, "insns": 0})
            continue
        m = INSN_RE.match(line)
        if not m or current is None:
            continue
        op, args = m.group(2), m.group(3).split(";")[0].strip()
        current["insns"] += 1
        if op in ("push", "push.w", "stmdb", "stmdb.w") and (op.startswith("push") or args.startswith("sp!")):
            regs = re.search(r"\{([^}]*)\}", args)
            if regs:
                current["frame"] += 4 * register_count(regs.group(1))
        elif op in ("str", "str.w", "strd") and re.search(r"\[sp,\s*#-(\d+)\]!", args):
            current["frame"] += int(re.search(r"\[sp,\s*#-(\d+)\]!", args).group(1))
        elif op in ("vpush", "vstmdb") and (op == "vpush" or args.startswith("sp!")):
            regs = re.search(r"\{([^}]*)\}", args)
            if regs:
                n = register_count(regs.group(1))
                current["frame"] += (8 if regs.group(1).strip().startswith("d") else 4) * n
        elif op in ("sub", "sub.w", "subw") and re.match(r"sp,\s*(sp,\s*)?#", args):
            current["frame"] += int(re.search(r"#(\d+)", args).group(1))
        elif op in ("sub", "sub.w") and re.match(r"sp,\s*(sp,\s*)?r", args):
            current["dynamic"] = True
        elif op in ("mov", "mov.w") and re.match(r"sp,\s*r", args):
            current["dynamic"] = True  # sp set from a computed value (alloca, VLA)
        if op in ("bl", "blx") and "<" in args:
            current["callees"].add(re.search(r"<([^>+]+)", args).group(1))
        elif op in ("blx",) and args.startswith("r"):
            current["indirect"] = True
        elif (op.startswith("b.") or op in ("b", "b.w")) and "<" in args:
            target = re.search(r"<([^>]+)>", args).group(1)
            if "+" not in target and target in functions and functions[target] is not current:
                current["callees"].add(target)  # a tail call to another function's entry
            elif "+" not in target and target not in functions:
                current["callees"].add(target)  # forward tail call, resolved later
        elif op in ("bx", "mov", "ldr", "ldr.w", "pop", "ldmia.w", "ldmia") and re.match(r"(pc,|r\d+$)", args) \
                and op == "bx" and args != "lr":
            current["indirect"] = True  # bx rN other than the return
    # Forward "tail calls" that turned out to be local labels are not functions.
    for f in functions.values():
        f["callees"] = {c for c in f["callees"] if c in functions}
    return functions


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--ci-dir", required=True, help="where the -fcallgraph-info=su .ci files are")
    ap.add_argument("--entry", default="SysTick_Handler")
    ap.add_argument("--budget", type=int, default=16384)
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--painted", type=int, help="the run's painted high-water mark (bytes): must not exceed the bound")
    args = ap.parse_args()

    frames, edges = read_callgraph(args.ci_dir)
    if not frames:
        sys.exit("stack_budget: no .ci files with frame sizes under " + args.ci_dir)
    disassembly = read_disassembly(args.objdump, args.elf)
    problems = []

    def node(name):
        """(frame, callees, source) of a function, from GCC where it has it, else the image."""
        if name in frames:
            size, kind = frames[name]
            if kind.startswith("dynamic") and kind != "dynamic,bounded":
                problems.append(f"{name}: dynamic frame (GCC)")
            callees = edges.get(name, set())
            if "__indirect_call" in callees:
                problems.append(f"{name}: indirect call (GCC call graph)")
            # The image is the ground truth of direct calls: GCC's edges to a name the image
            # does not hold cannot be taken (a call must resolve at link time; GCC may name
            # a libcall it later replaced, e.g. __aeabi_ldivmod for __aeabi_uldivmod), and
            # the image's own calls of the function are added.
            linked = {c for c in callees if c in disassembly}
            if name in disassembly:
                linked |= disassembly[name]["callees"]
                if disassembly[name]["indirect"]:
                    problems.append(f"{name}: indirect call (disassembly)")
            return size, linked, "gcc"
        d = disassembly.get(name)
        if d is None:
            problems.append(f"{name}: neither in the call graph nor in the image")
            return 0, set(), "?"
        if d["dynamic"]:
            problems.append(f"{name}: dynamic frame (disassembly)")
        if d["indirect"]:
            problems.append(f"{name}: indirect call (disassembly)")
        return d["frame"], d["callees"], "image"

    memo, on_path = {}, []

    def worst(name):
        if name in memo:
            return memo[name]
        if name in on_path:
            problems.append("recursion: " + " -> ".join(on_path[on_path.index(name):] + [name]))
            return 0, [name]
        on_path.append(name)
        frame, callees, source = node(name)
        best, best_path = 0, []
        for c in sorted(callees):
            depth, path = worst(c)
            if depth > best:
                best, best_path = depth, path
        on_path.pop()
        memo[name] = (frame + best, [f"{name} ({frame} B, {source})"] + best_path)
        return memo[name]

    depth, path = worst(args.entry)
    total = depth + EXCEPTION_FRAME
    reached = len(memo)
    from_image = sum(1 for n in memo if n not in frames)
    print(f"stack: worst path from {args.entry} ({reached} functions reached, {from_image} bounded from the image's "
          f"disassembly, the rest from GCC's -fcallgraph-info=su):")
    for p in path:
        print("  " + p)
    print(f"stack: {depth} B of frames + {EXCEPTION_FRAME} B exception frame = {total} B "
          f"(budget {args.budget} B, {100.0 * total / args.budget:.1f} %)")
    failed = False
    if problems:
        print("stack: NO STATIC BOUND:")
        for p in sorted(set(problems)):
            print("  " + p)
        failed = True
    if total > args.budget:
        print(f"stack: over budget by {total - args.budget} B")
        failed = True
    if args.painted is not None:
        print(f"stack: painted high-water mark of the run {args.painted} B")
        if args.painted > total:
            print("stack: the run used more than the static bound: the analysis missed a path")
            failed = True
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
