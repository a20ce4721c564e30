"""Every relative link in the README, the changelog and docs/*.md points at a file that exists,
and every page of docs/ is listed in the documentation index (docs/README.md)."""
import os
import pathlib
import re

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
LINK = re.compile(r"\]\(([^)\s]+)\)")


def pages():
    return [SOURCE / "README.md", SOURCE / "CHANGELOG.md"] + sorted((SOURCE / "docs").glob("*.md"))


def broken_links(page):
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)   # code blocks hold no links
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue                                                  # URLs and in-page anchors
        path = (page.parent / target.split("#")[0]).resolve()
        if not path.exists():
            yield target


def test_relative_links_resolve():
    found = {str(p.relative_to(SOURCE)): list(broken_links(p)) for p in pages()}
    assert {k: v for k, v in found.items() if v} == {}


def test_every_docs_page_is_in_the_index():
    index = (SOURCE / "docs" / "README.md").read_text()
    listed = set(LINK.findall(index))
    missing = [p.name for p in sorted((SOURCE / "docs").glob("*.md"))
               if p.name != "README.md" and p.name not in listed]
    assert missing == []


def test_the_link_check_sees_a_broken_link(tmp_path):
    page = tmp_path / "p.md"
    (tmp_path / "there.md").write_text("")
    page.write_text("[a](there.md) [b](missing.md#x) [c](https://example.org) [d](#top)\n"
                    "```\n[e](not-a-link.md)\n```\n")
    assert list(broken_links(page)) == ["missing.md#x"]
