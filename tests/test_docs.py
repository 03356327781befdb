"""The README and docs/ quote no number that no command wrote: every number with a unit (or
with two or more decimals) in them must be found in a generated report, or in the
configuration or code that sets it (a default, a range, a thesis value in reference.py).
A measurement copied into prose would go stale; it can only be quoted from a file a
command rewrites."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GENERATED = [
    "docs/results.md",
    "bench/RESULTS.md",
    "bench/EVOLVE_CHOICE.md",
    "bench/SIBLING_EYE.md",
    "selfrep_cli/genomes/evolved/stages.md",
]
HAND_WRITTEN = ["README.md", *sorted(str(p.relative_to(ROOT)) for p in ROOT.glob("docs/*.md"))]
UNIT = r"(?:\s?(?:%|×|°|px|Hz|rad|cm|mm|m/s|m\b|s\b|kg|GB|MB))"
NUMBER = re.compile(rf"(?<![\w.§/=-])(\d+(?:\.\d+)?)(?={UNIT})|(?<![\w.§/=-])(\d+\.\d{{2,}})")


def _sources() -> str:
    texts = [(ROOT / p).read_text() for p in GENERATED if (ROOT / p).is_file()]
    texts += [p.read_text() for p in ROOT.glob("conf/**/*.yaml")]
    texts += [p.read_text() for p in ROOT.glob("selfrep_cli/**/*.py")]
    return "\n".join(texts)


def _numbers(text: str) -> set[str]:
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # commands, not claims
    return {a or b for a, b in NUMBER.findall(text)}


def _found(number: str, sources: str) -> bool:
    pattern = rf"(?<![\d.]){re.escape(number)}(?![\d])"
    if re.search(pattern, sources):
        return True
    value = float(number)  # 0.50 is 0.5, 5 cm is 0.05 m, 90° is 90.0
    forms = {f"{value:g}", f"{value / 100:g}", f"{value / 1000:g}", f"{value:.1f}"}
    return any(re.search(rf"(?<![\d.]){re.escape(f)}(?![\d])", sources) for f in forms)


def test_every_number_in_the_readme_and_docs_comes_from_a_generated_file_or_a_setting():
    sources = _sources()
    stale = {}
    for name in HAND_WRITTEN:
        if name in GENERATED:
            continue
        missing = sorted(n for n in _numbers((ROOT / name).read_text()) if not _found(n, sources))
        if missing:
            stale[name] = missing
    assert not stale, f"numbers no command wrote (quote them from a generated file): {stale}"


def test_the_readme_stays_short():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 250


DOCS = sorted(p for p in ROOT.glob("docs/*.md") if str(p.relative_to(ROOT)) not in GENERATED)
# Measured shares and ratios written out in words, which a reader cannot scan and the check
# above cannot see (two thirds, nine in ten, a twentieth, a hundredfold); quotes are kept.
SPELLED = re.compile(
    r"\b(?:a half|two thirds|a third|a quarter|three quarters|\w+ in (?:ten|twenty|"
    r"a hundred)|fifths?|sixths?|sevenths?|eighths?|ninths?|tenths?|twentieths?|"
    r"hundredths?|\w+fold|twice|thrice)\b",
    re.IGNORECASE,
)


def test_docs_are_a_reference_of_at_most_150_lines_a_doc():
    long = {p.name: n for p in DOCS if (n := len(p.read_text().splitlines())) > 150}
    assert not long, f"docs over 150 lines (move history to docs/experiments.md): {long}"


def test_no_measured_figure_is_spelled_in_words():
    spelled = {}
    for path in [ROOT / "README.md", *DOCS]:
        text = re.sub(r"```.*?```", "", path.read_text(), flags=re.S)
        text = re.sub(r'"[^"\n]*"|“[^”]*”', "", text)  # the thesis's own words, quoted
        found = sorted({m.group(0) for m in SPELLED.finditer(text)})
        if found:
            spelled[path.name] = found
    assert not spelled, f"figures written in words (write numerals): {spelled}"
