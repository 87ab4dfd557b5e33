"""The documentation as data, for the tests that check it or run its examples.

- `pages()`: README.md and every Markdown page under docs/.
- Tested blocks: a fenced block whose previous line is the marker `<!-- tested: NAME -->` is a
  command block that some test runs as written; the test reads it with
  `marked_block("PAGE", "NAME")` (PAGE relative to the repository), and test_docs.py checks
  that every marker is read by some test under tests/.
- `anchors(page)`: the heading anchors GitHub generates for a page.
"""

from __future__ import annotations

import pathlib
import re
import unicodedata
from dataclasses import dataclass

REPO = pathlib.Path(__file__).resolve().parents[3]

MARKER = re.compile(r"^<!--\s*tested:\s*([A-Za-z0-9_.-]+)\s*-->\s*$")
FENCE = re.compile(r"^(```+|~~~+)\s*([A-Za-z0-9_+-]*)")


def pages() -> list[pathlib.Path]:
    """README.md and docs/**/*.md, in a stable order."""
    return [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))]


@dataclass(frozen=True)
class Block:
    """A fenced block: its language, its text, the line of its opening fence (1-based) and the
    name of its `tested` marker (None when unmarked)."""

    language: str
    text: str
    line: int
    tested: str | None


def blocks(page: pathlib.Path) -> list[Block]:
    """The fenced code blocks of a Markdown page."""
    lines = page.read_text().splitlines()
    out = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, language = m.group(1), m.group(2)
        marker = MARKER.match(lines[i - 1]) if i > 0 else None
        j = i + 1
        while j < len(lines) and not lines[j].startswith(fence):
            j += 1
        out.append(Block(language, "\n".join(lines[i + 1 : j]) + "\n", i + 1, marker.group(1) if marker else None))
        i = j + 1
    return out


def marked_block(page: str, name: str) -> str:
    """The text of the block marked `<!-- tested: name -->` in `page` (relative to the
    repository, e.g. "docs/batch.md"); fails unless exactly one block has that marker."""
    found = [b for b in blocks(REPO / page) if b.tested == name]
    assert len(found) == 1, f"{page}: {len(found)} blocks marked 'tested: {name}', expected 1"
    return found[0].text


def prose(text: str) -> str:
    """The page without fenced blocks, inline code spans and HTML comments (what links and
    headings are read from)."""
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    lines = []
    fence = None
    for line in text.splitlines():
        m = FENCE.match(line)
        if fence is None and m:
            fence = m.group(1)
            lines.append("")
            continue
        if fence is not None:
            if line.startswith(fence):
                fence = None
            lines.append("")
            continue
        lines.append(line)
    return "\n".join(lines)


def slug(heading: str) -> str:
    """GitHub's anchor for a heading's text: the rendered text (links, emphasis and code marks
    removed), lower-cased, every character that is not a letter, digit, mark, '_', '-' or ' '
    dropped, each space turned into '-'."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # [text](url) -> text
    text = re.sub(r"<[^>]+>", "", text)  # inline HTML tags
    text = text.replace("`", "").replace("*", "")
    text = re.sub(r"(?<!\w)_+|_+(?!\w)", "", text)  # _emphasis_, not snake_case
    out = []
    for c in text.strip().lower():
        category = unicodedata.category(c)
        if c in "-_" or category[0] in "LNM":
            out.append(c)
        elif c == " ":
            out.append("-")
    return "".join(out)


def headings(page: pathlib.Path) -> list[str]:
    """The ATX headings (`#` to `######`) of a page, outside code blocks."""
    return [
        m.group(2).strip().rstrip("#").strip()
        for m in re.finditer(r"^(#{1,6})\s+(.+)$", prose(page.read_text()), flags=re.M)
    ]


def anchors(page: pathlib.Path) -> set[str]:
    """The anchors GitHub generates for the headings of `page` (a repeated slug gets -1, -2, ...),
    plus explicit `<a name=..>` / `id=..` anchors."""
    seen: dict[str, int] = {}
    out = set()
    for heading in headings(page):
        s = slug(heading)
        n = seen.get(s, 0)
        seen[s] = n + 1
        out.add(s if n == 0 else f"{s}-{n}")
    out.update(re.findall(r"""<a\s+(?:name|id)=["']([^"']+)["']""", page.read_text()))
    return out


LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")


def links(page: pathlib.Path) -> list[str]:
    """The targets of the inline links and images of a page, outside code."""
    text = re.sub(r"`[^`\n]*`", "", prose(page.read_text()))
    return LINK.findall(text)
