#!/usr/bin/env python3
"""Check that no function is longer than MAX_LINES lines (docs/CONTRIBUTING.md rule 3).

Usage: check_function_length.py [REPO_ROOT]   (default: the folder above this script)

Scans every git-tracked C/C++ file (SUFFIXES) for function bodies: free and member
functions, constructors, operators, GoogleTest bodies (TEST, TEST_F, ...) and lambdas at
namespace scope. A lambda or a local class inside a function counts as part of the function
that encloses it. A body's length is the number of lines from its opening brace to its
closing brace, both included.

A body longer than MAX_LINES is allowed when the line before its signature, or a line of the
signature itself (up to the opening brace), carries the comment

    // long-function: <why>

with a reason (a kernel that says why it is not split). Exits 0 when every function is
within the limit, 1 with one line per long function (file:line: name: N lines).
Standard library only.
"""

import os
import re
import subprocess
import sys

MAX_LINES = 80
SUFFIXES = (".cpp", ".hpp", ".h", ".c", ".inc")
EXEMPTION = re.compile(r"//\s*long-function:\s*\S")

# Statement texts (before an opening brace) that open a scope in which functions are looked
# for, not a function.
SCOPE_OPENER = re.compile(r"^(?:inline\s+)?(?:namespace\b|extern\s*(?:\"\")?\s*$)")
TYPE_OPENER = re.compile(
    r"^(?:template\s*<.*>\s*)?(?:typedef\s+)?(?:class|struct|union|enum)\b(?![^(]*\)\s*$)", re.S)
ACCESS = re.compile(r"^\s*(?:public|private|protected)\s*:(?!:)")
# A function's signature ends with its parameter list and qualifiers, or with a constructor's
# member initialisers (whose braces were collapsed to {}).
AFTER_PARAMETERS = re.compile(
    r"\)\s*(?:(?:const|volatile|noexcept|override|final|mutable|constexpr|&&|&)\b\s*|"
    r"noexcept\s*\(.*\)\s*|&&?\s*|->\s*[\w:<>,\s*&\[\]()]+?\s*|requires\b.*?)*$", re.S)
# Words before a parenthesis that are not a function's name.
NOT_NAMES = {"__attribute__", "alignas", "decltype", "__declspec", "noexcept"}
INITIALISERS = re.compile(r"\)\s*(?:noexcept\s*)?:(?!:)\s*[\w:]+.*[)}]\s*$", re.S)


def strip_code(text):
    """The text with comments, string and character literals and preprocessor lines blanked
    to spaces (newlines kept, so that offsets and line numbers are unchanged)."""
    out = list(text)
    n = len(text)
    i = 0
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # a preprocessor line, with its continuations
            j = i
            while j < n and (text[j] != "\n" or text[j - 1] == "\\"):
                j += 1
            _blank(out, i, j)
            i = j
            continue
        if c == "\n":
            line_start = True
            i += 1
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            _blank(out, i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            _blank(out, i, j)
            i = j
        elif c == "R" and i + 1 < n and text[i + 1] == '"' and (i == 0 or not _ident(text[i - 1])):
            m = re.match(r'R"([^()\\\s]{0,16})\(', text[i:])
            if not m:
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i + m.end())
            j = n if end < 0 else end + len(m.group(1)) + 2
            _blank(out, i + 1, j)
            i = j
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            _blank(out, i + 1, min(j, n))
            i = j + 1
        else:
            i += 1
    return "".join(out)


def _blank(out, i, j):
    for k in range(i, min(j, len(out))):
        if out[k] != "\n":
            out[k] = " "


def _ident(c):
    return c.isalnum() or c == "_"


def collapse_blocks(code, start, end, blocks):
    """code[start:end] with the inner brace blocks (offset pairs in `blocks`) as {}."""
    parts = []
    at = start
    for b0, b1 in blocks:
        if b0 < start or b1 > end:
            continue
        parts.append(code[at:b0 + 1])
        at = b1
    parts.append(code[at:end])
    return "".join(parts)


def is_function(statement):
    s = ACCESS.sub("", statement).strip()
    if not s or SCOPE_OPENER.match(s) or TYPE_OPENER.match(s):
        return False
    if s.endswith("=") or s.endswith(",") or s.startswith("return"):
        return False
    return bool(AFTER_PARAMETERS.search(s) or INITIALISERS.search(s))


def function_name(statement):
    s = " ".join(ACCESS.sub("", statement).split())
    m = re.match(r"(\w*TEST\w*)\s*\(([^)]*)\)", s)
    if m:
        return f"{m.group(1)}({m.group(2).strip()})"
    angle = paren = 0
    for k, ch in enumerate(s):  # the name before the first top-level parameter list
        if ch == "<":
            angle += 1
        elif ch == ">":
            angle = max(0, angle - 1)
        elif ch == ")":
            paren = max(0, paren - 1)
        elif ch == "(":
            paren += 1
            if angle or paren > 1:
                continue
            head = re.sub(r"<[^<>]*>", "", s[:k]).strip()
            m = re.search(r"((?:[\w~]+::)*(?:operator\s*\S+|[\w~]+))$", head)
            if m and m.group(1) in NOT_NAMES:
                continue  # __attribute__((...)), alignas(...): the name comes after
            if m:
                return m.group(1)
            if head.endswith("]"):
                return "lambda"
            break
    return s[:60]


def long_functions(text, limit=MAX_LINES):
    """[(line of the signature, name, length in lines)] of the bodies over `limit` lines that
    carry no exemption."""
    code = strip_code(text)
    lines = text.split("\n")
    line_of = _line_index(code)
    found = []
    # stack of (kind, open offset, statement start) with kind in scope | other | function
    stack = [("scope", -1, 0)]
    stmt_start = 0
    closed = []  # brace blocks closed in the current statement (collapsed when classifying)
    for i, ch in enumerate(code):
        top = stack[-1][0]
        if top != "scope":  # inside a function body or an initialiser: braces only nest
            if ch == "{":
                stack.append((top, i, stmt_start))
            elif ch == "}":
                kind, opened, start = stack.pop()
                parent = stack[-1][0]
                if kind == "function" and parent != "function":
                    _report(found, lines, line_of, code, start, opened, i, limit)
                    stmt_start = i + 1
                    closed = []
                elif kind == "other" and parent == "scope":
                    closed.append((opened, i))
            continue
        # in a scope (namespace, class, file): statements end at ';', '{...}' blocks open
        if ch == ";":
            stmt_start = i + 1
            closed = []
        elif ch == "{":
            statement = collapse_blocks(code, stmt_start, i, closed)
            if is_function(statement):
                stack.append(("function", i, stmt_start))
            elif _opens_scope(statement):
                stack.append(("scope", i, stmt_start))
                stmt_start = i + 1
                closed = []
            else:
                stack.append(("other", i, stmt_start))
        elif ch == "}":
            if len(stack) > 1:
                stack.pop()
            stmt_start = i + 1
            closed = []
    return found


def _opens_scope(statement):
    s = ACCESS.sub("", statement).strip()
    return bool(SCOPE_OPENER.match(s) or re.match(
        r"^(?:template\s*<.*>\s*)?(?:typedef\s+)?(?:class|struct|union)\b", s, re.S))


def _line_index(code):
    starts = [0]
    for k, ch in enumerate(code):
        if ch == "\n":
            starts.append(k + 1)

    def line_of(offset):
        lo, hi = 0, len(starts) - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if starts[mid] <= offset:
                lo = mid
            else:
                hi = mid - 1
        return lo + 1

    return line_of


def _report(found, lines, line_of, code, start, opened, closed_at, limit):
    first, last = line_of(opened), line_of(closed_at)
    length = last - first + 1
    if length <= limit:
        return
    # the signature's first line: its first character that is code
    k = start
    while k < opened and code[k].isspace():
        k += 1
    statement = code[k:opened]
    m = ACCESS.match(statement)
    if m:
        k += m.end()
        while k < opened and code[k].isspace():
            k += 1
    sig = line_of(k)
    window = lines[max(0, sig - 2):first]  # the line before the signature .. the brace line
    if any(EXEMPTION.search(line) for line in window):
        return
    found.append((sig, function_name(code[k:opened]), length))


def tracked_files(root):
    out = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True, check=True)
    return [p for p in out.stdout.decode().split("\0") if p.endswith(SUFFIXES)]


def main(argv):
    root = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    problems = []
    for path in tracked_files(root):
        full = os.path.join(root, path)
        if not os.path.isfile(full):
            continue  # deleted in the working tree
        with open(full, encoding="utf-8", errors="replace") as f:
            text = f.read()
        for line, name, length in long_functions(text):
            problems.append(f"{path}:{line}: {name}: {length} lines (> {MAX_LINES}); split it "
                            f"into named phases, or say why above it: // long-function: <why>")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} function(s) longer than {MAX_LINES} lines")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
