#!/usr/bin/env python3
"""Check that no reference in the tree dangles.

Usage: check_doc_refs.py [REPO_ROOT]       (default: the folder above this script)

Scans every git-tracked text file (C/C++, CMake, shell, Python, JSON, Markdown) for

  * references to files: paths ending in one of EXTENSIONS, written bare
    (docs/GAS.md, solid_solver/setup.cpp), in Markdown links, relative to the citing
    file's folder (GAS.md inside docs/), with brace lists (setup.{hpp,cpp}) or globs
    (configs/verification/*.json). Each must exist relative to the repository root or to
    the citing file's folder (a glob must match at least one tracked file);
  * section citations right after a Markdown document's name: `§N` / `§N.M`
    (docs/PHYSICS.md §1.4, DESIGN.md §1–3, §7), `rule N` after CONTRIBUTING.md, or a quoted
    heading (CONTRIBUTING.md, "Adding a gas model"). The document must have a heading that
    begins with that number ("## 4. ...", "### 1.4 ...", "### 5. ..." or "### Rule 5 ..."
    for rules) or with that text;
  * paths that point outside the repository: a chain of ../ that climbs above the
    repository root from the citing file's folder: always an error, whatever it names.

Names of the files a run produces (OUTPUT_NAMES) are outputs, not references. Exits 0 when
everything resolves, 1 with one line per problem (file:line: reference: what is wrong).
Standard library only; runs in well under a second on the whole tree.
"""

import os
import re
import subprocess
import sys

# The file kinds that are scanned (by suffix, or by whole name).
SCANNED_SUFFIXES = (".c", ".h", ".cpp", ".hpp", ".inc", ".cmake", ".sh", ".py", ".json",
                    ".md", ".in")
SCANNED_NAMES = ("CMakeLists.txt",)

# A reference is a path ending in one of these (longest first, so .hpp wins over .h).
EXTENSIONS = ("xdmf", "cmake", "json", "hpp", "cpp", "inc", "csv", "txt", "md", "py", "sh",
              "h5", "h", "c")

# Names of files that a run writes, or that examples in the docs and tests make up (bare
# names, or the last component of a path such as results/<name>/histories.csv). They are
# never looked up in the tree.
OUTPUT_NAMES = {
    # a run's results folder (docs/DESIGN.md §7)
    "gas.h5", "solid.h5", "scene.xdmf", "histories.csv", "run.json",
    "scene.resolved.json", "fragments.csv", "passing.csv", "fragments.json",
    # the scene a test writes into its scratch folder
    "scene.json",
    # the coupler's file of a restart set (results/<name>/restart/<set>/, docs/COUPLING.md)
    "coupler.json",
    # made-up names in examples: a user's scene (README's error messages), a user's solver
    # and its field file (docs/COUPLING.md), a field file a test expects to be refused
    "x.json", "my_gas.py", "my_gas.h5", "x.h5",
}

# Files the build generates from a tracked template (configure_file), cited by their
# generated path.
GENERATED = {"common/version.hpp"}

# Placeholders in usage lines and examples (`coupler SCENE.json`).
PLACEHOLDERS = {"SCENE.json", "FILE.json", "Name.cpp", "Name.json"}

# Path prefixes of things outside the repository that name no file of ours: system
# headers and programs, shared memory, the build and results folders (made by a build or
# a run, not tracked).
FOREIGN_PREFIXES = ("/usr/", "/dev/", "/proc/", "/tmp/", "/etc/", "/opt/", "/bin/",
                    "build/", "results/", "/path/to/", "path/to/")

# This script's own documentation shows references that must not resolve.
# The checker and its tests cite made-up files on purpose.
SELF = ("scripts/check_doc_refs.py", "tests/lint/test_check_doc_refs.py")

# A chain of ../ followed by a name: outside the repository when it climbs higher than the
# citing file's folder is deep (outside_refs).
UP_RE = re.compile(r"(?<![\w.-])((?:\.\./)+)[\w.\-]")


def outside_refs(line, citing_dir):
    """The references of `line` that leave the repository: ../ chains that climb above its
    root from `citing_dir`. (Absolute paths are not judged here: where a checkout lives
    differs from machine to machine; a cited absolute file that is not in the tree is
    reported as dangling below.)"""
    depth = len([p for p in citing_dir.split("/") if p])
    found = [m.start() for m in UP_RE.finditer(line) if m.group(1).count("../") > depth]
    return [line[i:].split()[0].strip("`'\"()[],;").rstrip(".:") for i in sorted(found)]

NAME_CHARS = r"[\w.\-{},*+]"
PATH_RE = re.compile(
    r"(?<![\w.\-/{}*<>$@])"                     # not in the middle of a longer token
    r"(?P<path>/?(?:" + NAME_CHARS + r"+/)*"      # folders
    + NAME_CHARS + r"*[\w}*]\.(?:" + "|".join(EXTENSIONS) + r"))"
    r"(?![\w])")                                # the extension ends the token

# A document's name ends at ".md"; the citation follows it, perhaps after a Markdown link
# ([X.md](X.md) §1), a possessive ('s) or a line break inside a comment or a string literal.
DOC_END_RE = re.compile(r"\.md\b")
DOC_NAME_RE = re.compile(r"(?:[\w.\-]+/)*[A-Z][\w\-]*$")
CITE_RE = re.compile(
    r"(?:\]\([^)\s]*\))?(?:'s)?"
    r"[ \t\"]*(?:\n[ \t]*(?://|#|\*|\")?[ \t\"]*)?"
    r"(?P<cite>§\s*\d+(?:\.\d+)?(?:\s*[–-]\s*§?\d+(?:\.\d+)?)?"
    r"(?:\s*(?:,|and)\s*§\s*\d+(?:\.\d+)?(?:\s*[–-]\s*§?\d+(?:\.\d+)?)?)*"
    r"|rules?\s+\d+(?:\s*(?:,|and)\s*\d+)*)")
TITLE_RE = re.compile(r",?[ \t]+\"(?P<title>[A-Z][^\"\n/]{2,60})\"")
NUMBER_RE = re.compile(r"\d+(?:\.\d+)?")
TITLE_LINE_RE = re.compile(r"^#{1,6}[ \t]+(?:[\d.]+[ \t]+)?(.+?)[ \t]*$", re.MULTILINE)
HEADING_RE = re.compile(r"^#{1,6}\s+(?:§\s*)?(?:Rule\s+)?(\d+(?:\.\d+)?)(?=[.\s):—–-]|$)",
                        re.MULTILINE)
INCLUDE_RE = re.compile(r"^\s*#\s*include\s*[<\"]")
INCLUDE_LINE_RE = re.compile(r"^[ \t]*#[ \t]*include[^\n]*", re.MULTILINE)
PLACEHOLDER_RE = re.compile(r"[<>]|\bNAME\b|\bNN\b|\.\.\.")


def tracked_files(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True,
                         capture_output=True).stdout.decode()
    return [f for f in out.split("\0") if f]


def scanned(path):
    name = os.path.basename(path)
    return name in SCANNED_NAMES or name.endswith(SCANNED_SUFFIXES)


def expand_braces(path):
    """a/{b,c}.hpp -> [a/b.hpp, a/c.hpp] (nested lists too)."""
    m = re.search(r"\{([^{}]*)\}", path)
    if not m:
        return [path]
    out = []
    for alt in m.group(1).split(","):
        out.extend(expand_braces(path[:m.start()] + alt + path[m.end():]))
    return out


class Tree:
    """The tracked files and folders, for existence checks without touching the disk."""

    def __init__(self, root, files):
        self.root = root
        self.files = set(files)
        self.dirs = {""}
        for f in files:
            d = os.path.dirname(f)
            while d and d not in self.dirs:
                self.dirs.add(d)
                d = os.path.dirname(d)
        self.basenames = {os.path.basename(f) for f in files}
        self.headings = {}

    def exists(self, rel):
        if any(c in rel for c in "*?["):
            rx = re.compile("^" + re.escape(rel).replace(r"\*", "[^/]*") + "$")
            return any(rx.match(f) for f in self.files)
        return rel in self.files or rel in self.dirs

    def resolve(self, ref, citing_dir):
        """The repository path ref names, or None; '..' that leaves the tree is None too."""
        for base in (citing_dir, ""):
            rel = os.path.normpath(os.path.join(base, ref)) if ref else base
            if rel.startswith(".."):
                continue
            rel = "" if rel == "." else rel
            if self.exists(rel):
                return rel
        return None

    def _read(self, root, doc):
        if doc not in self.headings:
            with open(os.path.join(root, doc), encoding="utf-8", errors="replace") as f:
                text = f.read()
            self.headings[doc] = (set(HEADING_RE.findall(text)), TITLE_LINE_RE.findall(text))
        return self.headings[doc]

    def sections(self, root, doc):
        """The numbers that begin the document's headings: {"1", "1.2", ...}."""
        return self._read(root, doc)[0]

    def titles(self, root, doc):
        """The text of the document's headings, without their numbers."""
        return self._read(root, doc)[1]


def cited_numbers(cite):
    """'§1–3, §7' -> ['1', '2', '3', '7']; '§1.2' -> ['1.2']; 'rule 5' -> ['5']."""
    out = []
    for part in re.split(r"\s*(?:,|and)\s*", cite.replace("rules", "").replace("rule", "")):
        nums = NUMBER_RE.findall(part)
        if len(nums) == 2 and "." not in nums[0] + nums[1]:
            out.extend(str(n) for n in range(int(nums[0]), int(nums[1]) + 1))
        else:
            out.extend(nums)
    return out


# What each language's comments and string literals look like. In these files only comments
# (strict, like prose) and string literals (lenient: a bare name there is one the program
# joins to a folder of its own at run time) are scanned; code is the compiler's or CMake's
# to check.
LEXERS = {
    "c": re.compile(r'(?P<s>R"(?P<d>[^(\s"]*)\((?:.|\n)*?\)(?P=d)"|"(?:\\.|[^"\\\n])*"'
                    r"|'(?:\\.|[^'\\\n])*')|(?P<c>//[^\n]*|/\*(?:.|\n)*?\*/)"),
    "py": re.compile(r'(?P<s>"""(?:.|\n)*?"""|\'\'\'(?:.|\n)*?\'\'\''
                     r'|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\')|(?P<c>#[^\n]*)'),
    "cmake": re.compile(r'(?P<s>"(?:\\.|[^"\\])*")|(?P<c>#[^\n]*)'),
}


def language(path):
    name = os.path.basename(path)
    if name == "CMakeLists.txt" or name.endswith(".cmake"):
        return "cmake"
    if name.endswith(".py"):
        return "py"
    if name.endswith((".c", ".h", ".cpp", ".hpp", ".inc", ".in")):
        return "c"
    return None                                 # Markdown, JSON, shell: every character


def blank(text, start, end):
    """text[start:end] reduced to its line breaks, between spaces."""
    return " " + "\n" * text.count("\n", start, end) + " "


def masked(text, lang):
    """(strict, lenient): copies of text with the same lines, with everything but the
    comments (strict) or the string literals (lenient) blanked out (a blanked stretch keeps
    only its line breaks). #include lines are blanked in both: the compiler checks them."""
    if lang is None:
        return text, ""
    if lang == "c":
        text = INCLUDE_LINE_RE.sub(" ", text)
    pieces = {"c": [], "s": []}
    last = {"c": 0, "s": 0}
    for m in LEXERS[lang].finditer(text):
        kind = "s" if m.group("s") is not None else "c"
        pieces[kind].append(blank(text, last[kind], m.start()))
        pieces[kind].append(m.group())
        last[kind] = m.end()
    for kind in ("c", "s"):
        pieces[kind].append(blank(text, last[kind], len(text)))
    return "".join(pieces["c"]), "".join(pieces["s"])


def check_paths(tree, path, text, lenient, problems):
    """lenient (string literals): only paths with a folder are looked up; a bare name is data
    the program puts in a folder of its choosing (a scratch folder, a results folder)."""
    citing_dir = os.path.dirname(path)
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        for what in outside_refs(line, citing_dir):
            problems.append(f"{path}:{number}: {what}: points outside the repository")
        if INCLUDE_RE.match(line):
            continue                            # the compiler checks #include lines
        for m in PATH_RE.finditer(line):
            ref = m.group("path").lstrip("*+")
            name = os.path.basename(ref)
            if (PLACEHOLDER_RE.search(ref) or name in OUTPUT_NAMES or ref in PLACEHOLDERS or ref in GENERATED
                    or ref.startswith(FOREIGN_PREFIXES) or ref.startswith("./build/")):
                continue
            if ref.startswith("/") and not (line[max(m.start() - 1, 0)] in "\"'}"
                                            and ref.split("/")[1] in tree.dirs):
                continue                        # an absolute path of the system
            if lenient and "/" not in ref:
                continue                        # a bare name in a string: the program's folder
            candidates = expand_braces(ref.lstrip("/"))
            missing = [c for c in candidates if tree.resolve(c, citing_dir) is None]
            if missing:
                untracked = any(os.path.exists(os.path.join(tree.root, c.lstrip("/")))
                                or os.path.exists(os.path.join(tree.root, citing_dir, c))
                                for c in missing)
                problems.append(f"{path}:{number}: {ref}: no such file in the repository "
                                f"(looked in ./ and {citing_dir or '.'}/"
                                + ("; it exists but git does not track it" if untracked else "")
                                + ")")


def check_title(root, tree, path, text, doc_name, doc, title, problems):
    """docs/X.md, "A heading": X.md must have a heading that begins with that text."""
    want = title.group("title").lower()
    if not any(t.lower().startswith(want) for t in tree.titles(root, doc)):
        number = text.count("\n", 0, title.start("title")) + 1
        problems.append(f'{path}:{number}: {doc_name} "{title.group("title")}": {doc} has '
                        "no heading that begins with it")


def check_sections(root, tree, path, text, problems):
    citing_dir = os.path.dirname(path)
    for end in DOC_END_RE.finditer(text):
        name = DOC_NAME_RE.search(text, max(0, end.start() - 200), end.start())
        cite = CITE_RE.match(text, end.end())
        title = TITLE_RE.match(text, end.end())
        if not name or not (cite or title):
            continue
        if name.start() > 0 and text[name.start() - 1] in "\w.-":
            continue
        doc_name = text[name.start():end.end()]
        doc = tree.resolve(doc_name, citing_dir)
        if doc is None or not doc.endswith(".md"):
            continue                            # a missing document is reported by check_paths
        if title:
            check_title(root, tree, path, text, doc_name, doc, title, problems)
            continue
        cited = cite.group("cite")
        if cited.startswith("rule") and not doc.endswith("CONTRIBUTING.md"):
            continue
        have = tree.sections(root, doc)
        for n in cited_numbers(cited):
            if n not in have:
                number = text.count("\n", 0, cite.start("cite")) + 1
                kind = "rule " if cited.startswith("rule") else "§"
                problems.append(f"{path}:{number}: {doc_name} {kind}{n}: {doc} has no "
                                f"heading that begins with {n}")


def main(argv):
    root = os.path.abspath(argv[1] if len(argv) > 1 else
                           os.path.join(os.path.dirname(__file__), ".."))
    files = tracked_files(root)
    tree = Tree(root, files)
    problems = []
    for path in files:
        if path in SELF or not scanned(path) or not os.path.isfile(os.path.join(root, path)):
            continue
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
            text = f.read()
        strict, lenient = masked(text, language(path))
        check_paths(tree, path, strict, False, problems)
        check_paths(tree, path, lenient, True, problems)
        for part in (strict, lenient):
            if ".md" in part:
                check_sections(root, tree, path, part, problems)
    for p in problems:
        print(p)
    if problems:
        print(f"check_doc_refs: {len(problems)} dangling reference(s) in {root}")
        return 1
    print(f"check_doc_refs: {len(files)} tracked files, every reference resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
