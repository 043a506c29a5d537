#!/usr/bin/env python3
"""Footprint, stack and call-graph checks of a cross-built libroneld against its budgets.

Run by ``make firmware`` once per target. Reads the archive, the compiler's
``-fstack-usage`` (.su) and ``-fcallgraph-info=su`` (.ci) files next to its
objects, an image linked with newlib (``tools/embedded/link_probe.c``) and a
``sizeof`` probe object, then:

* fails on any reference to the heap (malloc family, newlib's ``_malloc_r``
  family, sbrk) or to double precision (``__aeabi_d*``, ``__aeabi_f2d`` and
  friends, ``__adddf3`` and friends, double libm functions), in the archive
  and in the whole linked image;
* fails when the library's code (.text + .rodata) exceeds ``--max-text``;
* fails when ``sizeof(roneld_tracker_t)`` exceeds ``--max-tracker``;
* builds the call graph (library functions from .ci files and the image's
  disassembly, newlib/libgcc functions from the disassembly), fails on
  recursion, indirect calls and dynamic stack, and fails when the deepest
  path from any public function exceeds ``--max-stack`` bytes;
* writes the footprint table to ``--out`` and prints it.

Frames of newlib/libgcc functions (no .su files) are bounded from their
disassembly: the sum of every stack-pointer decrement in the function
(push, vpush, sub sp, pre-indexed stores), an upper bound for loop-free
prologues.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

# Symbols that mean heap use (MISRA C:2012 Dir 4.12, Rule 21.3; newlib's reentrant
# variants and the sbrk it grows the heap with).
HEAP_RE = re.compile(
    r"^_?(malloc|calloc|realloc|free|reallocarray|memalign|aligned_alloc|posix_memalign|valloc"
    r"|pvalloc|malloc_usable_size|sbrk)(_r)?$|^_(malloc|calloc|realloc|free|memalign|sbrk)_r$"
)
# Double precision: ARM RTABI helpers (IHI 0043, 4.1.2), libgcc soft-float names,
# and the double versions of the libm functions.
DOUBLE_RE = re.compile(
    r"^(__aeabi_d\w+|__aeabi_[fi]2d|__aeabi_ui2d|__aeabi_[u]?l2d|__aeabi_f2d"
    r"|__\w+df[23]|__extendsfdf2|__truncdfsf2|__fix\w*df\w*|__float\w*df"
    r"|exp|exp2|expm1|log|log2|log10|log1p|pow|sqrt|cbrt|hypot|sin|cos|tan|asin|acos|atan"
    r"|atan2|sinh|cosh|tanh|floor|ceil|round|lround|trunc|fabs|fmod|frexp|ldexp|modf|rint"
    r"|nearbyint|fmax|fmin|copysign|nan|scalbn)$"
)
PUSH_RE = re.compile(r"^\s*[0-9a-f]+:\s+(push|stmdb|vpush|stmfd)(\.w)?\s+(sp!,\s*)?\{([^}]*)\}")
SUB_SP_RE = re.compile(r"^\s*[0-9a-f]+:\s+sub(\.w|w)?\s+sp,\s*(sp,\s*)?#(\d+)")
SUB_SP_REG_RE = re.compile(r"^\s*[0-9a-f]+:\s+sub(\.w)?\s+sp,\s*(sp,\s*)?(r\d+|ip|fp|sl|lr)\b")
PREINDEX_RE = re.compile(r"^\s*[0-9a-f]+:\s+(str|strd|vstr|vstmdb)\S*\s+[^\[]*\[sp,\s*#-(\d+)\]!")
CALL_RE = re.compile(r"^\s*[0-9a-f]+:\s+(bl|blx|b\.w|b)\s+[0-9a-f]+\s+<([\w.$]+)>")
INDIRECT_RE = re.compile(r"^\s*[0-9a-f]+:\s+(blx)\s+(r\d+|ip|lr|sl|fp)\b")
FUNC_RE = re.compile(r"^([0-9a-f]+)\s+<([\w.$]+)>:$")
PUBLIC_DECL_RE = re.compile(r"\b(roneld_\w+)\s*\(")


@dataclass
class Function:
    """One function of the call graph."""

    name: str
    frame: int
    exact: bool  # frame from -fstack-usage (True) or from the disassembly (False)
    calls: set[str] = field(default_factory=set)
    indirect: bool = False
    dynamic: bool = False


def run(cmd: list[str]) -> str:
    """Output of a tool; a failing tool stops the check with its message."""
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        sys.exit(f"footprint: {' '.join(cmd)} failed:\n{proc.stderr}")
    return proc.stdout


def register_bytes(reglist: str) -> int:
    """Bytes pushed by a register list such as 'r4, r5, lr' or 'd8-d10' or 's16-s17'."""
    total = 0
    for part in (p.strip() for p in reglist.split(",")):
        if not part:
            continue
        size = 8 if part.startswith("d") else 4
        if "-" in part:
            lo, hi = part.split("-")
            total += size * (int(hi.lstrip("rsd")) - int(lo.lstrip("rsd")) + 1)
        else:
            total += size
    return total


def disassembly(objdump: str, elf: Path) -> dict[str, Function]:
    """Functions of a linked image with a stack bound and their direct callees."""
    funcs: dict[str, Function] = {}
    current: Function | None = None
    for line in run([objdump, "-d", "--no-show-raw-insn", str(elf)]).splitlines():
        m = FUNC_RE.match(line)
        if m:
            current = Function(m.group(2), 0, False)
            funcs[current.name] = current
            continue
        if current is None:
            continue
        if m := PUSH_RE.match(line):
            if m.group(1) in ("push", "vpush") or m.group(3):
                current.frame += register_bytes(m.group(4))
        elif m := SUB_SP_RE.match(line):
            current.frame += int(m.group(3))
        elif SUB_SP_REG_RE.match(line):
            current.dynamic = True
        elif m := PREINDEX_RE.match(line):
            current.frame += int(m.group(2))
        if m := CALL_RE.match(line):
            target = m.group(2)
            if "+" not in target and target != current.name:
                current.calls.add(target)
        elif INDIRECT_RE.match(line):
            current.indirect = True
    return funcs


def library_graph(objdir: Path) -> dict[str, Function]:
    """Library functions with their exact frames (.su) and callees (.ci)."""
    funcs: dict[str, Function] = {}
    for su in sorted(objdir.glob("*.su")):
        for line in su.read_text().splitlines():
            where, size, kind = line.split("\t")
            name = where.rsplit(":", 1)[1]
            fn = Function(name, int(size), True)
            fn.dynamic = "dynamic" in kind and "bounded" not in kind
            funcs[name] = fn
    for ci in sorted(objdir.glob("*.ci")):
        for m in re.finditer(
            r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', ci.read_text()
        ):
            # static functions are titled "file.c:name"
            src, dst = m.group(1).rsplit(":", 1)[-1], m.group(2).rsplit(":", 1)[-1]
            if src in funcs:
                if dst == "__indirect_call":
                    funcs[src].indirect = True
                else:
                    funcs[src].calls.add(dst)
    return funcs


def worst_path(
    name: str, graph: dict[str, Function], memo: dict[str, tuple[int, list[str]]], stack: list[str]
) -> tuple[int, list[str]]:
    """Deepest stack from `name` down, and the path; exits on recursion."""
    if name in memo:
        return memo[name]
    if name in stack:
        sys.exit(f"footprint: FAIL: recursion {' -> '.join(stack[stack.index(name) :] + [name])}")
    fn = graph.get(name)
    if fn is None:
        sys.exit(f"footprint: FAIL: no stack information for {name} (called from {stack[-1]})")
    best: tuple[int, list[str]] = (0, [])
    stack.append(name)
    for callee in sorted(fn.calls):
        depth = worst_path(callee, graph, memo, stack)
        if depth[0] > best[0]:
            best = depth
    stack.pop()
    memo[name] = (fn.frame + best[0], [name] + best[1])
    return memo[name]


def section_sizes(size_tool: str, lib: Path) -> dict[str, int]:
    """Bytes of code, constants, data and bss over every object of the archive."""
    totals = {"text": 0, "rodata": 0, "data": 0, "bss": 0}
    for line in run([size_tool, "-A", str(lib)]).splitlines():
        parts = line.split()
        if len(parts) < 2 or not parts[1].isdigit():
            continue
        name, size = parts[0], int(parts[1])
        for kind in totals:
            if name == f".{kind}" or name.startswith(f".{kind}."):
                totals[kind] += size
    return totals


def symbol_sizes(nm: str, obj: Path) -> dict[str, int]:
    """Sizes of the objects defined in the sizeof probe."""
    sizes: dict[str, int] = {}
    for line in run([nm, "-S", str(obj)]).splitlines():
        parts = line.split()
        if len(parts) == 4:
            sizes[parts[3]] = int(parts[1], 16)
    return sizes


def public_functions(headers: Path) -> set[str]:
    """Names of the functions declared in the public headers."""
    names: set[str] = set()
    for header in sorted(headers.glob("*.h")):
        text = re.sub(r"/\*.*?\*/", "", header.read_text(), flags=re.S)
        text = re.sub(r"^\s*#.*$", "", text, flags=re.M)
        names.update(PUBLIC_DECL_RE.findall(text))
    return names


def forbidden(symbols: set[str]) -> tuple[list[str], list[str]]:
    """Heap and double-precision symbols among `symbols`."""
    return (
        sorted(s for s in symbols if HEAP_RE.match(s)),
        sorted(s for s in symbols if DOUBLE_RE.match(s)),
    )


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--arch", required=True, help="target name for the table")
    ap.add_argument("--tool-prefix", default="arm-none-eabi-", help="binutils prefix")
    ap.add_argument("--lib", type=Path, required=True, help="the cross-built libroneld.a")
    ap.add_argument("--objdir", type=Path, required=True, help="folder of its .o/.su/.ci files")
    ap.add_argument("--elf", type=Path, required=True, help="image linked with newlib")
    ap.add_argument("--sizeof-obj", type=Path, required=True, help="sizeof probe object")
    ap.add_argument("--headers", type=Path, required=True, help="public header folder")
    ap.add_argument("--max-text", type=int, required=True, help="bytes of code + constants")
    ap.add_argument("--max-tracker", type=int, required=True, help="bytes of roneld_tracker_t")
    ap.add_argument("--max-stack", type=int, required=True, help="bytes of worst-case stack")
    ap.add_argument("--out", type=Path, required=True, help="where to write the table")
    return ap


def symbol_failures(pre: str, lib: Path, elf: Path) -> list[str]:
    """Heap and double precision, in the library and in the linked image."""
    failures = []
    lib_undef = {
        ln.split()[-1]
        for ln in run([f"{pre}nm", "-u", str(lib)]).splitlines()
        if ln.strip().startswith("U ")
    }
    elf_syms = {
        ln.split()[-1] for ln in run([f"{pre}nm", str(elf)]).splitlines() if len(ln.split()) >= 2
    }
    for where, syms in (
        ("libroneld.a references", lib_undef),
        ("the linked image holds", elf_syms),
    ):
        heap, double = forbidden(syms)
        if heap:
            failures.append(f"heap: {where} {', '.join(heap)}")
        if double:
            failures.append(f"double precision: {where} {', '.join(double)}")
    return failures


@dataclass
class StackBound:
    """The call graph from the public functions and its deepest path."""

    graph: dict[str, Function]
    deepest: tuple[int, list[str]]
    per_entry: dict[str, int]
    reached: set[str]


def stack_bound(
    pre: str, elf: Path, objdir: Path, headers: Path, failures: list[str]
) -> StackBound:
    """The worst-case stack over the call graph; missing public functions, indirect calls and
    dynamic stack go to ``failures``."""
    graph = disassembly(f"{pre}objdump", elf)
    lib = library_graph(objdir)
    for name, fn in lib.items():
        if name in graph:
            fn.calls |= graph[name].calls  # libcalls the .ci file does not list
        graph[name] = fn
    entries = sorted(public_functions(headers) & set(lib))
    missing = sorted(public_functions(headers) - set(lib))
    if missing:
        failures.append(f"public functions not in the library: {', '.join(missing)}")
    memo: dict[str, tuple[int, list[str]]] = {}
    deepest: tuple[int, list[str]] = (0, [])
    per_entry: dict[str, int] = {}
    for entry in entries:
        per_entry[entry] = worst_path(entry, graph, memo, [])[0]
        if per_entry[entry] > deepest[0]:
            deepest = memo[entry]
    reached: set[str] = set()
    todo = list(entries)
    while todo:
        name = todo.pop()
        if name not in reached:
            reached.add(name)
            todo.extend(graph[name].calls)
    for name in sorted(reached):
        if graph[name].indirect:
            failures.append(f"indirect call in {name} (the stack bound needs a static call graph)")
        if graph[name].dynamic:
            failures.append(f"dynamic stack in {name} (alloca or a VLA)")
    return StackBound(graph, deepest, per_entry, reached)


def footprint_lines(
    args: argparse.Namespace, sizes: dict[str, int], tracker: int, result: int, stack: StackBound
) -> list[str]:
    """The footprint table, without its result line."""
    code = sizes["text"] + sizes["rodata"]
    graph, deepest, per_entry = stack.graph, stack.deepest, stack.per_entry
    externals = sorted(n for n in stack.reached if not graph[n].exact)
    return [
        f"footprint of libroneld for {args.arch} (budgets of docs/EMBEDDED.md)",
        f"  {'item':<34}{'bytes':>8}{'budget':>9}",
        f"  {'code (.text)':<34}{sizes['text']:>8}",
        f"  {'constants (.rodata)':<34}{sizes['rodata']:>8}",
        f"  {'code + constants':<34}{code:>8}{args.max_text:>9}",
        f"  {'data (.data)':<34}{sizes['data']:>8}{0:>9}",
        f"  {'bss (.bss)':<34}{sizes['bss']:>8}{0:>9}",
        f"  {'sizeof(roneld_tracker_t)':<34}{tracker:>8}{args.max_tracker:>9}",
        f"  {'sizeof(roneld_result_t) (caller)':<34}{result:>8}",
        f"  {'worst-case stack':<34}{deepest[0]:>8}{args.max_stack:>9}",
        f"  deepest path: {' -> '.join(deepest[1])}",
        "  frames per function on it: "
        + ", ".join(f"{n} {graph[n].frame}{'' if graph[n].exact else '*'}" for n in deepest[1]),
        "  (* = bound from the disassembly of newlib/libgcc; others from -fstack-usage)",
        f"  newlib/libgcc functions reached: {', '.join(externals) or 'none'}",
        "  stack per public function: "
        + ", ".join(
            f"{n} {per_entry[n]}" for n in sorted(per_entry, key=per_entry.get, reverse=True)
        ),
    ]


def main(argv: list[str] | None = None) -> int:
    """Check one target; exit status 1 names every budget that was broken."""
    args = build_parser().parse_args(argv)
    pre = args.tool_prefix
    # 1. heap and double precision, in the library and in the linked image
    failures = symbol_failures(pre, args.lib, args.elf)
    # 2. sizes
    sizes = section_sizes(f"{pre}size", args.lib)
    code = sizes["text"] + sizes["rodata"]
    if code > args.max_text:
        failures.append(f".text + .rodata {code} B > {args.max_text} B")
    syms = symbol_sizes(f"{pre}nm", args.sizeof_obj)
    tracker = syms.get("roneld_sizeof_tracker", -1)
    result = syms.get("roneld_sizeof_result", -1)
    if tracker < 0 or tracker > args.max_tracker:
        failures.append(f"sizeof(roneld_tracker_t) {tracker} B > {args.max_tracker} B")
    # 3. stack over the call graph
    stack = stack_bound(pre, args.elf, args.objdir, args.headers, failures)
    if stack.deepest[0] > args.max_stack:
        failures.append(f"worst-case stack {stack.deepest[0]} B > {args.max_stack} B")
    lines = footprint_lines(args, sizes, tracker, result, stack)
    if sizes["data"] or sizes["bss"]:
        failures.append(
            f"static data {sizes['data']} B, bss {sizes['bss']} B: state must live "
            "in roneld_tracker_t (no global mutable state)"
        )
    lines.append("  result: " + ("PASS" if not failures else "FAIL"))
    lines.extend(f"  FAIL: {f}" for f in failures)
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if failures:
        return 1
    args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
