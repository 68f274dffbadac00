#!/usr/bin/env python3
"""Fails if the runtime sources (include/ and src/) use anything that allocates on the heap or throws.

Usage: check_heap_free.py DIR [DIR...]
Comments and string literals are removed before matching, so prose may mention the banned names.
"""
import pathlib
import re
import sys

BANNED = [
    (r"\bstd::(vector|string|wstring|function|map|multimap|set|multiset|unordered_map|unordered_set|list|deque|"
     r"shared_ptr|unique_ptr|make_shared|make_unique|stringstream|ostringstream|istringstream|any)\b",
     "standard container/owner that allocates"),
    (r"#\s*include\s*<(vector|string|functional|map|set|unordered_map|unordered_set|list|deque|memory|iostream|"
     r"sstream|fstream|regex|thread|future)>", "header of an allocating facility"),
    (r"\bnew\b(?!\s*\()", "new-expression"),
    (r"\bnew\s*\(", "placement or operator new"),
    (r"\bdelete\b(?!\s*;)", "delete-expression"),
    (r"\b(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|strdup)\s*\(", "C heap function"),
    (r"\bthrow\b", "throw"),
    (r"\btry\s*\{", "try block"),
    (r"\bcatch\s*\(", "catch block"),
    (r"\bdynamic_cast\b|\btypeid\b", "RTTI"),
    (r"\bEigen::(MatrixX\w*|VectorX\w*|RowVectorX\w*|ArrayX\w*|Dynamic)\b|\bDynamic\b", "dynamic-size Eigen"),
]
# `= delete;` on special members is fine; the delete pattern above only excludes `delete;`.

def strip(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
    return text

def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    findings = []
    files = 0
    for root in argv[1:]:
        for path in sorted(pathlib.Path(root).rglob("*")):
            if path.suffix not in {".hpp", ".h", ".cpp", ".cc", ".ipp"}:
                continue
            files += 1
            for lineno, line in enumerate(strip(path.read_text()).splitlines(), 1):
                for pattern, why in BANNED:
                    if re.search(pattern, line):
                        findings.append(f"{path}:{lineno}: {why}: {line.strip()}")
    for f in findings:
        print(f)
    print(f"check_heap_free: {files} files, {len(findings)} findings")
    return 1 if findings else 0

if __name__ == "__main__":
    sys.exit(main(sys.argv))
