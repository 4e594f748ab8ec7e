#!/usr/bin/env python3
"""List the functions of camx's sources longer than a limit, longest first.

usage: long_functions.py [LIMIT=80] [DIRS...]
A function is counted from its signature's first line to its closing brace (clang-format's
layout: definitions and their closing braces start at the namespace's column, methods inside
a class body one indent in; lambdas count within their function).
"""
import re
import sys
from pathlib import Path

START = re.compile(r"^( {0,2})[A-Za-z_~][^;{}()]*\b[\w:~<>,\s*&]*\([^;]*$")


def blank_raw_strings(text):
    """raw string literals (shaders) emptied, their lines kept"""
    return re.sub(r'R"\((.*?)\)"', lambda m: 'R""' + "\n" * m.group(1).count("\n"), text,
                  flags=re.S)


def functions(path):
    lines = blank_raw_strings(path.read_text()).split("\n")
    i = 0
    while i < len(lines):
        m = START.match(lines[i])
        if not m or lines[i].lstrip().startswith(("if ", "for ", "while ", "switch ", "return ",
                                                  "namespace", "class ", "struct ", "#")):
            i += 1
            continue
        indent = m.group(1)
        # the signature ends at the first line ending with '{'
        j = i
        while j < len(lines) and j < i + 12 and not lines[j].rstrip().endswith("{"):
            if lines[j].rstrip().endswith(";"):
                break
            j += 1
        if j >= len(lines) or not lines[j].rstrip().endswith("{"):
            i += 1
            continue
        if lines[j].rstrip().endswith("{}"):
            i = j + 1
            continue
        end = j + 1
        while end < len(lines) and lines[end] != indent + "}" and not lines[end].startswith(indent + "};"):
            end += 1
        name = re.sub(r"\s+", " ", " ".join(l.strip() for l in lines[i:j + 1]))[:90]
        yield end - i + 1, i + 1, name
        i = end + 1


def main():
    limit = int(sys.argv[1]) if len(sys.argv) > 1 else 80
    dirs = sys.argv[2:] or ["core", "envs", "render", "cli", "python"]
    root = Path(__file__).resolve().parents[2]
    found = []
    for d in dirs:
        for p in sorted((root / d).rglob("*.cc")):
            for n, line, name in functions(p):
                if n > limit:
                    found.append((n, f"{p.relative_to(root)}:{line}", name))
    for n, where, name in sorted(found, reverse=True):
        print(f"{n:4d}  {where}  {name}")
    print(f"{len(found)} functions over {limit} lines")


if __name__ == "__main__":
    main()
