#!/usr/bin/env python3
"""Fails if any hand-written C++ file of the project differs from what clang-format (.clang-format) makes of it.

Usage: check_format.py CLANG_FORMAT ROOT [DIR ...]   (DIRs relative to ROOT; default: include src tests host_tools)
Generated files (gen/) are the generator's business and are not checked; neither is host_tools/replay/node_modules.
"""
import pathlib
import subprocess
import sys

SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}
SKIP_PARTS = {"node_modules", "fixtures"}  # fixtures: deliberately bad code for the heap-free check's self-test


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    clang_format, root = sys.argv[1], pathlib.Path(sys.argv[2])
    dirs = sys.argv[3:] or ["include", "src", "tests", "host_tools"]
    files = sorted(p for d in dirs for p in (root / d).rglob("*")
                   if p.suffix in SUFFIXES and p.is_file() and not SKIP_PARTS.intersection(p.parts))
    if not files:
        print("check_format: no files found")
        return 1
    # Fast path: one clang-format process for every file (--dry-run --Werror fails if any file needs a change);
    # starting clang-format once per file costs a minute of the suite. Only when it fails, the files are compared
    # one by one with what clang-format makes of them, to name each file that differs.
    batch = subprocess.run([clang_format, "--style=file", "--dry-run", "--Werror"] + [str(f) for f in files],
                           capture_output=True)
    if batch.returncode == 0:
        print(f"check_format: {len(files)} of {len(files)} files formatted")
        return 0
    bad = []
    for f in files:
        formatted = subprocess.run([clang_format, "--style=file", str(f)], capture_output=True, check=True).stdout
        if formatted != f.read_bytes():
            bad.append(f.relative_to(root))
    for f in bad:
        print(f"check_format: {f} is not clang-formatted (run: clang-format -i {f})")
    print(f"check_format: {len(files) - len(bad)} of {len(files)} files formatted")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
