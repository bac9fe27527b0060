#!/usr/bin/env python3
"""Lists the C++ functions longer than a limit, and the files longer than one.

usage: scripts/long_functions.py [--max-lines N] [--max-file-lines M] DIR|FILE...

Prints `file:line: NAME LENGTH lines` for every function definition of more
than N lines (default 120) in the .cpp/.cc/.h/.hpp files under the given
folders, longest first, and `file: LENGTH lines` for every file of more than
M lines when --max-file-lines is given. Exits 1 if anything was printed, 0
otherwise, 2 on bad usage.

A function's length runs from the first line of its declaration (its return
type or template head) to the line of its closing brace, both included.
Counted: definitions at namespace scope and member functions defined in a
class body; lambdas and local classes count towards the function that holds
them. The parse is a brace-matching heuristic over the source with comments,
string and character literals and preprocessor lines blanked out, not a
C++ parser: a `{` opens a function body when the text before it since the
last `;`, `{` or `}` of the enclosing namespace or class ends with a
parameter list (optionally followed by qualifiers, a trailing return type or
a constructor's initializer list).
"""

import argparse
import os
import re
import sys

SOURCE_SUFFIXES = (".cpp", ".cc", ".cxx", ".h", ".hpp")

# After the parameter list's `)`: cv/ref qualifiers, noexcept(...), override,
# final, `-> type`, attributes.
_AFTER_PARAMS = re.compile(
    r"\)\s*(?:(?:const|volatile|mutable|noexcept|override|final|&&|&|throw\s*\(\s*\))\s*"
    r"|noexcept\s*\([^()]*\)\s*|->\s*[\w:<>,\s*&]+?\s*)*$")
# A constructor's initializer list: `) : member(...), other{...}`.
_CTOR_INIT = re.compile(r"\)\s*(?:noexcept\s*)?:(?!:)")
_ACCESS = re.compile(r"^\s*(?:(?:public|private|protected)\s*:(?!:)\s*)+")
_NAME = re.compile(r"(operator\s*(?:\(\)|[^\s(]+)|~?[A-Za-z_]\w*(?:\s*::\s*~?[A-Za-z_]\w*)*)\s*\(")
_NOT_NAMES = {"alignas", "decltype", "__attribute__", "noexcept", "sizeof", "static_assert"}


def blank_non_code(text):
    """Returns `text` with comments, literals and preprocessor lines replaced
    by spaces; newlines are kept, so offsets and line numbers are unchanged."""
    out = list(text)
    n = len(text)
    i = 0
    line_start = True

    def blank(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = text[i]
        if c == "\n":
            line_start = True
            i += 1
            continue
        if line_start and c == "#":
            j = i
            while j < n and not (text[j] == "\n" and text[j - 1] != "\\"):
                j += 1
            blank(i, j)
            i = j
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            blank(i, j)
            i = j
            continue
        m = re.match(r'(?:u8|u|U|L)?R"([^()\\\s]{0,16})\(', text[i:i + 24])
        if m and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            end = text.find(")" + m.group(1) + '"', i + m.end())
            j = n if end < 0 else end + len(m.group(1)) + 2
            blank(i, j)
            i = j
            continue
        if c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            blank(i, min(j + 1, n))
            i = j + 1
            continue
        i += 1
    return "".join(out)


def function_name(header):
    for m in _NAME.finditer(header):
        name = re.sub(r"\s+", "", m.group(1))
        if name.split("::")[-1] not in _NOT_NAMES:
            return name
    return "?"


def is_function_header(header):
    h = header.strip()
    if not h or re.match(r"^(?:template\s*<.*>\s*)?(?:typedef\s+)?(?:class|struct|union|enum)\b", h,
                         re.S) and "(" not in h.split("{")[0].split(":")[0]:
        return False
    if re.match(r"^(?:namespace|extern)\b", h):
        return False
    return bool(_AFTER_PARAMS.search(h) or _CTOR_INIT.search(h))


def functions(path):
    """Yields (line, name, length) for every function definition in `path`."""
    with open(path, encoding="utf-8", errors="replace") as f:
        raw = f.read()
    code = blank_non_code(raw)
    line_of = []
    line = 1
    for ch in code:
        line_of.append(line)
        if ch == "\n":
            line += 1
    # Each open block: (kind, offset where its body's text starts); kinds are
    # "scope" (namespace, class, file), "function", "init" (a brace in a
    # constructor's initializer list) and "other".
    stack = [("scope", 0)]
    header_start = 0  # where the current scope's pending declaration begins
    func_start = None
    func_name = None
    for i, ch in enumerate(code):
        kind = stack[-1][0]
        if ch == "{":
            if kind == "scope":
                header = code[header_start:i]
                if _CTOR_INIT.search(header) and re.search(r"[\w>]\s*$", header):
                    stack.append(("init", header_start))
                    continue
                if is_function_header(header):
                    stripped = _ACCESS.sub("", header)
                    offset = header_start + (len(header) - len(stripped))
                    offset += len(stripped) - len(stripped.lstrip())
                    func_start = line_of[min(offset, len(code) - 1)]
                    func_name = function_name(stripped)
                    stack.append(("function", header_start))
                elif re.search(r"(?:=|\w|>|\])\s*$", header.strip()) and not re.match(
                        r"^\s*(?:template\s*<.*>\s*)?(?:(?:namespace|extern)\b|(?:class|struct|union|enum)\b)",
                        _ACCESS.sub("", header), re.S):
                    stack.append(("other", header_start))
                else:
                    stack.append(("scope", header_start))
                    header_start = i + 1
            else:
                stack.append(("other", header_start))
        elif ch == "}":
            if len(stack) == 1:
                continue
            closed, saved = stack.pop()
            if closed == "init":
                continue
            if closed == "function":
                yield func_start, func_name, line_of[i] - func_start + 1
                header_start = i + 1
            elif closed == "scope":
                header_start = i + 1
            elif stack[-1][0] == "scope" and closed == "other":
                header_start = saved  # `= {...};` continues its declaration
        elif ch == ";" and kind == "scope":
            header_start = i + 1


def source_files(targets):
    for t in targets:
        if os.path.isfile(t):
            yield t
            continue
        for root, dirs, files in os.walk(t):
            dirs.sort()
            for name in sorted(files):
                if name.endswith(SOURCE_SUFFIXES):
                    yield os.path.join(root, name)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("targets", nargs="+", metavar="DIR|FILE")
    parser.add_argument("--max-lines", type=int, default=120,
                        help="longest function allowed, in lines (default 120)")
    parser.add_argument("--max-file-lines", type=int, default=None,
                        help="longest file allowed, in lines (default: not checked)")
    args = parser.parse_args()
    for t in args.targets:
        if not os.path.exists(t):
            parser.error(f"{t}: no such file or folder")
    long_functions = []
    long_files = []
    for path in source_files(args.targets):
        for line, name, length in functions(path):
            if length > args.max_lines:
                long_functions.append((length, path, line, name))
        if args.max_file_lines is not None:
            with open(path, encoding="utf-8", errors="replace") as f:
                count = sum(1 for _ in f)
            if count > args.max_file_lines:
                long_files.append((count, path))
    for length, path, line, name in sorted(long_functions, key=lambda x: (-x[0], x[1], x[2])):
        print(f"{path}:{line}: {name} {length} lines")
    for count, path in sorted(long_files, key=lambda x: (-x[0], x[1])):
        print(f"{path}: {count} lines")
    return 1 if long_functions or long_files else 0


if __name__ == "__main__":
    sys.exit(main())
