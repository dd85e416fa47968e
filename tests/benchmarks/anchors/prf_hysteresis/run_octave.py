"""Run the authors' MATLAB code (Bradley, Hewitt & Vella, PRF 2021) under GNU Octave.

Their code is never copied into this repository: this driver exports their
``Auxillary_functions`` from a local git mirror of alextbradley/Contact-angle-hysteresis-PRF
into a scratch directory (one copy per variant), applies the variant's textual patches to
that copy, and runs ``prf_case.m`` on each case. Variants:

``as-is``         their thresholds and switch table unchanged;
``speed0-index``  the advancing front pins when its speed reaches 0 (their event
                  ``xu_dot + 1e-3`` becomes ``xu_dot``) and the "theta_+ passes theta_r"
                  event sets the *front* to receding (``sol.ie == 4`` sets is_pinned(2));
``speed0-index-u16``  as ``speed0-index``, and the front's gap in their pinned-front events
                  is extrapolated with the stencil's 1/16 (their ``uxu`` omits it, so the
                  contact angle they test at a pinned front is 16 times too large in cos).
``speed0-index-u16-margin0``  as ``speed0-index-u16``, and a pinned meniscus unpins when
                  its cos(theta) reaches cos(theta_a) or cos(theta_r), without their 1e-3
                  margin (``cosd(theta_a) - tol``, ``cosd(theta_r) + tol``). Their pinned
                  tests fire in either direction, so a meniscus that has just pinned on
                  an edge of its window unpins at once: the margin is what stops that.
``speed0-index-u16-exact``  as ``speed0-index-u16-margin0``, with each pinned test firing
                  only as cos(theta) leaves the window (below cos(theta_a), above
                  cos(theta_r)): every rule of our law.

Every variant also replaces their progress message (MATLAB string functions ``join`` and
string arrays that Octave lacks) by a plain ``fprintf``; ``deval.m`` here stands in for
MATLAB's ``deval``.

Usage (2 workers; each case a few minutes with ``--jacobian fd``, the default)::

    python tests/benchmarks/anchors/prf_hysteresis/run_octave.py \
        --mirror /work/.mirror/alextbradley+Contact-angle-hysteresis-PRF/repo \
        --scratch /work/scratch/prf --out tests/benchmarks/results/prf_octave.csv
"""

from __future__ import annotations

import argparse
import csv
import io
import itertools
import re
import shutil
import subprocess
import sys
import tarfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
X_PLUS0 = (0.7, 0.77, 0.8, 0.85, 0.9)
LAMBDAS = (0.01, 0.02, 0.05)
VARIANTS = (
    "as-is",
    "speed0-index",
    "speed0-index-u16",
    "speed0-index-u16-margin0",
    "speed0-index-u16-exact",
)

_MESSAGE = re.compile(r"txt = join\(.*?fprintf\(txt\)", re.DOTALL)


def _sub(text: str, old: str, new: str, count: int) -> str:
    """Replace ``old`` by ``new``, insisting it occurs exactly ``count`` times."""
    found = text.count(old)
    if found != count:
        raise SystemExit(f"patch target occurs {found} times, expected {count}: {old!r}")
    return text.replace(old, new)


def patch(code: Path, variant: str) -> None:
    run = code / "run_droplet.m"
    message = "fprintf('modes %d %d at t = %.8g\\n', is_pinned(1), is_pinned(2), tnow)"
    text, n = _MESSAGE.subn(lambda _: message, run.read_text())
    if n != 1:
        raise SystemExit("run_droplet.m: progress message not found")
    run.write_text(text)
    if variant == "as-is":
        return
    events = code / "EventsFcn.m"
    text = _sub(events.read_text(), "position(3) = xu_dot + tol;", "position(3) = xu_dot;", 1)
    if variant.startswith("speed0-index-u16"):
        text = _sub(
            text,
            "uxu = (35*v(n) - 35*v(n-1) + 21*v(n-2) - 5*v(n-3));",
            "uxu = (35*v(n) - 35*v(n-1) + 21*v(n-2) - 5*v(n-3))/16;",
            1,
        )
    if variant in ("speed0-index-u16-margin0", "speed0-index-u16-exact"):
        text = _sub(text, "(cosd(theta_a) - tol)", "cosd(theta_a)", 2)
        text = _sub(text, "(cosd(theta_r) + tol)", "cosd(theta_r)", 2)
    if variant == "speed0-index-u16-exact":  # out of the window only: theta_a up, theta_r down
        for k, sign in ((1, -1), (2, 1), (3, -1), (4, 1)):
            text = _sub(text, f"direction({k}) = 0;", f"direction({k}) = {sign};", 1)
    events.write_text(text)
    table = code / "update_pinning_conditions.m"
    text = re.sub(
        r"(sol\.ie == 4[^\n]*\n\s*)is_pinned\(1\) = 1;", r"\1is_pinned(2) = 1;", table.read_text()
    )
    if text.count("is_pinned(2) = 1;") != 3:
        raise SystemExit("update_pinning_conditions.m: expected three sol.ie == 4 rows")
    table.write_text(text)


def export(mirror: Path, scratch: Path, variant: str) -> Path:
    """Their Auxillary_functions at the mirror's HEAD, patched for ``variant``."""
    dest = scratch / variant
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    blob = subprocess.run(
        ["git", "--git-dir", str(mirror), "archive", "HEAD", "Auxillary_functions"],
        check=True,
        capture_output=True,
    ).stdout
    with tarfile.open(fileobj=io.BytesIO(blob)) as archive:
        archive.extractall(dest)
    code = dest / "Auxillary_functions"
    patch(code, variant)
    return code


def commit_of(mirror: Path) -> str:
    return subprocess.run(
        ["git", "--git-dir", str(mirror), "rev-parse", "HEAD"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()


def run_case(code: Path, case: dict, scratch: Path, timeout: float) -> dict:
    out = scratch / f"{case['variant']}_{case['x_plus0']}_{case['lambda']}.txt"
    ad = "true" if case["jacobian"] == "ad" else "false"
    call = (
        f"prf_case('{code}', {case['nu']}, {case['lambda']}, {case['V']}, {case['x_plus0']}, "
        f"{case['N']}, {case['t_end']}, '{out}', {ad})"
    )
    start = time.perf_counter()
    try:
        proc = subprocess.run(
            ["octave-cli", "--no-gui", "--quiet", "--eval", f"addpath('{HERE}'); {call}"],
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
        ok, log = proc.returncode == 0 and out.exists(), proc.stdout + proc.stderr
        outcome = "failed"
    except subprocess.TimeoutExpired as exc:
        outcome = "timed out"
        partial = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        reached = [line for line in partial.splitlines() if line.startswith("progress ")]
        ok, log = False, f"timed out after {timeout} s" + (f"; last {reached[-1]}" if reached else "")
    row = dict(case, wall_s=round(time.perf_counter() - start, 1))
    if not ok:
        row.update(istouch="", outcome=outcome, message=(log.strip().splitlines() or [""])[-1])
        return row
    values = dict(line.split(" ", 1) for line in out.read_text().splitlines())
    row.update({k: v.strip().rstrip(",") for k, v in values.items()})
    row["outcome"] = {
        "2": "stopped (t_end)",
        "5": "escaped (x_+ = 1)",
        "6": "x_- = 0",
        "7": "walls touch at x = 1",
        "-1": "chattering (500 switches)",
    }.get(row["istouch"], "other")
    row["message"] = ""
    return row


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mirror", type=Path, required=True, help="git dir of the authors' repository")
    ap.add_argument(
        "--scratch", type=Path, required=True, help="scratch directory (outside the repo)"
    )
    ap.add_argument("--out", type=Path, required=True, help="CSV to write")
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS)
    ap.add_argument("--x-plus0", nargs="+", type=float, default=list(X_PLUS0))
    ap.add_argument("--lambdas", nargs="+", type=float, default=list(LAMBDAS))
    ap.add_argument("--nu", type=float, default=2.0)
    ap.add_argument("--volume", type=float, default=0.2)
    ap.add_argument("--cells", type=int, default=50)
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument(
        "--jacobian",
        choices=("fd", "ad"),
        default="fd",
        help="ode15s's difference quotients (fd, ~3 min a case) or their PMAD Jacobian (ad, "
        "over 15 min a case under Octave); the same solution to the tolerances",
    )
    ap.add_argument("--timeout", type=float, default=1800.0)
    args = ap.parse_args(argv)
    if shutil.which("octave-cli") is None:
        print("run_octave: octave-cli not found (apt-get install octave)", file=sys.stderr)
        return 2
    codes = {v: export(args.mirror, args.scratch, v) for v in args.variants}
    cases = [
        dict(
            variant=v,
            x_plus0=x,
            **{"lambda": lam},
            nu=args.nu,
            V=args.volume,
            N=args.cells,
            t_end=args.t_end,
            jacobian=args.jacobian,
        )
        for v, lam, x in itertools.product(args.variants, args.lambdas, args.x_plus0)
    ]
    rows: list[dict] = []
    with ThreadPoolExecutor(args.jobs) as pool:
        for row in pool.map(
            lambda c: run_case(codes[c["variant"]], c, args.scratch, args.timeout), cases
        ):
            rows.append(row)
            write(args, rows)
    for r in rows:
        print(
            r["variant"],
            r["lambda"],
            r["x_plus0"],
            r["outcome"],
            r.get("x_plus"),
            r.get("x_minus"),
            r.get("t_final"),
            r["wall_s"],
        )
    return 0


def write(args: argparse.Namespace, rows: list[dict]) -> None:
    """The table so far (rewritten after each case, so a long study can be read as it runs)."""
    fields = [
        "variant",
        "x_plus0",
        "lambda",
        "nu",
        "V",
        "N",
        "t_end",
        "jacobian",
        "outcome",
        "istouch",
        "t_final",
        "x_minus",
        "x_plus",
        "runs",
        "modes",
        "final_modes",
        "times",
        "wall_s",
        "message",
    ]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w", newline="") as fh:
        fh.write(
            f"# authors' code at commit {commit_of(args.mirror)}, GNU Octave; "
            f"python {' '.join(sys.argv)}\n"
        )
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    raise SystemExit(main())
