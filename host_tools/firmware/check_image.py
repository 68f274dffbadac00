#!/usr/bin/env python3
"""Check a linked bare-metal image (and optionally the runtime archive) for heap and exception machinery, and
print a size report and the deepest -fstack-usage frames.

Fails (exit 1) if the image defines or references any symbol of the C/C++ heap (malloc, free, operator new/delete,
sbrk ...) or of C++ exception handling and unwinding (__cxa_throw, __gxx_personality_v0, _Unwind_*, the ARM EHABI
personality routines ...), or if the runtime archive references one, or if the largest stack frame does not fit the
stack reserve. Exit 2 means the tools themselves failed.

  check_image.py --nm arm-none-eabi-nm --size arm-none-eabi-size --image fw.elf [--library libpavise.a]
                 [--su-dir DIR ...] [--stack-reserve BYTES] [--quiet]
"""
import argparse
import os
import re
import subprocess
import sys

# Exact names and name patterns that must not appear. Mangled operator new/delete: _Znwj/_Znaj (+ nothrow, align
# overloads) and _ZdlPv/_ZdaPv (+ sized, align) on a 32-bit target; the patterns cover every overload.
FORBIDDEN_EXACT = {
    # C heap (newlib and newlib-nano, plain and reentrant variants)
    "malloc", "free", "calloc", "realloc", "reallocf", "memalign", "aligned_alloc", "posix_memalign", "valloc",
    "pvalloc", "_malloc_r", "_free_r", "_calloc_r", "_realloc_r", "_memalign_r", "_malloc_usable_size_r",
    "nano_malloc", "nano_free", "sbrk", "_sbrk", "_sbrk_r", "__malloc_lock", "__malloc_unlock",
    # C++ exceptions
    "__cxa_allocate_exception", "__cxa_free_exception", "__cxa_throw", "__cxa_rethrow", "__cxa_begin_catch",
    "__cxa_end_catch", "__cxa_call_unexpected", "__cxa_get_exception_ptr", "__cxa_current_exception_type",
    "__gxx_personality_v0", "__gxx_personality_sj0", "__cxa_end_cleanup",
    # ARM EHABI personality routines and unwinder entry points
    "__aeabi_unwind_cpp_pr0", "__aeabi_unwind_cpp_pr1", "__aeabi_unwind_cpp_pr2",
}
FORBIDDEN_PATTERNS = [
    re.compile(r"^_Zn[wa]"),          # operator new, operator new[]
    re.compile(r"^_Zd[la]"),          # operator delete, operator delete[]
    re.compile(r"^_Unwind_"),         # the unwinder (_Unwind_RaiseException, _Unwind_Resume, ...)
    re.compile(r"^__gnu_unwind_"),    # ARM unwinder internals
    re.compile(r"^__cxa_.*exception"),
    re.compile(r"^_ZSt17__throw_"),   # libstdc++ throw helpers (std::__throw_bad_alloc ...)
    re.compile(r"^_ZSt1[0-9]__throw_"),
    re.compile(r"^_ZSt2[0-9]__throw_"),
    re.compile(r"^_ZTISt9bad_alloc"),  # typeinfo of std::bad_alloc: only present with new/throw support
]


def forbidden(name):
    return name in FORBIDDEN_EXACT or any(p.search(name) for p in FORBIDDEN_PATTERNS)


def run(cmd):
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"check_image: tool failed: {' '.join(cmd)}: {e}", file=sys.stderr)
        sys.exit(2)


def symbols(nm, path):
    """(name, type, size) for every defined or undefined symbol."""
    out = run([nm, "-S", path])
    syms = []
    for line in out.splitlines():
        parts = line.split()
        if not parts or line.endswith(":"):
            continue
        if len(parts) == 2 and parts[0] == "U":           # "U name"
            syms.append((parts[1], "U", 0))
        elif len(parts) == 4:                              # "addr size type name"
            syms.append((parts[3], parts[2], int(parts[1], 16)))
        elif len(parts) == 3:                              # "addr type name"
            syms.append((parts[2], parts[1], 0))
    return syms


def stack_frames(su_dirs):
    frames = []
    for d in su_dirs:
        for root, _, files in os.walk(d):
            for f in files:
                if not f.endswith(".su"):
                    continue
                with open(os.path.join(root, f)) as fh:
                    for line in fh:
                        # "file:line:col:function<TAB>bytes<TAB>static|dynamic|bounded"
                        cols = line.rstrip("\n").split("\t")
                        if len(cols) == 3 and cols[1].isdigit():
                            frames.append((int(cols[1]), cols[2], cols[0]))
    frames.sort(reverse=True)
    return frames


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nm", required=True)
    ap.add_argument("--size", required=True)
    ap.add_argument("--image", required=True)
    ap.add_argument("--library", action="append", default=[])
    ap.add_argument("--su-dir", action="append", default=[])
    ap.add_argument("--stack-reserve", type=int, default=0)
    ap.add_argument("--flash-budget", type=int, default=0, help="fail if text + data exceed this [bytes]")
    ap.add_argument("--ram-budget", type=int, default=0,
                    help="fail if data + bss (static RAM plus the stack reserve) exceed this [bytes]")
    ap.add_argument("--top", type=int, default=15)
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()

    failures = []
    image_syms = symbols(args.nm, args.image)
    for name, kind, _ in image_syms:
        if forbidden(name):
            failures.append(f"FORBIDDEN: {name} ({'referenced' if kind == 'U' else 'defined'}) in {args.image}")
    for lib in args.library:
        for name, kind, _ in symbols(args.nm, lib):
            if forbidden(name):
                failures.append(f"FORBIDDEN: {name} ({'referenced' if kind == 'U' else 'defined'}) in {lib}")

    if args.flash_budget or args.ram_budget:
        fields = run([args.size, "-B", args.image]).splitlines()[1].split()
        text, data, bss = int(fields[0]), int(fields[1]), int(fields[2])
        if not args.quiet:
            print(f"== budgets == flash (text + data) {text + data} B of {args.flash_budget} B; "
                  f"RAM (data + bss, stack reserve included) {data + bss} B of {args.ram_budget} B")
        if args.flash_budget and text + data > args.flash_budget:
            failures.append(f"flash {text + data} B exceeds the budget {args.flash_budget} B")
        if args.ram_budget and data + bss > args.ram_budget:
            failures.append(f"RAM {data + bss} B exceeds the budget {args.ram_budget} B")

    if not args.quiet:
        print("== size (arm-none-eabi-size, Berkeley: text = code + rodata in flash, data = initialised RAM "
              "copied from flash, bss = zeroed RAM) ==")
        print(run([args.size, "-B", args.image]).rstrip())
        if args.stack_reserve:
            print(f"(bss includes the {args.stack_reserve}-byte main stack reserved by the linker script)")
        print(f"== top {args.top} symbols by size ==")
        sized = sorted(((s, k, n) for n, k, s in image_syms if s > 0), reverse=True)[: args.top]
        for s, k, n in sized:
            print(f"{s:8d}  {k}  {n}")

    if args.su_dir:
        frames = stack_frames(args.su_dir)
        if not frames:
            failures.append("no -fstack-usage (.su) files found under " + ", ".join(args.su_dir))
        elif not args.quiet:
            print("== largest stack frames (-fstack-usage of every runtime and firmware function, linked into the "
                  "image or not; one frame each, not whole call chains) ==")
            for b, kind, where in frames[:5]:
                print(f"{b:8d}  {kind:8s}  {where}")
            b, kind, where = frames[0]
            print(f"largest stack frame: {b} bytes ({kind}) {where}")
            if any(k.startswith("dynamic") and not k.endswith("bounded") for _, k, _ in frames):
                failures.append("a function has an unbounded dynamic stack frame (alloca/VLA)")
            if args.stack_reserve and b > args.stack_reserve:
                failures.append(f"largest frame {b} B exceeds the stack reserve {args.stack_reserve} B")

    for f in failures:
        print(f)
    if failures:
        print(f"check_image: FAILED ({len(failures)} problem(s))")
        return 1
    print("check_image: OK: no heap, no exception handling symbols")
    return 0


if __name__ == "__main__":
    sys.exit(main())
