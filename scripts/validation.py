#!/usr/bin/env python3
"""docs/validation.md from the tests themselves.

Every validation test prints one line per checked quantity,

    VALIDATION|area|check|reference|result|tolerance|crate/tests/file.rs::test_name

with the result it measured on this run. This script runs the Rust test suite (release, all crates), collects
those lines and writes docs/validation.md, so the table cannot drift from the tests; it adds the thesis
chapter-6 comparison from studies/thesis-chapter6/results/sea-state.csv when the study has been run.

    python3 scripts/validation.py            # run the tests, write docs/validation.md
    python3 scripts/validation.py --log F    # use the output of an earlier `cargo test -- --nocapture` run
    python3 scripts/validation.py --check    # every test named in docs/validation.md still exists
"""

from __future__ import annotations

import argparse
import csv
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "validation.md"
AREAS = [
    ("beam", "Beam finite elements (crates/beam)"),
    ("hbm", "Harmonic balance engine (crates/hbm)"),
    ("hydro", "Hydrodynamic database, fits and pressure loads (crates/hydro)"),
    ("vessel", "The flexible hull in waves (crates/vessel)"),
    ("coupled", "Ship-cargo coupling (crates/coupled)"),
]


def collect(text: str) -> list[list[str]]:
    rows = []
    for line in text.splitlines():
        # (cargo's --quiet progress dots may precede the line)
        at = line.find("VALIDATION|")
        if at >= 0:
            parts = line[at:].split("|")[1:]
            if len(parts) == 6:
                rows.append(parts)
    return rows


def cell(s: str) -> str:
    return s.replace("|", "/").strip()


def chapter6() -> list[str]:
    path = ROOT / "studies" / "thesis-chapter6" / "results" / "sea-state.csv"
    if not path.exists():
        return ["The study has not been run on this checkout (`python3 studies/thesis-chapter6/run.py`)."]
    out = [
        "The base case at 0.6 rad/s (`studies/thesis-chapter6/results/sea-state.csv`; the reasons for every "
        "difference are in `studies/thesis-chapter6/results/report.md`). Not a tolerance check: the thesis' "
        "numbers are its one-way model on its own vessel.",
        "",
        "| wave amplitude | model | u_m mm | u_s mm | detach mm | F MN | M_b MN m | sigma MPa |",
        "|---|---|---|---|---|---|---|---|",
    ]
    with open(path) as fh:
        for r in csv.DictReader(fh):
            vals = [r[k] for k in ("u_m_mm", "u_s_mm", "detach_mm", "F_MN", "M_b_MNm", "sigma_MPa")]
            out.append(f"| {r['wave amplitude']} | {r['model']} | " + " | ".join(f"{float(v):.1f}" for v in vals) + " |")
    return out


def write(rows: list[list[str]]) -> None:
    lines = [
        "# Validation",
        "",
        "Every check of the project against an independent reference, with the result measured by the test on the "
        "last run of `python3 scripts/validation.py` (which runs the test suite and writes this file from the "
        "tests' own `VALIDATION` lines; do not edit by hand). Each test asserts its tolerance, so a failing check "
        "fails the suite. More checks, with their discussion, are in the crates' documents (docs/beam.md, "
        "docs/hbm.md, docs/hydro.md, docs/vessel.md, docs/coupled.md).",
    ]
    seen = set()
    for key, title in AREAS:
        mine = sorted((r for r in rows if r[0] == key), key=lambda r: (r[5], r[1]))
        if not mine:
            continue
        lines += ["", f"## {title}", "", "| check | reference | result | tolerance | test |", "|---|---|---|---|---|"]
        for r in mine:
            sig = tuple(r)
            if sig in seen:
                continue
            seen.add(sig)
            lines.append("| " + " | ".join(cell(c) for c in r[1:5]) + f" | `{cell(r[5])}` |")
    lines += ["", "## The thesis' chapter 6", ""] + chapter6()
    DOC.write_text("\n".join(lines) + "\n")
    print(f"written: {DOC} ({len(seen)} checks)")


def check() -> int:
    text = DOC.read_text()
    missing = []
    for path, name in re.findall(r"`([a-z]+/tests/[a-z_0-9]+\.rs)::([a-z_0-9]+)`", text):
        src = ROOT / "crates" / path
        if not src.exists() or f"fn {name}(" not in src.read_text():
            missing.append(f"{path}::{name}")
    if missing:
        print("docs/validation.md names tests that do not exist:", *missing, sep="\n  ")
        return 1
    print("docs/validation.md: every named test exists")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--log", help="output of `cargo test -- --nocapture` to read instead of running the tests")
    ap.add_argument("--check", action="store_true", help="check that the tests named in docs/validation.md exist")
    a = ap.parse_args()
    if a.check:
        return check()
    if a.log:
        text = pathlib.Path(a.log).read_text()
    else:
        res = subprocess.run(
            ["cargo", "test", "--release", "--workspace", "--quiet", "--", "--nocapture", "--test-threads", "1"],
            cwd=ROOT, capture_output=True, text=True,
        )
        if res.returncode != 0:
            sys.stderr.write(res.stdout[-4000:] + res.stderr[-4000:])
            print("the test suite failed; docs/validation.md not written", file=sys.stderr)
            return 1
        text = res.stdout
        (ROOT / "target" / "validation-test-output.txt").write_text(text)
    rows = collect(text)
    if not rows:
        print("no VALIDATION lines found", file=sys.stderr)
        return 1
    write(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
