#!/usr/bin/python3
"""Fails if the code the front ends share (app/jobs/, app/sweep/) prints, naming each line.

    /usr/bin/python3 tests/check_shared_code_prints_nothing.py [SOURCE_DIR]

What a job or a sweep has to say travels as data (a WarnFn, the sweep's progress and problem
sinks), so the studio and the Python module can show it; only the CLI writes to the terminal.
Any mention counts, comments included: a comment naming a stream is where a print starts.
snprintf and vsnprintf format into memory and pass, as does GCC's format(printf, ...) attribute.
"""
import pathlib
import re
import sys

SHARED = ("app/jobs", "app/sweep")
PRINTING = re.compile(
    r"(?<!format\()\b(?:std::)?(?:printf|fprintf|vprintf|vfprintf|puts|fputs|putchar|perror)\b"
    r"|\bstd::(?:cout|cerr|clog)\b|\bstd(?:out|err)\b|\bSTD(?:OUT|ERR)_FILENO\b")


def offences(root):
    found = []
    for folder in SHARED:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".h", ".cpp"):
                continue
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                if PRINTING.search(line):
                    found.append(f"{path.relative_to(root)}:{number}: {line.strip()}")
    return found


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    found = offences(root)
    if found:
        print("shared code that prints (say it through the request's sink instead):", file=sys.stderr)
        for f in found:
            print("  " + f, file=sys.stderr)
        return 1
    print("shared code: nothing under " + ", ".join(SHARED) + " prints")
    return 0


if __name__ == "__main__":
    sys.exit(main())
