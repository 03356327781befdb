"""Do two reproductions give the same report? Claim by claim, the verdict and our number.

    .venv/bin/python -m bench.same_report REPRO_A REPRO_B

Each REPRO is a reproduction directory (`runs/reproduction/<stamp>`, holding
`tables/claims.csv`). Used to show that a sweep spread over a Ray cluster
(`LAUNCHER=ray`) reports what joblib on this machine does: the runs are seeded, so the
numbers, not only the verdicts, should agree. Prints a line per claim that differs and a
count; exits 0 when every claim has the same verdict and number, 1 when not, 2 on bad
input.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

COMPARED = ("verdict", "ours")


def claims(repro: Path) -> pd.DataFrame:
    path = repro / "tables" / "claims.csv"
    if not path.is_file():
        raise SystemExit(f"{repro}: no tables/claims.csv (not a reproduction directory?)")
    try:
        table = pd.read_csv(path).set_index("claim")
    except (pd.errors.ParserError, KeyError, UnicodeDecodeError) as exc:
        raise SystemExit(f"{path}: not a claims table ({exc})") from None
    missing = [c for c in COMPARED if c not in table]
    if missing:
        raise SystemExit(f"{path}: no column {', '.join(missing)}")
    return table


def differences(a: pd.DataFrame, b: pd.DataFrame) -> dict[str, list[str]]:
    """For each claim present in only one report or differing in verdict or number, how."""
    found: dict[str, list[str]] = {}
    for claim in a.index.difference(b.index):
        found[claim] = ["only in the first"]
    for claim in b.index.difference(a.index):
        found[claim] = ["only in the second"]
    for claim in a.index.intersection(b.index):
        for column in COMPARED:
            x, y = a.at[claim, column], b.at[claim, column]
            if x != y:
                found.setdefault(claim, []).append(f"{column} {x!r} against {y!r}")
    return found


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    try:
        a, b = (claims(Path(p)) for p in argv)
    except SystemExit as exc:
        print(exc, file=sys.stderr)
        return 2
    found = differences(a, b)
    for claim, how in found.items():
        print(f"{claim}: {'; '.join(how)}")
    same = len(a.index.union(b.index)) - len(found)
    print(f"{len(a)} and {len(b)} claims; {same} with the same verdict and number")
    return 1 if found else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
