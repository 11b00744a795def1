#!/usr/bin/env python3
"""Signposts that tell the truth: every repository path named in a comment, a doc, a config or a
script exists, and every Markdown link resolves (its file, and its #anchor among the target's
headings as GitHub makes them).

    tests/check_paths.py [ROOT]      # exit 1 and a line per stale pointer

A path is a word that starts with one of the repository's top-level folders (src/, docs/,
configs/, ...) and ends in a file name or a folder; words with a placeholder (NAME, DIR, N, a
glob's *) stand for many files and are checked by their folder only. Generated places (build/,
runs/, report/ outputs written by commands) are not pointers into the repository.
"""
import fnmatch
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[1])
TOP = ("src", "docs", "configs", "experiments", "scripts", "tests", "bench", "examples",
       "python", "apps", "results", "tools", "assets", "cmake", "fuzz", "proto")
PATH = re.compile(r"(?<![\w./$-])((?:%s)/[\w./*<>{},$-]*)" % "|".join(TOP))
# a path inside src/dppo/ named from its room, as the sources do (tasks/registry.cc)
ROOMS = ("algo", "config", "distributed", "env", "eval", "export", "nav", "nn", "risk", "runner",
         "runtime", "tasks", "util", "viz", "play", "model")
ROOM_PATH = re.compile(r"(?<![\w./$-])((?:dppo/)?(?:%s)/[\w/]+\.(?:h|cc))\b" % "|".join(ROOMS))
LINK = re.compile(r"\]\(([^)\s]+)\)")
PLACEHOLDER = re.compile(r"[A-Z]{2,}|[<>{}$]|seed[NS]\b|_N\b")
DOC_NAME = re.compile(r"(?<![\w./-])([\w-]+\.md)\b")  # a page named bare: FACTS.md
WHOLE_LINK = re.compile(r"\[[^\]]*\]\([^)]*\)")
TEXT = {".h", ".cc", ".md", ".toml", ".sh", ".py", ".txt", ".cmake", ".in", ".js", ".yml", ""}


TRACKED = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout.split()


PAGE_NAMES = {pathlib.Path(n).name for n in TRACKED if n.endswith(".md")}


def tracked_files():
    return [ROOT / n for n in TRACKED if pathlib.Path(n).suffix in TEXT and (ROOT / n).is_file()
            and not n.startswith(("results/", "assets/", ".ci/")) and n not in SELF]


# this checker and its test name stale pointers on purpose; .gitignore names generated files
SELF = {"tests/check_paths.py", "tests/python/test_paths.py", ".gitignore"}


def slug(heading):
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def anchors(markdown):
    return {slug(line.lstrip("#")) for line in markdown.read_text().splitlines()
            if line.startswith("#")}


def exists(word):
    word = word.rstrip("/.")
    if PLACEHOLDER.search(word):  # a family of files: the folder above the placeholder
        parts = word.split("/")
        first = next(i for i, part in enumerate(parts) if PLACEHOLDER.search(part))
        return (ROOT / "/".join(parts[:first])).exists()
    if "*" in word:  # a glob (git's: * crosses folders): at least one tracked file
        return any(fnmatch.fnmatch(name, word) for name in TRACKED)
    # a file, a folder, a program the build makes from WORD.cc (tools/urdf_to_mjcf) or the
    # header protoc makes from a .proto
    made_from = [ROOT / (word + ".cc"), ROOT / word.replace(".pb.h", ".proto")]
    return any(p.exists() for p in [ROOT / word] + made_from)


def room_exists(word):
    word = word.removeprefix("dppo/")
    return (ROOT / "src" / "dppo" / word).exists()


def stale_in(path):
    text = path.read_text(errors="replace")
    found = []
    for lineno, line in enumerate(text.splitlines(), 1):
        prose = WHOLE_LINK.sub("", line) if path.suffix == ".md" else line  # links: below
        for word in PATH.findall(prose):
            word = word.rstrip(".,")
            if not exists(word):
                found.append((lineno, word, "no such path"))
        for word in DOC_NAME.findall(prose):
            if word not in PAGE_NAMES:
                found.append((lineno, word, "no page of that name in the repository"))
        for word in ROOM_PATH.findall(prose):
            if not room_exists(word):
                found.append((lineno, word, "no such file in src/dppo/"))
        if path.suffix != ".md":
            continue
        for target in LINK.findall(line):
            if re.match(r"[a-z]+:", target):  # http:, mailto:
                continue
            file, _, anchor = target.partition("#")
            resolved = (path.parent / file).resolve() if file else path
            if not resolved.exists():
                found.append((lineno, target, "link to a missing file"))
            elif anchor and resolved.suffix == ".md" and anchor not in anchors(resolved):
                found.append((lineno, target, "link to a missing heading"))
    return found


def main():
    stale = [(path, *item) for path in tracked_files() for item in stale_in(path)]
    for path, lineno, word, why in stale:
        print(f"{path.relative_to(ROOT)}:{lineno}: {word}: {why}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
