#!/usr/bin/env python3
"""Tests of scripts/check_function_length.py on small made-up sources (ctest
FunctionLengthChecker): what counts as a function, how long it is, and the exemption."""

import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import check_function_length as check  # noqa: E402


def body(n):
    """n lines of statements."""
    return "".join(f"  x += {k};\n" for k in range(n))


def function(signature, n, before=""):
    """A function whose body (braces included) is n + 2 lines."""
    return f"{before}{signature} {{\n{body(n)}}}\n"


def names(source, limit=check.MAX_LINES):
    return [(line, name, length) for line, name, length in check.long_functions(source, limit)]


class LengthAndLimit(unittest.TestCase):
    def test_a_body_of_the_limit_passes_and_one_line_more_fails(self):
        self.assertEqual(names(function("int f(int x)", 78)), [])
        self.assertEqual(names(function("int f(int x)", 79)), [(1, "f", 81)])

    def test_the_line_is_the_signature_s_first_line(self):
        src = "// f\nint\nf(int x,\n  int y)" + " {\n" + body(90) + "}\n"
        self.assertEqual(names(src), [(2, "f", 92)])


class WhatIsAFunction(unittest.TestCase):
    def test_members_constructors_operators_and_tests(self):
        src = ("namespace a::b {\nstruct S : Base {\n public:\n"
               + function("  S(int v) : Base(v), w_{v}", 85)
               + function("  bool operator==(const S& o) const noexcept", 85)
               + function("  auto get() const -> int", 85)
               + "  int w_{0};\n};\n}  // namespace a::b\n"
               + function("TEST(Suite, Name)", 85)
               + function("__attribute__((target(\"avx2\"))) void kernel_avx2(double* p)", 85))
        self.assertEqual([n for _, n, _ in names(src)],
                         ["S", "operator==", "get", "TEST(Suite, Name)", "kernel_avx2"])

    def test_a_lambda_counts_in_its_enclosing_function(self):
        inner = "  auto g = [&](int y) {\n" + body(50) + "  };\n"
        src = "void f() {\n" + inner + body(30) + "}\n"
        self.assertEqual(names(src), [(1, "f", 84)])
        self.assertEqual(names("void f() {\n" + inner + "}\n"), [])

    def test_initialisers_classes_and_enums_are_not_functions(self):
        src = ("const std::array<int, 3> k{\n" + ",\n".join(["1"] * 100) + "};\n"
               "enum class E {\n" + ",\n".join(f"e{k}" for k in range(100)) + "\n};\n"
               "struct T {\n" + "  int m;\n" * 100 + "};\n")
        self.assertEqual(names(src), [])

    def test_braces_in_comments_strings_and_the_preprocessor_do_not_count(self):
        src = ("#define OPEN {\n"
               "void f() {\n  // }\n  const char* s = \"}}\";\n  char c = '}';\n"
               "  const char* r = R\"x(})x\";\n  /* } */\n" + body(90) + "}\n"
               "void g() {\n" + body(10) + "}\n")
        self.assertEqual(names(src), [(2, "f", 97)])


class Exemption(unittest.TestCase):
    def test_the_comment_above_or_on_the_signature_exempts(self):
        why = "// long-function: one pass over the lanes, split it costs 20 %\n"
        self.assertEqual(names(function("void f()", 90, before=why)), [])
        self.assertEqual(names(function("void f()  " + why.strip() + "\n", 90)), [])

    def test_a_comment_without_a_reason_or_further_up_does_not(self):
        self.assertEqual(len(names(function("void f()", 90, before="// long-function:\n"))), 1)
        far = "// long-function: a reason\n// another comment\n"
        self.assertEqual(len(names(function("void f()", 90, before=far))), 1)


if __name__ == "__main__":
    unittest.main()
