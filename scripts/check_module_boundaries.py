#!/usr/bin/env python3
"""Checks that no module reaches into another's internals (docs/ARCHITECTURE.md, "Modules").

    scripts/check_module_boundaries.py [ROOT]

A module is src/<m>/: its public headers in src/<m>/*.h, its machinery in src/<m>/internal/.
Two rules, over every .h/.cc under src/, apps/, bench/, tests/ and python/ of ROOT (default:
the repository):
  1. "<m>/internal/..." is included only from src/<m>/ and tests/<m>/ (a module's own tests
     may test its machinery);
  2. a public header src/<m>/*.h includes no "<m>/internal/..." header, so that including a
     module's public face never pulls its machinery in.
Prints one line per violation ("FILE:LINE: includes X (rule)") and exits 1 if there is any.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_0-9]+)/internal/[^"]+"')
FOLDERS = ("src", "apps", "bench", "tests", "python")


def owner(rel_path):
    """(top folder, module) of a repository-relative path: ("src", "io") for src/io/x.h."""
    parts = rel_path.split("/")
    return parts[0], (parts[1] if len(parts) > 2 else "")


def violations(root):
    """(violation lines, number of .h/.cc files read)."""
    found, read = [], 0
    for top in FOLDERS:
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".h", ".cc")):
                    continue
                read += 1
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                where_top, where_module = owner(rel)
                public_header = (where_top == "src" and name.endswith(".h")
                                 and rel.count("/") == 2)
                with open(path, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        module = m.group(1)
                        included = line.split('"')[1]
                        if where_top not in ("src", "tests") or where_module != module:
                            found.append(f"{rel}:{number}: includes {included} "
                                         f"(another module's internals)")
                        elif public_header:
                            found.append(f"{rel}:{number}: includes {included} "
                                         f"(a public header pulls in its module's internals)")
    return found, read


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    if not os.path.isdir(os.path.join(root, "src")):
        print(f"check_module_boundaries: {root}: no src/ folder", file=sys.stderr)
        return 2
    found, read = violations(root)
    for line in found:
        print(line)
    print(f"check_module_boundaries: {len(found)} violation(s) in {read} files")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
