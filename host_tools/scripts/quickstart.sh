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
#                                                 the exit status is non-zero if anything failed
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

# configure_and_build <preset> [cmake --build args...]
configure_and_build() {
  local preset="$1"
  shift
  local dir="$BUILD_ROOT/$preset"
  log "[$preset] configure ($dir)"
  cmake --preset "$preset" -B "$dir" -DPython3_EXECUTABLE=/usr/bin/python3 || return 1
  log "[$preset] build"
  cmake --build "$dir" "$@" || return 1
}

TOTAL_PASSED=0
TOTAL_FAILED=0
SUMMARIES=()

# run_ctest <preset> [ctest args...]: runs the preset's tests and adds them to the totals.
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
    SUMMARIES+=("$preset: no test summary (no tests found?) -- counted as 1 failure")
    TOTAL_FAILED=$((TOTAL_FAILED + 1))
    return
  fi
  local failed total
  failed="$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$line")"
  total="$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\2/' <<<"$line")"
  SUMMARIES+=("$preset: $line")
  TOTAL_PASSED=$((TOTAL_PASSED + total - failed))
  TOTAL_FAILED=$((TOTAL_FAILED + failed))
}

# A stage whose configure or build fails counts as one failed test, so the total can never look green.
stage() {
  local preset="$1" t0=$SECONDS t1
  shift
  if configure_and_build "$preset"; then
    t1=$SECONDS
    run_ctest "$preset" "$@"
    SUMMARIES+=("$preset: configure+build $((t1 - t0)) s, ctest $((SECONDS - t1)) s")
  else
    SUMMARIES+=("$preset: configure or build FAILED -- counted as 1 failure")
    TOTAL_FAILED=$((TOTAL_FAILED + 1))
  fi
}

mode="${1:-}"
case "$mode" in
  demo)
    ensure_packages || exit 1
    configure_and_build native --target pavise || exit 1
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
    # three.js for the replay page's browser test, pinned by host_tools/replay/package-lock.json.
    log "npm ci (host_tools/replay)"
    (cd "$REPO/host_tools/replay" && npm ci --no-audit --no-fund) ||
      echo "quickstart: npm ci failed; test_replay_page will fail" >&2
    stage native
    stage aarch64
    stage cortex-m7 --verbose  # verbose: the image check's size and stack report is the point of this stage
    # Runtime tests under ASan + UBSan (clang) and the libFuzzer smoke run. The source checks (label lint: format,
    # clang-tidy, heap-free) read the same files in every preset, so they run once, in the native stage.
    stage asan -LE lint
    log "summary ($((SECONDS - start)) s)"
    printf '%s\n' "${SUMMARIES[@]}"
    echo "$TOTAL_PASSED passed, $TOTAL_FAILED failed"
    [ "$TOTAL_FAILED" -eq 0 ]
    exit
    ;;
  *)
    echo "usage: bash host_tools/scripts/quickstart.sh demo|test" >&2
    exit 2
    ;;
esac
