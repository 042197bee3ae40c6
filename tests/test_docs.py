"""The README and docs/ pages: every relative link resolves, and the README stays a short guide."""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", ROOT / "CHANGELOG.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


def broken_links(page):
    return [t for t in LINK.findall(page.read_text()) if "://" not in t and not (page.parent / t).exists()]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_relative_links_resolve(page):
    assert not broken_links(page), f"{page.name} links to missing files: {broken_links(page)}"


def test_readme_is_short_and_links_every_docs_page():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) < 250
    unlinked = [p.name for p in PAGES[2:] if f"docs/{p.name}" not in text]
    assert not unlinked, f"README does not link {unlinked}"


def test_link_checker_sees_a_broken_link(tmp_path):
    page = tmp_path / "p.md"
    page.write_text("see [x](nowhere.md) and [y](https://example.org)")
    assert broken_links(page) == ["nowhere.md"]
