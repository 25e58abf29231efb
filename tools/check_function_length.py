#!/usr/bin/env python3
"""Lists the C++ functions longer than a limit (the house rule: 120 lines in framework/, modules/
and skinning/). A function is a brace block opened at namespace or class scope after a parameter
list; lambdas and local classes count toward the function that holds them. Comments, strings and
preprocessor lines are blanked first, so braces inside them do not count.

    tools/check_function_length.py [--limit N] DIR...    exits 1 when any function is longer
"""
import argparse
import os
import re
import sys

HEAD_OF_FUNCTION = re.compile(
    r"(\)|\bconst|\boverride|\bnoexcept|\bfinal|\bmutable|->\s*[\w:<>,\s*&]+|\})\s*$")
NOT_A_FUNCTION = re.compile(r"^(namespace|class|struct|enum|union)\b")
BASE_CLAUSE = re.compile(r"\b(struct|class)\s+\w+\s*(final)?\s*:")


def blank_out(src):
    """The source with comments, string and character literals and preprocessor lines replaced by
    nothing but their newlines, so that line numbers stay right."""
    out, i, n = [], 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith("//", i):
            j = src.find("\n", i)
            i = n if j < 0 else j
            continue
        if src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * src.count("\n", i, j))
            i = j
            continue
        raw = re.match(r'R"([^(\s]*)\(', src[i:i + 20]) if c == "R" and (
            i == 0 or not (src[i - 1].isalnum() or src[i - 1] == "_")) else None
        if raw:
            end = ")" + raw.group(1) + '"'
            j = src.find(end, i + len(raw.group(0)))
            j = n if j < 0 else j + len(end)
            out.append('""' + "\n" * src.count("\n", i, j))
            i = j
            continue
        if c in "\"'" and not (c == "'" and i > 0 and src[i - 1].isalnum()):  # 1'000 digit marks
            j = i + 1
            while j < n and src[j] != c and src[j] != "\n":
                j += 2 if src[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
            continue
        if c == "#" and (i == 0 or src[i - 1] == "\n"):
            j = i
            while True:
                k = src.find("\n", j)
                k = n if k < 0 else k
                if k < n and src[k - 1] == "\\":
                    j = k + 1
                    continue
                break
            out.append("\n" * src.count("\n", i, k))
            i = k
            continue
        out.append(c)
        i += 1
    return "".join(out)


def functions(path):
    """(lines, first line, name) of every function defined in the file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = blank_out(f.read())
    stack, found, line, start_of_statement = [], [], 1, 0
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c == "{":
            head = " ".join(text[start_of_statement:i].split())
            inside_function = any(kind == "function" for kind, _, _ in stack)
            kind = "block"
            if (not inside_function and "(" in head and not NOT_A_FUNCTION.match(head)
                    and not head.endswith("=") and not BASE_CLAUSE.search(head)
                    and HEAD_OF_FUNCTION.search(head)):
                kind = "function"
            stack.append((kind, line, re.sub(r"\s*\(.*", "", head)[-70:]))
            start_of_statement = i + 1
        elif c == "}":
            if stack:
                kind, first, name = stack.pop()
                if kind == "function":
                    found.append((line - first + 1, first, name))
            start_of_statement = i + 1
        elif c == ";":
            start_of_statement = i + 1
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--limit", type=int, default=120)
    parser.add_argument("dirs", nargs="+")
    args = parser.parse_args()
    too_long = []
    for root in args.dirs:
        if not os.path.isdir(root):
            sys.exit(f"check_function_length: {root}: not a folder")
        for folder, _, files in sorted(os.walk(root)):
            for name in sorted(files):
                if name.endswith((".cpp", ".h", ".hpp", ".cc")):
                    path = os.path.join(folder, name)
                    too_long += [(path, first, lines, fn) for lines, first, fn in functions(path)
                                 if lines > args.limit]
    for path, first, lines, name in too_long:
        print(f"{path}:{first}: {name} is {lines} lines long (the limit is {args.limit})")
    print(f"check_function_length: {len(too_long)} functions over {args.limit} lines in "
          f"{', '.join(args.dirs)}")
    return 1 if too_long else 0


if __name__ == "__main__":
    sys.exit(main())
