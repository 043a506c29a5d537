"""Mutation testing of libroneld and of the Python rules that decide outcomes.

Usage (from the repository root, after `make venv`)::

    .venv/bin/python tools/mutation/run.py              # every mutant (make mutation)
    .venv/bin/python tools/mutation/run.py --ci         # the bounded subset (make test)
    .venv/bin/python tools/mutation/run.py --only K01 W01 --keep-going

How it stays fast: the C file of each Cython extension module (pyroneld/_core.c and the
others, one per .pyx) and every libroneld object are compiled once into build/mutation/ (the
LDW's kernels, ldw_demo/_*.pyx, too: no mutant touches them); a C
mutant recompiles only the one mutated file and relinks every extension module (each links
libroneld, as setup.py builds them) into a staging copy of the packages
(build/mutation/stage, put first on PYTHONPATH), which the tests then import. A
Python mutant edits the staging copy of its file. The staging copy is made from this
worktree, so the mutants run against the current sources, not a stale install.

A mutant is killed when its test group fails (or times out: a mutant can loop forever);
it survives when the group passes. The run prints one line per mutant, the survivors, and
``mutation score: K/N``; it exits 1 when a survivor is not explained as equivalent in
mutants.py or the libroneld share killed is below --min-score, 2 when the set-up fails (a
snippet not found exactly once, the unmutated build failing its own tests).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import mutants as mutant_list  # noqa: E402

BUILD = Path(os.environ.get("MUTATION_BUILD", ROOT / "build" / "mutation")).resolve()
STAGE = BUILD / "stage"
SRC_DIR = ROOT / "libroneld" / "src"
CC = os.environ.get("CC", "cc")
# The flags of setup.py's libroneld build (plus those setuptools adds), so a mutant is built
# as the package builds the library.
LIB_FLAGS = [
    "-std=c99",
    "-O2",
    "-fno-math-errno",
    "-fwrapv",
    "-fPIC",
    "-DNDEBUG",
    "-I",
    str(ROOT / "libroneld" / "include"),
    "-I",
    str(SRC_DIR),
]
if os.uname().machine in ("x86_64", "AMD64"):
    LIB_FLAGS.append("-DRONELD_X86_DISPATCH=1")
# The extension modules: each pyroneld/<name>.pyx with the C sources of its own (setup.py's
# MODULES).
EXTENSIONS: dict[str, list[str]] = {
    p.stem: (["_floor.c"] if p.stem == "_bench" else [])
    for p in sorted((ROOT / "pyroneld").glob("*.pyx"))
}
# The LDW's compiled kernels: each ldw_demo/<name>.pyx (setup.py's LDW_MODULES). They link no
# libroneld and no mutant touches them, so they are built once into the staging copy.
LDW_EXTENSIONS = [p.stem for p in sorted((ROOT / "ldw_demo").glob("*.pyx"))]
EXT_FLAGS = [
    "-O1",
    "-fwrapv",
    "-fPIC",
    "-DNDEBUG",
    "-I",
    str(ROOT / "pyroneld"),
    "-I",
    str(ROOT / "libroneld" / "include"),
    "-I",
    sysconfig.get_paths()["include"],
]
# setup.py's LDW_CFLAGS: the kernels repeat the Python's double arithmetic (no FMA
# contraction, the C library's functions rather than the compiler's builtins).
LDW_EXT_FLAGS = [*EXT_FLAGS, "-ffp-contract=off", "-fno-builtin"]

# Test groups: what a mutant of each kind runs against, fastest killers first (pytest -x
# stops at the first failure): the boundary tests (tiny maps), the oracle's agreement grid,
# then the rest of the core tests.
# Each group is a list of stages, each stage one pytest run; a mutant killed by a stage skips
# the later ones (collecting the whole group up front costs more than the fast stages).
GROUPS = {
    "core": [["tests/core/test_boundaries.py"], ["tests/oracle"], ["tests/core"]],
    # the lanes-in entry and the reported lanes: their oracle cases and unit tests first
    "lanes": [
        [
            "tests/oracle/test_agreement.py::test_lanes_in_agrees_with_the_reference",
            "tests/oracle/test_edge_frames.py",
            "tests/core/test_lanes_in.py",
        ],
        ["tests/oracle"],
        ["tests/core"],
    ],
    # the robust preset's fixes (ALGORITHM.md 7): their unit tests first
    "robust": [["tests/core/test_robust.py"], ["tests/oracle"], ["tests/core"]],
    "ldw": [
        ["tests/ldw/test_rule_edges.py", "tests/ldw/test_rules.py", "tests/ldw/test_motion.py"]
    ],
    "metrics": [["tests/metrics/test_metric_edges.py", "tests/metrics"]],
}
# --suite old: the suite as it was before the oracle and the boundary tests, for the
# before/after comparison (the same groups without the new files).
NEW_TESTS = [
    "tests/oracle",
    "tests/core/test_boundaries.py",
    "tests/ldw/test_rule_edges.py",
    "tests/metrics/test_metric_edges.py",
]


class SetupError(RuntimeError):
    pass


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, **kw)


def ext_suffix() -> str:
    return sysconfig.get_config_var("EXT_SUFFIX")


def compile_c(src: Path, obj: Path, flags: list[str]) -> None:
    obj.parent.mkdir(parents=True, exist_ok=True)
    res = run([CC, *flags, "-c", str(src), "-o", str(obj)])
    if res.returncode != 0:
        raise SetupError(f"compiling {src} failed:\n{res.stderr}")


def link(objs: list[Path], out: Path) -> None:
    res = run([CC, "-shared", "-o", str(out), *map(str, objs), "-lm"])
    if res.returncode != 0:
        raise SetupError(f"linking {out} failed:\n{res.stderr}")


def extension_c(name: str, package: str = "pyroneld") -> Path:
    """The C file of extension module ``package.name``: cythonized into build/mutation/, or the
    package build's <package>/<name>.c when this venv has no cython."""
    pyx = ROOT / package / f"{name}.pyx"
    cython = Path(sys.executable).with_name("cython")
    if cython.exists():
        out = BUILD / (f"{name}.c" if package == "pyroneld" else f"{package}{name}.c")
        res = run(
            [
                str(cython),
                "-3",
                "-X",
                "boundscheck=False",
                "-X",
                "wraparound=False",
                "-X",
                "embedsignature=True",
                "-I",
                "pyroneld",
                str(pyx.relative_to(ROOT)),
                "-o",
                str(out),
            ]
        )
        if res.returncode != 0:
            raise SetupError(f"cython failed on {pyx.name}:\n{res.stderr}")
        return out
    built = pyx.with_suffix(".c")
    if not built.exists():
        raise SetupError(f"neither cython nor {package}/{built.name}: run `make venv` first")
    if built.stat().st_mtime < pyx.stat().st_mtime:
        raise SetupError(f"{package}/{built.name} is older than {pyx.name}: run `make venv` first")
    return built


def staged_so(name: str) -> Path:
    return STAGE / "pyroneld" / f"{name}{ext_suffix()}"


def link_extensions(ext_objs: dict[str, list[Path]], lib_objs: list[Path]) -> None:
    """Link every extension module into the staging copy, each with ``lib_objs``."""
    for name, objs in ext_objs.items():
        link(objs + lib_objs, staged_so(name))


def prepare() -> tuple[dict[str, Path], dict[str, list[Path]]]:
    """Compile everything once; stage the packages; return the library objects and each
    extension module's own objects."""
    BUILD.mkdir(parents=True, exist_ok=True)  # cython writes into it (a fresh clone has none)
    ext_objs: dict[str, list[Path]] = {}
    for name, extra in EXTENSIONS.items():
        objs = [BUILD / "obj" / f"{name}.o"]
        compile_c(extension_c(name), objs[0], EXT_FLAGS)
        for src in extra:
            obj = BUILD / "obj" / f"{Path(src).stem}.o"
            compile_c(ROOT / "pyroneld" / src, obj, EXT_FLAGS)
            objs.append(obj)
        ext_objs[name] = objs
    lib_objs = {}
    for src in sorted(SRC_DIR.glob("*.c")):
        obj = BUILD / "obj" / f"{src.stem}.o"
        compile_c(src, obj, LIB_FLAGS)
        lib_objs[src.name] = obj
    if STAGE.exists():
        shutil.rmtree(STAGE)
    ignore = shutil.ignore_patterns("*.so", "__pycache__", "*.c", "*.pyx")
    for pkg in ("pyroneld", "ldw_demo"):
        shutil.copytree(ROOT / pkg, STAGE / pkg, ignore=ignore)
    link_extensions(ext_objs, list(lib_objs.values()))
    for name in LDW_EXTENSIONS:
        obj = BUILD / "obj" / f"ldw_demo{name}.o"
        compile_c(extension_c(name, "ldw_demo"), obj, LDW_EXT_FLAGS)
        link([obj], STAGE / "ldw_demo" / f"{name}{ext_suffix()}")
    (BUILD / "baseline").mkdir(exist_ok=True)
    for name in ext_objs:
        shutil.copy2(staged_so(name), BUILD / "baseline" / f"{name}.so")
    return lib_objs, ext_objs


def locate(m: mutant_list.Mutant) -> Path:
    if m.file is not None:
        path = ROOT / m.file
        n = path.read_text().count(m.find)
        if n != 1:
            raise SetupError(f"mutant {m.id}: snippet found {n} times in {m.file}")
        return path
    hits = [(p, p.read_text().count(m.find)) for p in library_sources()]
    hits = [(p, n) for p, n in hits if n]
    if len(hits) != 1 or hits[0][1] != 1:
        where = ", ".join(f"{p.name} x{n}" for p, n in hits) or "nowhere"
        raise SetupError(
            f"mutant {m.id}: snippet must occur once in libroneld/src/*.c and *.h, found"
            f" {where}:\n{m.find}"
        )
    return hits[0][0]


def library_sources() -> list[Path]:
    """Where a libroneld mutant's snippet may be: the library's C files and its private
    headers (the scanning kernels of roneld_rowmax.h are inline functions)."""
    return sorted(SRC_DIR.glob("*.c")) + sorted(SRC_DIR.glob("*.h"))


def including(header: Path) -> list[Path]:
    """The library's C files that include ``header`` by name (a header mutant rebuilds
    them). SetupError when none does."""
    line = f'#include "{header.name}"'
    users = [p for p in sorted(SRC_DIR.glob("*.c")) if line in p.read_text()]
    if not users:
        raise SetupError(f"no libroneld/src/*.c file includes {header.name} directly")
    return users


def pytest_cmd(paths: list[str], old_suite: bool) -> list[str]:
    cmd = [
        str(Path(sys.executable).with_name("pytest")),
        "-x",
        "-q",
        "-p",
        "no:cacheprovider",
        "--no-header",
        "-o",
        "addopts=--import-mode=importlib",
        *paths,
    ]
    # test_memory builds the library from the worktree's sources: it cannot see a mutant
    cmd += ["--ignore", "tests/core/test_memory.py"]
    if old_suite:
        for new in NEW_TESTS:
            cmd += ["--ignore", new]
    return cmd


def _is_new(path: str) -> bool:
    """A test path (a file, folder or node id) inside one of NEW_TESTS."""
    return any(path == new or path.startswith((new + "/", new + "::")) for new in NEW_TESTS)


def stages(group: str, old_suite: bool) -> list[list[str]]:
    out = []
    for stage in GROUPS[group]:
        paths = [p for p in stage if not (old_suite and _is_new(p))]
        if paths:
            out.append(paths)
    return out


def run_group(group: str, old_suite: bool, timeout: float) -> tuple[str, float, int]:
    """Run the stages of a group until one fails: (status, seconds, failing stage or -1)."""
    total = 0.0
    for i, paths in enumerate(stages(group, old_suite)):
        status, dt = run_tests(paths, old_suite, timeout)
        total += dt
        if status != "passed":
            return status, total, i
    return "passed", total, -1


def run_tests(paths: list[str], old_suite: bool, timeout: float) -> tuple[str, float]:
    env = dict(os.environ, PYTHONPATH=str(STAGE), PYTHONDONTWRITEBYTECODE="1")
    env.pop("CI", None)  # a mutant's run never needs the CI-only checks
    t0 = time.monotonic()
    try:
        res = subprocess.run(
            pytest_cmd(paths, old_suite),
            cwd=ROOT,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return "timeout", time.monotonic() - t0
    dt = time.monotonic() - t0
    if res.returncode == 0:
        return "passed", dt
    if res.returncode == 5:  # no tests collected
        raise SetupError(f"no tests collected in {paths}")
    return "failed", dt


def check_stage() -> None:
    env = dict(os.environ, PYTHONPATH=str(STAGE))
    res = subprocess.run(
        [
            sys.executable,
            "-c",
            "import importlib, pyroneld, ldw_demo\n"
            f"for name in {sorted(EXTENSIONS)!r}:\n"
            "    print(importlib.import_module('pyroneld.' + name).__file__)\n"
            "print(ldw_demo.__file__)",
        ],
        cwd=BUILD,
        env=env,
        capture_output=True,
        text=True,
    )
    if res.returncode != 0 or any(str(STAGE) not in line for line in res.stdout.split()):
        raise SetupError(
            f"the staged packages are not the ones imported:\n{res.stdout}{res.stderr}"
        )


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ci", action="store_true", help="only the bounded CI subset")
    ap.add_argument("--only", nargs="+", metavar="ID", help="only these mutants")
    ap.add_argument("--kind", choices=("c", "py", "all"), default="all")
    ap.add_argument(
        "--suite",
        choices=("new", "old"),
        default="new",
        help="old: without the oracle and boundary tests (for before/after)",
    )
    ap.add_argument(
        "--skip-baseline",
        action="store_true",
        help="do not rerun the unmutated build's tests (only right after a run that checked"
        " the same sources)",
    )
    ap.add_argument(
        "--min-score",
        type=float,
        default=0.9,
        help="fail below this share of killed libroneld mutants (default 0.9)",
    )
    return ap


def choose(args: argparse.Namespace) -> list[mutant_list.Mutant]:
    """The mutants the options select, the CI subset first."""
    chosen = [
        m
        for m in mutant_list.ALL
        if (not args.ci or m.ci)
        and (not args.only or m.id in args.only)
        and (args.kind == "all" or (m.file is None) == (args.kind == "c"))
    ]
    chosen.sort(key=lambda m: not m.ci)  # the CI subset first: a cut-short run still has it
    return chosen


def baseline_times(chosen: list[mutant_list.Mutant], args: argparse.Namespace) -> dict[str, float]:
    """Each chosen test group run on the unmutated build: its time, the base of a mutant's
    timeout. SetupError when the unmutated build fails a group."""
    base_times = {}
    for group in sorted({m.tests for m in chosen}):
        if args.skip_baseline:
            base_times[group] = 600.0
            continue
        if args.ci:
            # make test has just run the whole suite on these sources: checking the
            # staged build on the group's first stage is enough to trust its kills
            status, dt = run_tests(stages(group, args.suite == "old")[0], False, 3600)
            base_times[group] = max(dt, 120.0) * 4
        else:
            status, dt, _ = run_group(group, args.suite == "old", timeout=3600)
            base_times[group] = dt
        if status != "passed":
            raise SetupError(f"the unmutated build fails test group {group!r}")
        print(f"baseline {group}: passed in {dt:.1f} s", flush=True)
    return base_times


def build_mutant(
    m: mutant_list.Mutant,
    path: Path,
    mutated: str,
    lib_objs: dict[str, Path],
    ext_objs: dict[str, list[Path]],
) -> None:
    """Put mutant ``m`` (``mutated``, the text of ``path``) into the staging copy: a C
    mutant recompiled and every extension module relinked, a Python mutant's file edited.
    SetupError when it does not build."""
    if m.file is None:
        # each mutant in a directory of its own: a mutated header there is found before
        # libroneld/src's (a quoted #include looks in the including file's directory first)
        here = BUILD / "mut" / m.id
        if here.exists():
            shutil.rmtree(here)
        here.mkdir(parents=True)
        (here / path.name).write_text(mutated)
        rebuilt = [path] if path.suffix == ".c" else including(path)
        new_objs = {}
        for c_file in rebuilt:
            if c_file != path:
                shutil.copy2(c_file, here / c_file.name)
            obj = here / f"{c_file.stem}.o"
            compile_c(here / c_file.name, obj, LIB_FLAGS)
            new_objs[c_file.name] = obj
        objs = [new_objs.get(name, o) for name, o in lib_objs.items()]
        link_extensions(ext_objs, objs)
    else:
        staged = STAGE / m.file
        staged.write_text(mutated)


def restore(m: mutant_list.Mutant) -> None:
    """Undo :func:`build_mutant`."""
    if m.file is None:
        for name in EXTENSIONS:
            shutil.copy2(BUILD / "baseline" / f"{name}.so", staged_so(name))
    else:
        shutil.copy2(ROOT / m.file, STAGE / m.file)


def report(results: list[tuple[mutant_list.Mutant, bool]], min_score: float) -> int:
    """Print the survivors and the scores; 1 for an unexplained survivor or a libroneld
    score below ``min_score``, else 0."""
    survivors = [m for m, k in results if not k]
    c_res = [(m, k) for m, k in results if m.file is None]
    py_res = [(m, k) for m, k in results if m.file is not None]
    if survivors:
        print("survivors:")
        for m in survivors:
            note = f" -- equivalent: {m.equivalent}" if m.equivalent else ""
            print(f"  {m.id}: {m.what}{note}")
    if c_res:
        print(f"libroneld: {sum(k for _, k in c_res)}/{len(c_res)} killed")
    if py_res:
        print(f"python rules: {sum(k for _, k in py_res)}/{len(py_res)} killed")
    killed = sum(k for _, k in results)
    print(f"mutation score: {killed}/{len(results)}")
    unexplained = [m for m in survivors if not m.equivalent]
    c_score = sum(k for _, k in c_res) / len(c_res) if c_res else 1.0
    if unexplained or c_score < min_score:
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    chosen = choose(args)
    try:
        ids = [m.id for m in mutant_list.ALL]
        twice = sorted({i for i in ids if ids.count(i) > 1})
        if twice:  # --only and the report name mutants by id
            raise SetupError(f"mutant ids used twice: {', '.join(twice)}")
        for m in mutant_list.ALL:  # every snippet must still be found, chosen or not
            locate(m)
        lib_objs, ext_objs = prepare()
        check_stage()
        base_times = baseline_times(chosen, args)
    except SetupError as err:
        print(f"mutation: set-up failed: {err}", file=sys.stderr)
        return 2

    results = []
    for m in chosen:
        path = locate(m)
        text = path.read_text()
        mutated = text.replace(m.find, m.replace, 1)
        t0 = time.monotonic()
        try:
            build_mutant(m, path, mutated, lib_objs, ext_objs)
        except SetupError as err:
            print(f"mutation: mutant {m.id} does not build: {err}", file=sys.stderr)
            return 2
        build_dt = time.monotonic() - t0
        timeout = max(60.0, 5.0 * base_times[m.tests])
        status, dt, stage = run_group(m.tests, args.suite == "old", timeout)
        restore(m)
        killed = status != "passed"
        results.append((m, killed))
        by = " ".join(stages(m.tests, args.suite == "old")[stage]) if killed else "-"
        print(
            f"{m.id:4} {'killed' if killed else 'SURVIVED':8} ({status} in {by}, build"
            f" {build_dt:.1f} s, tests {dt:.1f} s)  {m.what}",
            flush=True,
        )
    return report(results, args.min_score)


if __name__ == "__main__":
    sys.exit(main())
