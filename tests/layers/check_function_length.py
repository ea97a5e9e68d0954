#!/usr/bin/env python3
"""No function over 80 lines in io and cli (issue #31), unless the comment just above it says
why, naming the limit ("over 80 lines: …"). Counts from the first line of the signature to the
closing brace, on clang-formatted code (a definition ends at the first `}` indented as its
signature). Prints each long function and exits 1 if one has no reason; --self-test checks
that a planted long function is caught and that the tree passes."""
import pathlib
import re
import sys

LIMIT = 80
FOLDERS = ("src/io", "src/cli")
# Statements that end with `{` but open no function.
NOT_A_FUNCTION = re.compile(r"^\s*(if|for|while|switch|else|do|catch|try|namespace|struct|class|enum|union|extern)\b")


def long_functions(text):
    """(first line, length, name, has a reason) of every function of `text` over LIMIT lines."""
    lines = text.split("\n")
    found = []
    i = 0
    while i < len(lines):
        if lines[i].rstrip().endswith("{") and not lines[i].lstrip().startswith(("//", "#")):
            start = i  # back to the line after the previous statement
            while start > 0 and not re.search(r"[;{}]\s*$|^\s*$|^\s*//|^\s*#", lines[start - 1]):
                start -= 1
            signature = " ".join(l.strip() for l in lines[start:i + 1])
            indent = len(lines[start]) - len(lines[start].lstrip())
            lambda_or_init = re.search(r"=\s*\[|\]\s*\(|\breturn\b|^\s*:|^[\w:<>, ]*\s*=", signature)
            if "(" in signature and not NOT_A_FUNCTION.match(signature) and not lambda_or_init:
                for end in range(i + 1, len(lines)):
                    line = lines[end]
                    if line.strip().startswith("}") and len(line) - len(line.lstrip()) == indent:
                        length = end - start + 1
                        if length > LIMIT:
                            comment = []
                            k = start - 1
                            while k >= 0 and lines[k].lstrip().startswith("//"):
                                comment.append(lines[k])
                                k -= 1
                            name = re.search(r"([~\w:]+)\s*\(", signature)
                            found.append((start + 1, length, name.group(1) if name else signature[:40],
                                          f"over {LIMIT} lines" in " ".join(comment).lower()))
                        i = end
                        break
        i += 1
    return found


def problems(files):
    """(file, line, name, length) of every long function of `files` ({path: text}) without a reason."""
    return [(path, line, name, length) for path, text in sorted(files.items())
            for line, length, name, reason in long_functions(text) if not reason]


def main() -> int:
    root = pathlib.Path(__file__).resolve().parents[2]
    files = {p.relative_to(root).as_posix(): p.read_text(encoding="utf-8")
             for folder in FOLDERS for p in sorted((root / folder).rglob("*"))
             if p.suffix in (".cpp", ".h") and p.is_file()}
    if "--self-test" in sys.argv:
        body = "".join(f"  x += {i};\n" for i in range(LIMIT))
        planted = {"src/cli/planted.cpp": f"int planted() {{\n  int x = 0;\n{body}  return x;\n}}\n"}
        excused = {"src/cli/excused.cpp": f"// Over {LIMIT} lines: a table read top to bottom.\n" +
                   planted["src/cli/planted.cpp"].replace("planted", "excused")}
        caught = bool(problems(planted)) and not problems(excused)
        clean = not problems(files)
        print(f"planted long function caught: {caught}; tree clean: {clean}")
        return 0 if caught and clean else 1
    bad = problems(files)
    for path, line, name, length in bad:
        print(f"{path}:{line}: {name} is {length} lines (at most {LIMIT}, or say why in its comment)")
    print(f"{len(files)} files, {len(bad)} functions over {LIMIT} lines without a reason")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
