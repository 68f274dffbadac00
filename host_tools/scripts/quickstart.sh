#!/usr/bin/env bash
# The two README commands. On a fresh Debian 12 machine, as root, each installs whatever Debian packages are
# missing, configures and builds; nothing is interactive.
#
#   bash host_tools/scripts/quickstart.sh demo   build the pavise CLI (native preset) and run a short `pavise simulate`:
#                                                 50 throws of the paper's protocol on the default table, verified,
#                                                 with the baselines (arguments, if any, replace the defaults)
#   bash host_tools/scripts/quickstart.sh test   build and ctest the native, aarch64 (qemu-user), cortex-m7 (image
#                                                 checks, and the image run under qemu-system-arm) and asan presets,
#                                                 then print one line "N passed, N failed" over all four runs;
#                                                 the exit status is non-zero if anything failed. The native tests
#                                                 run while the other three presets build and test (their output is
#                                                 printed when both are done), so that neither core idles on a test
#                                                 that waits (the browser test) or on one long test at a stage's end
#
# Environment: PAVISE_BUILD_ROOT (default <repo>/build) holds the build trees <root>/<preset>;
# CMAKE_BUILD_PARALLEL_LEVEL (default: number of cores) bounds the build jobs.
set -uo pipefail

# Everything the project needs from Debian, in one place (host build, tests, benchmarks, host tools, both cross
# toolchains, the emulators (qemu-user runs the aarch64 tests, qemu-system-arm the Cortex-M7 image on its mps2-an500
# machine), the Python used by the source checks and kdl_parser's CMake package, clang with its sanitizer and
# libFuzzer runtimes for the asan stage).
PAVISE_DEBIAN_PACKAGES=(
  cmake ninja-build g++ python3 clang-format clang-tidy
  libeigen3-dev
  libgtest-dev googletest libbenchmark-dev
  libfcl-dev liborocos-kdl-dev libkdl-parser-dev liburdfdom-dev libompl-dev
  nlohmann-json3-dev libcli11-dev zlib1g-dev
  g++-aarch64-linux-gnu qemu-user qemu-system-arm
  gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  clang libclang-rt-14-dev
  chromium
)
# Node.js and npm build the 3D replay page (three.js from npm). Installed from Debian only when no node is on PATH:
# a machine may already carry a newer Node.js that Debian's nodejs package would conflict with.
PAVISE_NODE_PACKAGES=(nodejs npm)

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_ROOT="${PAVISE_BUILD_ROOT:-$REPO/build}"
export CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc 2>/dev/null || echo 2)}"

log() { printf '\n==> %s\n' "$*"; }

ensure_packages() {
  local missing=() p status
  for p in "${PAVISE_DEBIAN_PACKAGES[@]}"; do
    status="$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)"
    [ "$status" = "installed" ] || missing+=("$p")
  done
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    missing+=("${PAVISE_NODE_PACKAGES[@]}")
  fi
  if [ "${#missing[@]}" -eq 0 ]; then
    log "Debian packages: all ${#PAVISE_DEBIAN_PACKAGES[@]} present, apt skipped"
    return 0
  fi
  log "Debian packages: installing ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      sudo=(sudo -n)
    else
      echo "quickstart: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2
      return 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update &&
    "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
}

# configure_and_build <preset> [cmake configure args...] [-- cmake --build args...]
configure_and_build() {
  local preset="$1"
  shift
  local dir="$BUILD_ROOT/$preset" configure_args=()
  while [ "$#" -gt 0 ] && [ "$1" != "--" ]; do
    configure_args+=("$1")
    shift
  done
  [ "$#" -gt 0 ] && shift  # the "--"
  log "[$preset] configure ($dir)"
  cmake --preset "$preset" -B "$dir" -DPython3_EXECUTABLE=/usr/bin/python3 "${configure_args[@]}" || return 1
  log "[$preset] build"
  cmake --build "$dir" "$@" || return 1
}

# Results go to a file, one line each, because stages run in background jobs (a subshell cannot add to the parent's
# variables): "count <passed> <failed>" or "summary <text>".
RESULTS=""
record() { printf '%s\n' "$*" >>"$RESULTS"; }

# run_ctest <preset> [ctest args...]: runs the preset's tests and records them.
run_ctest() {
  local preset="$1"
  shift
  local dir="$BUILD_ROOT/$preset" out
  log "[$preset] ctest"
  out="$(mktemp)"
  # --test-dir, not --preset: ctest 3.25 lets a test preset's binaryDir override --test-dir. The options match the
  # test presets in CMakePresets.json.
  ctest --test-dir "$dir" --output-on-failure -j "$CMAKE_BUILD_PARALLEL_LEVEL" "$@" 2>&1 | tee "$out"
  local line
  line="$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$out" | tail -n 1)"
  rm -f "$out"
  if [ -z "$line" ]; then
    record "summary $preset: no test summary (no tests found?) -- counted as 1 failure"
    record "count 0 1"
    return
  fi
  local failed total
  failed="$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$line")"
  total="$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\2/' <<<"$line")"
  record "summary $preset: $line"
  record "count $((total - failed)) $failed"
}

# build_stage <preset> [configure args...]: configure and build; a failure counts as one failed test, so the total
# can never look green. test_stage <preset> [ctest args...]: the tests of a built preset.
build_stage() {
  local preset="$1" t0=$SECONDS
  shift
  if configure_and_build "$preset" "$@"; then
    record "summary $preset: configure+build $((SECONDS - t0)) s"
    return 0
  fi
  record "summary $preset: configure or build FAILED -- counted as 1 failure"
  record "count 0 1"
  return 1
}
test_stage() {
  local preset="$1" t0=$SECONDS
  shift
  run_ctest "$preset" "$@"
  record "summary $preset: ctest $((SECONDS - t0)) s"
}

mode="${1:-}"
case "$mode" in
  demo)
    ensure_packages || exit 1
    configure_and_build native -- --target pavise || exit 1
    if [ "$#" -gt 1 ]; then
      log "pavise simulate ${*:2}"
      exec "$BUILD_ROOT/native/host_tools/pavise" simulate "${@:2}"
    fi
    log "pavise simulate --throws 50 --table home_opt"
    exec "$BUILD_ROOT/native/host_tools/pavise" simulate --throws 50 --table home_opt
    ;;
  test)
    start=$SECONDS
    if ! ensure_packages; then
      echo "0 passed, 1 failed"
      exit 1
    fi
    mkdir -p "$BUILD_ROOT" || exit 1
    RESULTS="$BUILD_ROOT/quickstart-results.txt"
    : >"$RESULTS"
    # three.js for the replay page's browser test, pinned by host_tools/replay/package-lock.json; mostly download
    # time, so it runs while the native preset builds.
    npm_log="$BUILD_ROOT/quickstart-npm.log"
    (cd "$REPO/host_tools/replay" && npm ci --no-audit --no-fund) >"$npm_log" 2>&1 &
    npm_pid=$!
    # Unity batches for the host tools (a one-shot build: PAVISE_UNITY_HOST_TOOLS), and the firmware's host
    # reference program, which the cortex-m7 stage then takes from this tree instead of building the host runtime
    # again.
    build_stage native -DPAVISE_UNITY_HOST_TOOLS=ON -DPAVISE_BUILD_FIRMWARE_REFERENCE=ON
    native_built=$?
    log "npm ci (host_tools/replay)"
    wait "$npm_pid" || echo "quickstart: npm ci failed; test_replay_page will fail" >&2
    cat "$npm_log"
    # The native tests in the background (their output in a file, printed below), while the other presets build and
    # test; both sides take every core (CMAKE_BUILD_PARALLEL_LEVEL), so no core idles while the other side waits.
    native_log="$BUILD_ROOT/quickstart-native-ctest.log"
    native_pid=""
    if [ "$native_built" -eq 0 ]; then
      test_stage native >"$native_log" 2>&1 &
      native_pid=$!
    fi
    # aarch64 and cortex-m7: the host programs their digests are compared with (the cross-arch digest, the
    # firmware reference and its batch) are the native tree's, not a second and third host build of the runtime.
    # Without a native tree each builds its own.
    reference_args=()
    [ "$native_built" -eq 0 ] && reference_args=(-DPAVISE_HOST_REFERENCE_DIR="$BUILD_ROOT/native")
    build_stage aarch64 "${reference_args[@]}" && test_stage aarch64
    # verbose: the image check's size and stack report is the point of this stage
    build_stage cortex-m7 "${reference_args[@]}" && test_stage cortex-m7 --verbose
    # Runtime tests under ASan + UBSan (clang) and the libFuzzer smoke run. The source checks (label lint: format,
    # clang-tidy, heap-free) read the same files in every preset, so they run once, in the native stage.
    build_stage asan && test_stage asan -LE lint
    if [ -n "$native_pid" ]; then
      wait "$native_pid"
      log "[native] ctest output (ran alongside the stages above)"
      cat "$native_log"
    fi
    log "summary ($((SECONDS - start)) s)"
    passed=0
    failed=0
    for preset in native aarch64 cortex-m7 asan; do
      grep -E "^summary $preset: " "$RESULTS" | sed 's/^summary //'
    done
    while read -r kind p f; do
      [ "$kind" = count ] || continue
      passed=$((passed + p))
      failed=$((failed + f))
    done <"$RESULTS"
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
    exit
    ;;
  *)
    echo "usage: bash host_tools/scripts/quickstart.sh demo|test" >&2
    exit 2
    ;;
esac
