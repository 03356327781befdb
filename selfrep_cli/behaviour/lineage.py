"""Organisms' names, made and read in one place: o1, then o1.1 and o1.2 for its halves
(front first), o1.1.1 … A name says the lineage: its parent is the name less its last
part, its generation the number of parts."""

from __future__ import annotations

FIRST = "o1"
HALVES = (1, 2)  # the front half (it kept the head), the rear half


def child(parent: str, half: int) -> str:
    """The name of one half of `parent`'s fission (1: front, 2: rear)."""
    return f"{parent}.{half}"


def parent_of(name: str) -> str | None:
    """The organism `name` split from; None for the first."""
    return name.rsplit(".", 1)[0] if "." in name else None


def generation_of(name: str) -> int:
    """1 for the first organism, 2 for its halves, and so on."""
    return name.count(".") + 1


def names(generations: int) -> list[str]:
    """Every name an organism of `generations` more generations than the first can have,
    generation by generation."""
    out, level = [FIRST], [FIRST]
    for _ in range(generations):
        level = [child(n, k) for n in level for k in HALVES]
        out += level
    return out
