"""Build and check the source release, then install it where the repository cannot help.

``make dist-check`` runs this with the repository's .venv (which has build, twine and
check-manifest from the ``test`` extra):

1. ``python -m build``: the source release (sdist), then the wheel built from it, as a
   release would make them;
2. ``check-manifest``: every file git tracks is in the sdist or deliberately left out
   (``[tool.check-manifest]`` in pyproject.toml);
3. the contents: the sdist has every source the extension is built from (each
   ``libroneld/src/*.c``, the headers, the .pyx/.pxd/.pyi of pyroneld and ldw_demo,
   ``ldw.dbc``) and none of the C files Cython generates from each .pyx; the wheel has every
   compiled extension module (one per .pyx) with its stub, ``ldw.dbc``, and no C or Cython
   source;
4. a fresh venv in a temporary directory outside the repository: ``pip install`` of the
   sdist (timed; only numpy is pulled in); then from that directory: import, a Tracker on
   one synthetic frame finds both ego lanes, a module of an extra names the extra it needs,
   and ``pyroneld.metrics.culane_f1`` scores with numpy alone; then the ``ldw`` extra is
   added, ``pyroneld --version`` and ``ldw-demo --help`` run, and ``ldw_demo.pipeline``
   imports its compiled kernels;
5. ``twine check --strict`` of the sdist and the wheel.

Exit status 0 when every step passes; the first failure is reported and ends the run.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tarfile
import tempfile
import time
import zipfile
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]

#: The extension modules as (package, name), one per .pyx of pyroneld/ and of ldw_demo/ (the
#: LDW's compiled kernels; setup.py builds each).
EXTENSIONS = sorted(
    (pkg, p.stem) for pkg in ("pyroneld", "ldw_demo") for p in (ROOT / pkg).glob("*.pyx")
)
#: What Cython writes next to each .pyx at build time: never in a release.
GENERATED = {f"{pkg}/{name}.c" for pkg, name in EXTENSIONS}

#: Run in the fresh venv from a directory outside the repository.
SMOKE = r"""
import sys
from pathlib import Path

import numpy as np
import pyroneld
from pyroneld.optional import MissingDependencyError

where = Path(pyroneld.__file__).resolve()
assert "site-packages" in where.parts, f"pyroneld imported from {where}, not the fresh venv"
# two straight ego lines converging upwards, 3 px ridges in maps 1 and 2 of 4
maps = np.zeros((4, 176, 488), np.uint8)
for m, (bottom, top) in ((1, (140.0, 230.0)), (2, (340.0, 260.0))):
    for y in range(176 // 3, 176):
        x = int(top + (bottom - top) * y / 175 + 0.5)
        maps[m, y, x - 1 : x + 2] = (180, 250, 180)
result = pyroneld.Tracker().update(maps)
assert result.left is not None and result.right is not None, result
for lane, drawn in ((result.left, 140.0), (result.right, 340.0)):
    x = lane.a * 175 + lane.b
    assert abs(x - drawn) < 3.0, (x, drawn)
try:
    import pyroneld.culane  # needs the io extra, which is not installed
except MissingDependencyError as error:
    assert "pyroneld[io]" in str(error), error
else:
    sys.exit("pyroneld.culane imported without the io extra installed")
# the metrics need numpy only (their numpy backend): the lanes scored against themselves
import pyroneld.metrics

lanes = [lane.polyline() * (1640 / 488, 590 / 176) for lane in (result.left, result.right)]
score = pyroneld.metrics.culane_f1([lanes], [lanes])
assert (score.tp, score.fp, score.fn) == (2, 0, 0), score
xl, xr = (lane.a * 175 + lane.b for lane in (result.left, result.right))
print(f"smoke: pyroneld {pyroneld.__version__} from {where.parent}: one frame, "
      f"left x={xl:.1f} right x={xr:.1f}; pyroneld.culane without [io]: the extra is named; "
      f"culane_f1 of the lanes against themselves with numpy alone: {score.f1:.3f}")
"""


class CheckError(Exception):
    """A step failed; the message says which and why."""


def run(cmd: list[str], *, cwd: Path = ROOT, quiet: bool = False) -> str:
    """Run ``cmd``; raise :class:`CheckError` with its output when it fails."""
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if done.returncode != 0:
        raise CheckError(f"{' '.join(cmd)} exited {done.returncode}:\n{done.stdout}{done.stderr}")
    if not quiet and done.stdout.strip():
        print(done.stdout.rstrip())
    return done.stdout


def say(message: str) -> None:
    print(f"dist-check: {message}", flush=True)


def build_release(outdir: Path) -> tuple[Path, Path]:
    """``python -m build``: the sdist, then the wheel built from it; returns both."""
    for old in outdir.glob("pyroneld-*"):
        old.unlink()
    run([sys.executable, "-m", "build", "--outdir", str(outdir), str(ROOT)], quiet=True)
    sdists = sorted(outdir.glob("pyroneld-*.tar.gz"))
    wheels = sorted(outdir.glob("pyroneld-*.whl"))
    if len(sdists) != 1 or len(wheels) != 1:
        raise CheckError(f"expected one sdist and one wheel in {outdir}, got {sdists + wheels}")
    for artefact in (sdists[0], wheels[0]):
        say(f"built {artefact.name} ({artefact.stat().st_size / 1024:.0f} KiB)")
    return sdists[0], wheels[0]


def check_sdist(sdist: Path) -> None:
    with tarfile.open(sdist) as tar:
        names = {name.split("/", 1)[1] for name in tar.getnames() if "/" in name}
    need = {
        "pyproject.toml",
        "setup.py",
        "MANIFEST.in",
        "README.md",
        "libroneld/CMakeLists.txt",
        "libroneld/src/roneld_internal.h",
        "libroneld/include/roneld_limits.h",
        "ldw_demo/ldw.dbc",
        "pyroneld/py.typed",
    }
    for pattern in (
        "libroneld/src/*.c",
        "libroneld/include/*.h",
        "pyroneld/*.pyx",
        "pyroneld/*.pxd",
        "pyroneld/*.pyi",
        "pyroneld/*.c",
        "pyroneld/*.h",
        "ldw_demo/*.pyx",
        "ldw_demo/*.pyi",
        "libroneld/cmake/*",
    ):
        need |= {str(p.relative_to(ROOT)) for p in ROOT.glob(pattern)}
    need -= GENERATED
    missing = sorted(need - names)
    if missing:
        raise CheckError(f"the sdist lacks {missing}")
    generated = sorted(GENERATED & names)
    if generated:
        raise CheckError(f"the sdist carries the generated {generated}")
    say(
        f"sdist: {len(names)} files, every build source present, none of the "
        f"{len(GENERATED)} generated .c files"
    )


def check_wheel(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as whl:
        names = set(whl.namelist())
    sources = sorted(n for n in names if n.endswith((".c", ".h", ".pyx")))
    if sources:
        raise CheckError(f"the wheel carries sources it does not need: {sources}")
    for pkg, name in EXTENSIONS:
        if not any(n.startswith(f"{pkg}/{name}.") and n.endswith((".so", ".pyd")) for n in names):
            raise CheckError(f"the wheel has no compiled {pkg}.{name}")
    for need in (
        *(f"{pkg}/{name}.pyi" for pkg, name in EXTENSIONS),
        "pyroneld/py.typed",
        "ldw_demo/ldw.dbc",
        "ldw_demo/py.typed",
    ):
        if need not in names:
            raise CheckError(f"the wheel lacks {need}")
    metadata = next(n for n in names if n.endswith(".dist-info/METADATA"))
    with zipfile.ZipFile(wheel) as whl:
        text = whl.read(metadata).decode()
    requires = [line for line in text.splitlines() if line.startswith("Requires-Dist:")]
    core = [line for line in requires if "extra ==" not in line]
    if len(core) != 1 or "numpy" not in core[0]:
        raise CheckError(f"the core must need numpy only, the wheel requires {core}")
    if "License-Expression: MIT" not in text:
        raise CheckError("the wheel's metadata has no License-Expression")
    say(
        f"wheel: {len(names)} files, {len(EXTENSIONS)} compiled extension modules and their "
        f"stubs, no C/Cython source; "
        f"core requirement: {core[0].split(':', 1)[1].strip()}"
    )


def fresh_venv(sdist: Path, wheel_dir: Path) -> None:
    """Install ``sdist`` into a fresh venv outside the repository and smoke-test it there
    (the ``ldw`` extra resolved against the wheel in ``wheel_dir``)."""
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    with tempfile.TemporaryDirectory(prefix="roneld-dist-") as tmp:
        home = Path(tmp)
        if ROOT in home.resolve().parents:
            raise CheckError(f"{home} is inside the repository")
        venv = home / "venv"
        run([sys.executable, "-m", "venv", str(venv)], cwd=home)
        python, pip = venv / "bin" / "python", [str(venv / "bin" / "python"), "-m", "pip", "-q"]
        start = time.monotonic()
        run([*pip, "install", str(sdist)], cwd=home)
        say(f"fresh venv: {sdist.name} built and installed in {time.monotonic() - start:.1f} s")
        installed = run([*pip, "list", "--format=freeze"], cwd=home, quiet=True).split()
        extra = sorted(
            p.split("==")[0]
            for p in installed
            if p.split("==")[0].lower() not in {"pyroneld", "numpy", "pip", "setuptools"}
        )
        if extra:
            raise CheckError(f"installing the core pulled in {extra}; it must need numpy only")
        run([str(python), "-c", SMOKE], cwd=home)
        start = time.monotonic()
        run(
            [*pip, "install", "--find-links", str(wheel_dir), f"pyroneld[ldw]=={version}"], cwd=home
        )
        say(f"fresh venv: the ldw extra took {time.monotonic() - start:.1f} s")
        out = run([str(venv / "bin" / "pyroneld"), "--version"], cwd=home, quiet=True).strip()
        if out != f"pyroneld {version}":
            raise CheckError(f"pyroneld --version printed {out!r}, not 'pyroneld {version}'")
        helptext = run([str(venv / "bin" / "ldw-demo"), "--help"], cwd=home, quiet=True)
        if "usage: ldw-demo" not in helptext:
            raise CheckError(f"ldw-demo --help printed no usage:\n{helptext}")
        # the LDW's compiled kernels load from the installed package (the pipeline imports them)
        run([str(python), "-c", "import ldw_demo.pipeline"], cwd=home)
        say(
            f"fresh venv: `pyroneld --version` -> {out!r}; `ldw-demo --help` prints its usage; "
            f"ldw_demo.pipeline and its compiled kernels import"
        )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--outdir",
        type=Path,
        default=ROOT / "build" / "dist",
        help="where the artefacts go (default build/dist)",
    )
    args = parser.parse_args(argv)
    outdir = args.outdir if args.outdir.is_absolute() else ROOT / args.outdir
    outdir.mkdir(parents=True, exist_ok=True)
    try:
        sdist, wheel = build_release(outdir)
        run([sys.executable, "-m", "check_manifest", "--no-build-isolation", str(ROOT)], quiet=True)
        say("check-manifest: the sdist holds every tracked file it should")
        check_sdist(sdist)
        check_wheel(wheel)
        fresh_venv(sdist, outdir)
        run(
            [sys.executable, "-m", "twine", "check", "--strict", str(sdist), str(wheel)], quiet=True
        )
        say(f"twine check --strict: {sdist.name} and {wheel.name} PASSED")
    except CheckError as error:
        print(f"dist-check: FAILED: {error}", file=sys.stderr)
        return 1
    say("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
