"""What the README shows of `fwmav paper` is what the command produces now.

The Quick start table must equal the command's output line for line (all but the wall-time line),
and each figure in docs/figures must equal, byte for byte, the plot of that name the command
writes (plotters renders deterministically with the DejaVu Sans of scripts/system-packages).
After a change that moves the results, refresh both with

    FWMAV_BLESS=1 .venv/bin/python -m pytest tests/python/test_readme.py

which rewrites docs/figures and the table in README.md; review the diff and commit it. A bless
changes figures only: what the table claims (who wins where, the bounds every law is inside) is
asserted on the same run by test_paper_claims.py, which no bless rewrites. The `paper` fixture
(conftest.py) is that one `fwmav paper` run.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
README = REPO / "README.md"
FIGURES = REPO / "docs" / "figures"
BLESS = os.environ.get("FWMAV_BLESS") == "1"
# The Quick start block: the fenced block right after this heading.
BLOCK = re.compile(r"(## Quick start: what `scripts/paper` prints\n\n```\n)(.*?)(\n```)", re.S)
WALL_TIME = re.compile(r"^\d+ runs, \d+ communication steps of two FMUs on \d+ thread")


def printed_table(stdout: str) -> list[str]:
    lines = stdout.splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("reference "))
    # With the title of the first table, when the command prints one.
    if first > 0 and lines[first - 1].endswith("seed spread"):
        first -= 1
    return lines[first:]


def same(shown: str, printed: str) -> bool:
    """Equal, or both the wall-time line (whose figure varies from run to run)."""
    return shown == printed or bool(WALL_TIME.match(shown) and WALL_TIME.match(printed))


def test_the_quick_start_table_is_what_the_command_prints(paper):
    printed = printed_table(paper[0])
    text = README.read_text()
    block = BLOCK.search(text)
    assert block, "README.md has no fenced block after the Quick start heading"
    shown = block.group(2).splitlines()
    if BLESS:
        # Keep the README's wall time: it is a benchmark figure, measured on its own.
        printed = [s if same(s, p) else p for p, s in zip(printed, shown + [""] * len(printed))]
        README.write_text(text[:block.start(2)] + "\n".join(printed) + text[block.end(2):])
        return
    assert len(shown) == len(printed) and all(map(same, shown, printed)), (
        "the README's Quick start table differs from `fwmav paper`:\n" + "\n".join(printed)
        + "\nrun FWMAV_BLESS=1 .venv/bin/python -m pytest tests/python/test_readme.py")


def test_the_committed_figures_are_what_the_command_draws(paper):
    figures = sorted(FIGURES.glob("*.png"))
    assert figures, f"{FIGURES.relative_to(REPO)} holds no figures"
    stale = []
    for fig in figures:
        fresh = paper[1] / fig.name
        assert fresh.is_file(), f"`fwmav paper` draws no {fig.name}: remove it from docs/figures"
        if fresh.read_bytes() != fig.read_bytes():
            if BLESS:
                fig.write_bytes(fresh.read_bytes())
            else:
                stale.append(fig.name)
    assert not stale, (f"docs/figures/{', '.join(stale)} differ from what `fwmav paper` draws now: run "
                       "FWMAV_BLESS=1 .venv/bin/python -m pytest tests/python/test_readme.py")
