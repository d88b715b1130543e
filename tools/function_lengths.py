#!/usr/bin/python3
"""Lists the longest C++ functions of a tree: `tools/function_lengths.py [--top N] [DIR...]`.

A function is a brace body whose enclosing scopes are only namespaces, classes and structs
(lambdas and local blocks count towards their function). Its length is the number of lines
from the first line of its signature to its closing brace. Comments, string and character
literals are blanked first, so braces inside them do not count. A heuristic, not a parser:
good enough to hold the "no function over ~60 lines" rule (issue 10) and to show the longest.
"""
import argparse
import os
import re
import sys

SCOPE_WORDS = re.compile(r"\b(namespace|class|struct|union|enum)\b")
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|do|else|try)\b")


def blank_literals(text):
    """Comments, strings and chars replaced by spaces (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", text[i:end]))
                i = end
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (j - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """(name, first line, length in lines) of every function in the file."""
    text = blank_literals(open(path, encoding="utf-8", errors="replace").read())
    stack = []  # kinds of the open braces: "scope", "function", "block"
    header_start = 0  # offset where the text before the next brace begins
    found = []
    function_start = None
    for i, c in enumerate(text):
        if c in ";}":
            if c == "}" and stack:
                kind = stack.pop()
                if kind == "function" and not any(k == "function" for k in stack):
                    name, start = function_start
                    first = text.count("\n", 0, start) + 1
                    last = text.count("\n", 0, i) + 1
                    found.append((name, first, last - first + 1))
            header_start = i + 1
        elif c == "{":
            header = text[header_start:i]
            inside_function = any(k in ("function", "block") for k in stack)
            if inside_function:
                stack.append("block")
            elif SCOPE_WORDS.search(header) and ")" not in header.split("(")[0]:
                stack.append("scope")
            elif ")" in header and not CONTROL.match(header) and "=" not in header.split("(")[0]:
                stack.append("function")
                stripped = header.strip()
                offset = header_start + (len(header) - len(header.lstrip()))
                name = re.findall(r"([~\w:<>]+)\s*\(", stripped)
                function_start = (name[0] if name else "?", offset)
            else:
                stack.append("block")  # initializer lists, arrays
            header_start = i + 1
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="*", default=["src"])
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("--over", type=int, default=0, help="list every function longer than this")
    args = parser.parse_args()
    rows = []
    for top in args.dirs:
        for root, _, files in os.walk(top):
            for f in files:
                if f.endswith((".cpp", ".hpp", ".h", ".cc")):
                    p = os.path.join(root, f)
                    rows += [(length, f"{p}:{line}", name) for name, line, length in functions(p)]
    rows.sort(key=lambda r: (-r[0], r[1]))
    shown = [r for r in rows if r[0] > args.over] if args.over else rows[: args.top]
    for length, where, name in shown:
        print(f"{length:5d}  {name}  {where}")
    return 1 if args.over and shown else 0


if __name__ == "__main__":
    sys.exit(main())
