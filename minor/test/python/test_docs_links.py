"""The documentation holds together: every relative Markdown link in README.md,
CHANGELOG.md and docs/*.md points to a file that exists (and, for a link with
#anchor into a Markdown file, to a heading that exists there), and the README
stays short (at most README_MAX_LINES lines). Links to the web are not followed.

The last tests check that the checker itself catches a broken link, on edited
temporary copies.
"""

import glob
import os
import re

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", ".."))
README_MAX_LINES = 200

# Pages that other work in progress writes and the docs already link. A link to one
# of these may point to a missing file, and to no other. The lead empties this list
# at merge, as those pages arrive (a test fails while a page here exists).
PENDING_PAGES = {
}

FENCE = re.compile(r"^\s*(```|~~~)")
INLINE_CODE = re.compile(r"`[^`\n]*`")
INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")
HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")


def doc_files(repo=REPO):
    files = [os.path.join(repo, "README.md"), os.path.join(repo, "CHANGELOG.md")]
    files += sorted(glob.glob(os.path.join(repo, "docs", "*.md")))
    return [f for f in files if os.path.isfile(f)]


def prose_lines(text):
    """(line number, line) outside fenced code blocks, inline code spans blanked."""
    in_fence = False
    for number, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line):
            in_fence = not in_fence
            continue
        if not in_fence:
            yield number, INLINE_CODE.sub("``", line)


def links(text):
    """(line number, target) of every inline link, image and reference definition."""
    out = []
    for number, line in prose_lines(text):
        out += [(number, m.group(1)) for m in INLINE_LINK.finditer(line)]
        m = REFERENCE_DEF.match(line)
        if m:
            out.append((number, m.group(1)))
    return out


def slug(heading):
    """The anchor GitHub gives a heading: link text kept, lower case, punctuation
    dropped (letters, digits, '_' and '-' kept), spaces turned into '-'."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = re.sub(r"[^\w\- ]", "", text.lower())
    return text.replace(" ", "-")


def anchors(text):
    """Every heading's anchor, with GitHub's -1, -2 suffixes for repeated ones."""
    seen, out = {}, set()
    in_fence = False
    for line in text.splitlines():
        if FENCE.match(line):
            in_fence = not in_fence
            continue
        m = None if in_fence else HEADING.match(line)
        if m:
            base = slug(m.group(2))
            n = seen.get(base, 0)
            seen[base] = n + 1
            out.add(base if n == 0 else "%s-%d" % (base, n))
    return out


def broken_links(path, repo=REPO, pending=PENDING_PAGES):
    """Readable problems of one Markdown file's relative links."""
    with open(path) as f:
        text = f.read()
    where = os.path.relpath(path, repo)
    problems = []
    for number, target in links(text):
        if SCHEME.match(target):
            continue  # http:, https:, mailto: ...
        file_part, _, anchor = target.partition("#")
        file_part = file_part.split("?", 1)[0]
        resolved = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) \
            if file_part else path
        rel = os.path.relpath(resolved, repo).replace(os.sep, "/")
        if not os.path.exists(resolved):
            if rel not in pending:
                problems.append("%s:%d: %s points to %s, which does not exist"
                                % (where, number, target, rel))
            continue
        if anchor and resolved.endswith(".md") and os.path.isfile(resolved):
            with open(resolved) as f:
                if anchor not in anchors(f.read()):
                    problems.append("%s:%d: %s: %s has no heading with anchor #%s"
                                    % (where, number, target, rel, anchor))
    return problems


def test_the_docs_exist():
    names = [os.path.relpath(f, REPO) for f in doc_files()]
    assert "README.md" in names
    assert os.path.join("docs", "index.md") in names, names


@pytest.mark.parametrize("path", doc_files(), ids=lambda p: os.path.relpath(p, REPO))
def test_every_relative_link_resolves(path):
    problems = broken_links(path)
    assert not problems, "\n".join(problems)


def test_readme_is_short():
    with open(os.path.join(REPO, "README.md")) as f:
        n = len(f.read().splitlines())
    assert n <= README_MAX_LINES, \
        "README.md has %d lines; at most %d: move the detail to docs/" % (n, README_MAX_LINES)


def test_pending_pages_are_linked_docs_pages():
    # The list is for pages the docs link and another change writes, nothing else.
    linked = set()
    for path in doc_files():
        with open(path) as f:
            for _, target in links(f.read()):
                if not SCHEME.match(target):
                    resolved = os.path.normpath(os.path.join(os.path.dirname(path),
                                                             target.partition("#")[0]))
                    linked.add(os.path.relpath(resolved, REPO).replace(os.sep, "/"))
    for page in PENDING_PAGES:
        assert page.startswith("docs/") and page.endswith(".md"), page
        assert page in linked, "%s is pending but nothing links it" % page


def test_a_page_that_exists_is_no_longer_pending():
    # Keeps the list honest: once a page is merged, its links are checked like any other.
    present = sorted(p for p in PENDING_PAGES if os.path.exists(os.path.join(REPO, p)))
    assert not present, "remove %s from PENDING_PAGES: the page exists now" % ", ".join(present)


# --- the checker catches real breakage ----------------------------------------

def _tree(tmp_path, readme, page="# Page\n\n## A section\n"):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "page.md").write_text(page)
    (tmp_path / "README.md").write_text(readme)
    return str(tmp_path / "README.md")


def test_a_good_link_passes(tmp_path):
    readme = _tree(tmp_path, "[p](docs/page.md) [s](docs/page.md#a-section) [w](https://x.org/y)\n")
    assert broken_links(readme, str(tmp_path), set()) == []


@pytest.mark.parametrize("link, expect", [
    ("[p](docs/pgae.md)", "does not exist"),
    ("![i](docs/images/none.png)", "does not exist"),
    ("[p](docs/page.md#no-such-section)", "no heading"),
    ("[r]: docs/missing.md", "does not exist"),
])
def test_a_broken_link_is_caught(tmp_path, link, expect):
    readme = _tree(tmp_path, "# x\n\n%s\n" % link)
    problems = broken_links(readme, str(tmp_path), set())
    assert len(problems) == 1 and expect in problems[0], problems


def test_a_broken_link_in_a_copy_of_the_real_readme_is_caught(tmp_path):
    with open(os.path.join(REPO, "README.md")) as f:
        text = f.read()
    assert "(docs/install.md)" in text
    copy = tmp_path / "README.md"
    copy.write_text(text.replace("(docs/install.md)", "(docs/instal.md)", 1))
    os.symlink(os.path.join(REPO, "docs"), str(tmp_path / "docs"))
    for name in ("LICENSE", "CHANGELOG.md"):
        os.symlink(os.path.join(REPO, name), str(tmp_path / name))
    problems = broken_links(str(copy), str(tmp_path))
    assert len(problems) == 1 and "docs/instal.md" in problems[0], problems


def test_only_pending_pages_may_be_missing(tmp_path):
    readme = _tree(tmp_path, "[a](docs/later.md) [b](docs/other.md)\n")
    problems = broken_links(readme, str(tmp_path), {"docs/later.md"})
    assert len(problems) == 1 and "docs/other.md" in problems[0], problems


def test_links_in_code_are_not_links(tmp_path):
    readme = _tree(tmp_path, "```\n[a](docs/none.md)\n```\n`[b](docs/none.md)`\n")
    assert broken_links(readme, str(tmp_path), set()) == []


def test_anchors_are_github_anchors():
    text = "# ROS API\n## Frames (REP 105)\n## serve_map: loading a saved map\n" \
           "## Record → replay\n## Notes\n## Notes\n```\n# not a heading\n```\n"
    assert anchors(text) == {"ros-api", "frames-rep-105", "serve_map-loading-a-saved-map",
                             "record--replay", "notes", "notes-1"}
