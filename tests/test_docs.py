"""The pages stay true to the tree: every relative link of README.md, CONTRIBUTING.md and the pages
under docs/ (and scenes/hard/README.md) leads to a file or folder that exists, every anchor to a
heading of its page, and every repository path they name (`plugins/...`, `tests/...`,
`whitted/...` for plugins/whitted/...) exists; README stays a front page."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from conftest import ROOT

PAGES = [
    ROOT / "README.md",
    ROOT / "CONTRIBUTING.md",
    *sorted((ROOT / "docs").glob("*.md")),
    ROOT / "scenes" / "hard" / "README.md",
]
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
# a path into the repository, as the pages name them (in backticks or not): it starts with a top
# folder and runs to the first character that a path here never holds
REPO_PATH = re.compile(r"(?<![\w./-])((?:plugins|scenes|scripts|tests|docs|whitted|\.ci)/[\w./*-]*[\w*/])")
PLACEHOLDER = re.compile(r"NN|<|\{")  # scripts/stage_NN_name.py names a pattern, not a file


def slug(heading: str) -> str:
    """GitHub's anchor of a Markdown heading."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def anchors_of(page: Path) -> set[str]:
    return {slug(line.lstrip("#")) for line in page.read_text().splitlines() if line.startswith("#")}


def broken_links(page: Path) -> list[str]:
    broken = []
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)  # code blocks hold no links
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target):
            continue  # https:, mailto:
        path, _, anchor = target.partition("#")
        where = (page.parent / path).resolve() if path else page
        if not where.exists():
            broken.append(target)
        elif anchor and where.suffix == ".md" and anchor not in anchors_of(where):
            broken.append(target)
    return broken


def missing_paths(page: Path) -> list[str]:
    missing = []
    for name in sorted(set(REPO_PATH.findall(page.read_text()))):
        if PLACEHOLDER.search(name):
            continue
        path = ("plugins/" + name) if name.startswith("whitted/") else name
        if not (list(ROOT.glob(path)) if "*" in path else (ROOT / path).exists()):
            missing.append(name)
    return missing


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_every_relative_link_leads_somewhere(page):
    assert broken_links(page) == []


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_every_repository_path_a_page_names_exists(page):
    assert missing_paths(page) == []


def test_the_checks_see_a_broken_link_and_a_missing_path(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("# Title\n[here](nowhere.md) [up](#title) [down](#no-such) see `tests/test_gone.py`\n")
    assert broken_links(page) == ["nowhere.md", "#no-such"]
    assert missing_paths(page) == ["tests/test_gone.py"]


def test_readme_is_a_front_page():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 200
