#!/usr/bin/env python3
"""Checks the book (docs/src/) and README.md without building them: every chapter is in
SUMMARY.md and every SUMMARY entry exists; every relative link and image, in the book and the
README, points at a file that exists (and at a heading of it, for `#anchor` links); every chapter
with a Rust block is compiled as a doctest by an `include_str!` in src/lib.rs. One line per
problem, exit 1 if any."""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "docs" / "src"
LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)\)")


def prose(text, inline=True):
    """The text outside fenced code blocks, and outside inline code unless `inline` is false."""
    out, fence = [], False
    for line in text.split("\n"):
        if line.lstrip().startswith("```"):
            fence = not fence
            out.append("")
            continue
        out.append("" if fence else re.sub(r"`[^`]*`", "", line) if inline else line)
    return "\n".join(out)


def slug(heading):
    """mdBook's id for a heading: lower case, spaces to '-', other punctuation dropped."""
    text = re.sub(r"`", "", heading.strip().lower())
    return "".join(c for c in text.replace(" ", "-") if c.isalnum() or c in "-_")


def anchors(path):
    return {slug(m.group(1)) for m in re.finditer(r"^#+ (.*)$", prose(path.read_text(), inline=False), re.M)}


problems = []
summary = (BOOK / "SUMMARY.md").read_text()
listed = {(BOOK / m).resolve() for m in re.findall(r"\]\(([^)]+\.md)\)", summary)}
chapters = {p.resolve() for p in BOOK.rglob("*.md") if p.name != "SUMMARY.md"}
for p in sorted(chapters - listed):
    problems.append(f"{p.relative_to(ROOT)}: not listed in docs/src/SUMMARY.md")
for p in sorted(listed - chapters):
    problems.append(f"docs/src/SUMMARY.md: lists {p.relative_to(ROOT)}, which does not exist")

for page in sorted(chapters | {ROOT / "README.md"}):
    text = prose(page.read_text())
    for n, line in enumerate(text.split("\n"), 1):
        for target in LINK.findall(line):
            if re.match(r"^[a-z]+:", target):
                continue
            file, _, anchor = target.partition("#")
            dest = (page.parent / file).resolve() if file else page
            where = f"{page.relative_to(ROOT)}:{n}"
            if not dest.exists():
                problems.append(f"{where}: link to {target}: no such file")
            elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                problems.append(f"{where}: link to {target}: no heading '{anchor}' there")
            elif page != ROOT / "README.md" and BOOK not in dest.parents and dest != BOOK:
                problems.append(f"{where}: link to {target}: outside docs/src, so not in the built book")

lib = (ROOT / "src" / "lib.rs").read_text()
for page in sorted(chapters | {ROOT / "README.md"}):
    if re.search(r"^```rust", page.read_text(), re.M):
        rel = page.relative_to(ROOT).as_posix()
        if f'include_str!("../{rel}")' not in lib:
            problems.append(f"{rel}: has Rust blocks but src/lib.rs does not include it as a doctest")

for p in problems:
    print(p)
if problems:
    sys.exit(1)
print(f"book: {len(chapters)} chapters, links and doctest includes checked")
