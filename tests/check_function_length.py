#!/usr/bin/python3
"""Fails if a function of the project's layers has a body over 80 lines, naming each.

    /usr/bin/python3 tests/check_function_length.py [SOURCE_DIR] [--limit N] [--all]

Scans every .h and .cpp under framework/, strategies/, app/ and python/ (CTest runs it as
layers.no_function_over_80_lines). A function's length is its lines from its opening brace's line to
its closing brace's line, both counted, blank and comment lines included (the count a reader sees); lambdas are functions too (an 87-line
lambda is as hard to read as an 87-line function). --all prints every function over the limit's
half, longest first, for whoever is splitting them.

Not a C++ parser: comments, string and character literals (raw strings too) and preprocessor
lines are blanked, then each '{' is classified by the text since the previous ';', '{' or '}'.
A brace after ')' (and qualifiers) at namespace or class scope opens a function, as does a brace
after a lambda's capture list anywhere; 'namespace', 'extern "C"' and class keywords open scopes
that may hold functions; another brace at those scopes is an initializer, whose closing brace
continues the declaration's head; anything else is a block of the scope it is in.
"""
import argparse
import pathlib
import re
import sys

LAYERS = ("framework", "strategies", "app", "python")

_RAW_STRING = re.compile(r'R"([^(\s]{0,16})\((.*?)\)\1"', re.S)
_LITERAL = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
_QUALIFIERS = r"(?:\s|const\b|noexcept(?:\([^()]*\))?|override\b|final\b|mutable\b|constexpr\b|&|->\s*[\w:<>,\s*&]+)*"
_FUNCTION_HEAD = re.compile(r"\)" + _QUALIFIERS + r"$")
_LAMBDA_HEAD = re.compile(r"\[[^\[\]]*\]\s*(?:\((?:[^()]|\([^()]*\))*\))?" + _QUALIFIERS + r"$")
_SCOPE_HEAD = re.compile(r"^\s*(?:(?:inline\s+)?namespace\b|extern\s*\"\"|(?:template\s*<.*>\s*)?(?:class|struct|union)\b)",
                         re.S)
_CONTROL = re.compile(r"\b(?:if|for|while|switch|catch)\s*\(")


def _blank(match):
    """Keeps a literal's newlines (line numbers stay right) and nothing of its braces."""
    text = match.group(0)
    if text.startswith("//") or text.startswith("/*"):
        return re.sub(r"[^\n]", " ", text)
    return text[0] + re.sub(r"[^\n]", " ", text[1:-1]) + text[-1]


def strip_code(text):
    """The source with comments, literals and preprocessor lines blanked, line for line."""
    text = _RAW_STRING.sub(lambda m: 'R""' + "\n" * m.group(0).count("\n"), text)
    text = _LITERAL.sub(_blank, text)
    return re.sub(r"(?m)^\s*#.*$", "", text)


def _name_of(head, lambda_):
    """The function's name as far as its head says: the identifier before its parameters; a
    lambda is named by the call it is passed to."""
    if lambda_:
        callee = re.findall(r"([\w:~]+)\s*\(", head[: head.rfind("[")])
        return "lambda in " + (callee[-1] if callee else "?")
    names = re.findall(r"(operator\s*\S+?|~?[A-Za-z_][\w:]*(?:<[^<>]*>)?)\s*\(", head)
    return names[0] if names else head.strip()[:40]


def functions(text):
    """(name, first body line, body lines) of every function and lambda in one source."""
    code = strip_code(text)
    found = []
    stack = []  # (kind, line of '{', name or head): scope, function, initializer or block
    head_start = 0
    line = 1
    for i, ch in enumerate(code):
        if ch == "\n":
            line += 1
        elif ch in "{};":
            head = code[head_start:i]
            head_start = i + 1
            if ch == ";":
                continue
            if ch == "}":
                if stack:
                    kind, start, name = stack.pop()
                    if kind == "function":
                        found.append((name, start, line - start + 1))
                    elif kind == "initializer":  # a brace initializer goes on the declaration's head
                        head_start = name
                continue
            in_scope = all(kind == "scope" for kind, _, _ in stack)
            flat = " ".join(head.split())
            if _LAMBDA_HEAD.search(flat):
                stack.append(("function", line, _name_of(flat, True)))
            elif in_scope and _SCOPE_HEAD.search(flat) and not _FUNCTION_HEAD.search(flat):
                stack.append(("scope", line, flat))
            elif in_scope and _FUNCTION_HEAD.search(flat) and not _CONTROL.search(flat):
                stack.append(("function", line, _name_of(flat, False)))
            elif in_scope:
                # A brace initializer at class or namespace scope (a member's, or one in a
                # constructor's initializer list): the head goes on after it.
                stack.append(("initializer", line, i - len(head)))
            else:
                stack.append(("block", line, flat))
    return found


def sources(root):
    for layer in LAYERS:
        for path in sorted((root / layer).rglob("*")):
            if path.suffix in (".h", ".cpp") and path.is_file():
                yield path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("source_dir", nargs="?", default=pathlib.Path(__file__).resolve().parent.parent,
                        type=pathlib.Path)
    parser.add_argument("--limit", type=int, default=80)
    parser.add_argument("--all", action="store_true")
    args = parser.parse_args()
    floor = args.limit // 2 if args.all else args.limit
    long_ones = []
    for path in sources(args.source_dir):
        for name, start, body in functions(path.read_text(encoding="utf-8", errors="replace")):
            if body > floor:
                long_ones.append((body, f"{path.relative_to(args.source_dir)}:{start}", name))
    long_ones.sort(key=lambda f: (-f[0], f[1]))
    for body, where, name in long_ones:
        print(f"  {where}: {name}: {body} lines")
    over = [where for body, where, _ in long_ones if body > args.limit]
    if over:
        print(f"{len(over)} functions with a body over {args.limit} lines (split them into steps named for what they do)")
        return 1
    print(f"function length: no function body over {args.limit} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
