"""tests/check_paths.py: the repository's signposts point at what exists, and a planted stale
pointer (a path, a link, an anchor, a page name) is found."""
import subprocess
import sys

from conftest import ROOT

CHECK = [sys.executable, str(ROOT / "tests" / "check_paths.py")]


def test_every_path_link_and_page_named_in_the_repository_exists():
    result = subprocess.run(CHECK, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout


def test_planted_stale_pointers_are_each_found(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "src").mkdir()
    (tmp_path / "configs").mkdir()
    (tmp_path / "docs" / "page.md").write_text("# A page\n\n## Real heading\n")
    (tmp_path / "src" / "a.h").write_text(
        "// see docs/page.md and docs/gone.md, NOTES.md, configs/NAME.toml\n")
    (tmp_path / "docs" / "b.md").write_text(
        "[ok](page.md#real-heading) [file](missing.md) [anchor](page.md#no-such-heading)\n")
    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    subprocess.run(["git", "add", "."], cwd=tmp_path, check=True)
    result = subprocess.run(CHECK + [str(tmp_path)], capture_output=True, text=True)
    assert result.returncode == 1
    found = result.stdout
    assert "src/a.h:1: docs/gone.md: no such path" in found
    assert "NOTES.md: no page of that name" in found
    assert "missing.md: link to a missing file" in found
    assert "page.md#no-such-heading: link to a missing heading" in found
    assert "docs/page.md:" not in found and "configs/NAME" not in found  # a family: its folder
    assert len(found.splitlines()) == 4, found
