#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Worst-case stack of a bare-metal ARM image, from its disassembly.

Usage: tools/mcu-stack.py IMAGE.elf ROOT[,ROOT...] [ROOT[,ROOT...] ...]

Each function's frame is what its prologue reserves (push/stmdb of
registers, vpush, sub sp / subw sp); its callees are its bl/b.w targets
into other functions. An indirect call (blx rN) may reach any function
whose address is stored in the image (a word equal to a Thumb function
address: the vector table, every ops table): a conservative bound. A
recursion is an error (no bound). Each argument is a group of roots that
can be active at once only one at a time (for example every fault handler);
the result is the sum over groups of the deepest root of each group, plus
one exception frame with FPU state (104 bytes) per group after the first.
Prints "worst BYTES" and one line per group with its deepest path.
"""
import re
import subprocess
import sys

EXC_FRAME_FP = 104  # 8 core + 18 FP words (lazy stacking reserves them)


def objdump(elf, *args):
    return subprocess.run(["arm-none-eabi-objdump", *args, elf], check=True,
                          capture_output=True, text=True).stdout


def parse(elf):
    funcs, order = {}, []
    cur = None
    head = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
    ins = re.compile(r"^\s*([0-9a-f]+):\s+(?:[0-9a-f]{4}\s?){1,2}\s+(\S+)\s*(.*)$")
    for line in objdump(elf, "-d", "--no-show-raw-insn").splitlines():
        m = head.match(line)
        if m:
            cur = m.group(2)
            funcs[cur] = {"addr": int(m.group(1), 16), "frame": 0, "calls": set(),
                          "indirect": False, "n": 0}
            order.append(cur)
            continue
        if cur is None:
            continue
        m = re.match(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if not m:
            continue
        op, arg = m.group(2), m.group(3)
        f = funcs[cur]
        f["n"] += 1
        if f["n"] <= 12:
            if op in ("push", "push.w", "stmdb") and ("sp!" in arg or op.startswith("push")):
                regs = re.search(r"\{([^}]*)\}", arg)
                if regs:
                    f["frame"] += 4 * count_regs(regs.group(1))
            elif op in ("vpush", "vstmdb"):
                regs = re.search(r"\{([^}]*)\}", arg)
                if regs:
                    n = count_regs(regs.group(1))
                    f["frame"] += (8 if "d" in regs.group(1) else 4) * n
            elif op in ("sub", "sub.w", "subw") and arg.startswith("sp, #"):
                f["frame"] += int(arg.split("#")[1].split()[0], 0)
            elif op in ("sub", "sub.w") and re.match(r"sp, sp, #", arg):
                f["frame"] += int(arg.split("#")[1].split()[0], 0)
        t = re.match(r"^[0-9a-f]+ <([^>+]+)>", arg)
        if op in ("bl", "blx") and t:
            f["calls"].add(t.group(1))
        elif op in ("b.w", "b") and t and t.group(1) != cur and "+" not in arg:
            f["calls"].add(t.group(1))  # a tail call
        elif op == "blx":
            f["indirect"] = True
    return funcs


def count_regs(spec):
    n = 0
    for part in spec.split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(re.sub(r"\D", "", b)) - int(re.sub(r"\D", "", a)) + 1
        elif part:
            n += 1
    return n


def address_taken(elf, funcs):
    by_addr = {f["addr"]: name for name, f in funcs.items()}
    words = set()
    for line in objdump(elf, "-s", "-j", ".text", "-j", ".isr_vector", "-j", ".data").splitlines():
        m = re.match(r"^ ([0-9a-f]+) ((?:[0-9a-f]{8} ?){1,4})", line)
        if not m:
            continue
        for w in m.group(2).split():
            v = int.from_bytes(bytes.fromhex(w), "little")
            if v & 1 and (v & ~1) in by_addr:
                words.add(by_addr[v & ~1])
    return words


def main():
    elf, groups = sys.argv[1], [g.split(",") for g in sys.argv[2:]]
    funcs = parse(elf)
    targets = address_taken(elf, funcs)
    memo, active = {}, set()

    def worst(name):
        if name in memo:
            return memo[name]
        if name not in funcs:
            return (0, [name + "?"])
        if name in active:
            sys.exit(f"mcu-stack: recursion through {name}: no bound")
        active.add(name)
        f = funcs[name]
        callees = set(f["calls"])
        if f["indirect"]:
            callees |= targets - {"reset_handler"}
        best = (0, [])
        for c in sorted(callees):
            d = worst(c)
            if d[0] > best[0]:
                best = d
        active.discard(name)
        memo[name] = (f["frame"] + best[0], [name] + best[1])
        return memo[name]

    total = 0
    lines = []
    for i, g in enumerate(groups):
        d = max((worst(r) for r in g), key=lambda x: x[0])
        add = d[0] + (EXC_FRAME_FP if i > 0 else 0)
        total += add
        lines.append(f"  {add} bytes: {' > '.join(d[1])}")
    print(f"worst {total}")
    print("\n".join(lines))


main()
