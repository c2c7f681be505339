"""tests/check_function_length.py on hand-made sources whose lengths are counted by hand (from the
opening brace's line to the closing brace's line, both counted):
what it must count (functions, members, lambdas) and what it must not (classes, namespaces,
braces in strings, comments and raw strings)."""
import importlib.util
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CHECK = os.path.join(HERE, "..", "check_function_length.py")
spec = importlib.util.spec_from_file_location("check_function_length", CHECK)
check = importlib.util.module_from_spec(spec)
spec.loader.exec_module(check)


def body(n):
    return "".join(f"  x += {i};\n" for i in range(n))


def lengths(text):
    return {name: lines for name, _, lines in check.functions(text)}


def test_a_free_function_counts_its_lines_from_brace_to_brace():
    assert lengths("namespace lp {\nint f(int x) {\n" + body(81) + "}\n}\n") == {"f": 83}
    assert lengths("int g() const noexcept {\n" + body(3) + "}\n") == {"g": 5}


def test_members_constructors_and_lambdas_count_classes_do_not():
    src = ("struct S : Base {\n"
           "  S(int a) : a_{a}, b_(a) {\n" + body(4) + "  }\n"
           "  void run() {\n"
           "    tbb::parallel_for(r, [&](const Range& range) {\n" + body(5) + "    });\n"
           "  }\n"
           "  int a_{0}, b_ = 1;\n"
           "};\n")
    assert lengths(src) == {"S": 6, "run": 9, "lambda in tbb::parallel_for": 7}
    assert lengths("int one() { return 1; }\n") == {"one": 1}


def test_braces_in_literals_comments_and_raw_strings_are_not_code():
    src = ('void f() {\n'
           '  const char* s = "}}}";  // } a comment\n'
           '  /* { */ char c = \'}\';\n'
           '  auto r = R"html(<p>}</p>\n}\n)html";\n'
           '}\n'
           'void g() {\n' + body(2) + '}\n')
    assert lengths(src) == {"f": 7, "g": 4}


def test_control_blocks_are_part_of_their_function():
    src = "void f() {\n  if (a) {\n" + body(2) + "  }\n  for (;;) {\n  }\n}\n"
    assert lengths(src) == {"f": 8}


def test_the_check_fails_on_a_long_function_and_names_it(tmp_path):
    (tmp_path / "app").mkdir()
    (tmp_path / "app" / "long.cpp").write_text("void too_long() {\n" + body(79) + "}\nvoid fine() {\n" + body(78) + "}\n")
    r = subprocess.run([sys.executable, CHECK, str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 1
    assert "app/long.cpp:1: too_long: 81 lines" in r.stdout
    assert "fine" not in r.stdout
    (tmp_path / "app" / "long.cpp").write_text("void fine() {\n" + body(78) + "}\n")
    assert subprocess.run([sys.executable, CHECK, str(tmp_path)], capture_output=True).returncode == 0
