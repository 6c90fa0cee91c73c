#!/usr/bin/env python3
"""Tests of scripts/check_doc_refs.py on a made-up repository in a scratch folder: a citation
that climbs above the repository is an error; a dangling file or section is an error;
citations that resolve pass."""
import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                       "check_doc_refs.py")


def check(files):
    """Runs the checker on a git repository holding `files` (path -> text, where <TOP> stands
    for the folder that holds the repository); (rc, output with <TOP> put back)."""
    with tempfile.TemporaryDirectory() as top:
        repo = os.path.join(top, "repo")
        for path, text in files.items():
            os.makedirs(os.path.dirname(os.path.join(repo, path)) or repo, exist_ok=True)
            with open(os.path.join(repo, path), "w") as f:
                f.write(text.replace("<TOP>", top))
        subprocess.run(["git", "init", "-q", repo], check=True)
        subprocess.run(["git", "-C", repo, "add", "-A"], check=True)
        r = subprocess.run([sys.executable, CHECKER, repo], capture_output=True, text=True)
        return r.returncode, r.stdout.replace(top, "<top>")


class CheckDocRefs(unittest.TestCase):
    def test_resolving_citations_pass(self):
        rc, out = check({"docs/A.md": "# A\n## 2. Two\nSee B.md and ../docs/B.md.\n",
                         "docs/B.md": "# B\n", "x.cpp": "// docs/A.md §2\n"})
        self.assertEqual(rc, 0, out)

    def test_a_chain_of_dotdot_above_the_root_is_outside(self):
        rc, out = check({"docs/A.md": "See ../../notes/DESIGN.md.\n"})
        self.assertEqual(rc, 1, out)
        self.assertIn("../../notes/DESIGN.md: points outside the repository", out)

    def test_a_missing_file_and_a_missing_section_are_dangling(self):
        rc, out = check({"docs/A.md": "# A\n## 1. One\n", "x.cpp": "// docs/A.md §3, docs/Z.md\n"})
        self.assertEqual(rc, 1, out)
        self.assertIn("docs/Z.md", out)
        self.assertIn("§3", out)


if __name__ == "__main__":
    unittest.main()
