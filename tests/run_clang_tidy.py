#!/ usr / bin / env python3
"""Runs clang-tidy (.clang-tidy) on the runtime's sources, each file once, several files at a time.

Usage: run_clang_tidy.py CLANG_TIDY BUILD_DIR JOBS FILE...

BUILD_DIR/compile_commands.json holds every source of the runtime twice (the release runtime and the checked one the
tests link, which only adds Eigen's allocation trap through a forced include), and clang-tidy analyses a file once per
entry it finds. The analysis reads only the runtime's own code, which is the same in both builds, so this keeps the
release runtime's entry (the product) for each FILE in BUILD_DIR/clang_tidy/compile_commands.json and runs clang-tidy
against that, JOBS files in parallel. Fails if clang-tidy reports anything (.clang-tidy: WarningsAsErrors '*'), fails
on any file, or if a FILE has no compile command.
"""
import concurrent.futures
import json
import pathlib
import subprocess
import sys

RELEASE_RUNTIME_OBJECTS = "/pavise_runtime.dir/"  # src/CMakeLists.txt: pavise_runtime (OUTPUT_NAME pavise)


def main() -> int:
    if len(sys.argv) < 5:
        print(__doc__)
        return 2
    clang_tidy, build = sys.argv[1], pathlib.Path(sys.argv[2])
    jobs = max(1, int(sys.argv[3]))
    files = [str(pathlib.Path(f).resolve()) for f in sys.argv[4:]]
    database = json.loads((build / "compile_commands.json").read_text())
    chosen = {}
    for entry in database:
        name = str((pathlib.Path(entry["directory"]) / entry["file"]).resolve())
        if name not in files:
            continue
        command = entry.get("command", " ".join(entry.get("arguments", [])))
        release = RELEASE_RUNTIME_OBJECTS in entry.get("output", command)
        if name not in chosen or (release and not chosen[name][0]):
            chosen[name] = (release, entry)
    missing = [f for f in files if f not in chosen]
    for f in missing:
        print(f"run_clang_tidy: no compile command for {f} in {build / 'compile_commands.json'}")
    if missing:
        return 1
    out_dir = build / "clang_tidy"
    out_dir.mkdir(exist_ok=True)
    (out_dir / "compile_commands.json").write_text(json.dumps([chosen[f][1] for f in files], indent=1))

    def tidy(f):
        return subprocess.run([clang_tidy, "--quiet", "-p", str(out_dir), f], capture_output=True, text=True)

    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for f, r in zip(files, pool.map(tidy, files)):  # results in file order: the log reads the same every run
            sys.stdout.write(r.stdout)
            sys.stderr.write(r.stderr)
            if r.returncode != 0:
                failed += 1
                print(f"run_clang_tidy: {f}: clang-tidy exited with {r.returncode}")
    print(f"run_clang_tidy: {len(files) - failed} of {len(files)} files clean ({jobs} in parallel)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
