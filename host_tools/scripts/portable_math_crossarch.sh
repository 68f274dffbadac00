#!/usr/bin/env bash
# Builds tests/crossarch/portable_math_digest.cpp with src/portable_math.cpp for x86-64 (host g++), aarch64
# (aarch64-linux-gnu-g++, static, run under qemu-aarch64) and a bare-metal Cortex-M7 image (arm-none-eabi-g++,
# fpv5-d16 hard float, newlib, run under qemu-system-arm -machine mps2-an500 over semihosting), prints each target's
# digest lines and compares the pm= digests (the libm= ones are shown for contrast: they may differ).
#   bash host_tools/scripts/portable_math_crossarch.sh [OUT_DIR]
# Exit status 0 when every target that could be built and run agrees with x86-64; 1 on a mismatch.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-${TMPDIR:-/tmp}/pavise_pm_crossarch}
mkdir -p "$out"
src=("$root/tests/crossarch/portable_math_digest.cpp" "$root/src/portable_math.cpp")
flags=(-std=c++17 -O2 -ffp-contract=off -fno-exceptions -fno-rtti -I"$root/include")

g++ "${flags[@]}" "${src[@]}" -o "$out/pm_x86_64"
"$out/pm_x86_64" > "$out/x86_64.txt"
results=(x86_64)

if command -v aarch64-linux-gnu-g++ > /dev/null && command -v qemu-aarch64 > /dev/null; then
  aarch64-linux-gnu-g++ "${flags[@]}" -static "${src[@]}" -o "$out/pm_aarch64"
  qemu-aarch64 "$out/pm_aarch64" > "$out/aarch64.txt"
  results+=(aarch64)
fi

if command -v arm-none-eabi-g++ > /dev/null && command -v qemu-system-arm > /dev/null; then
  fw="$root/host_tools/firmware"
  arm-none-eabi-g++ "${flags[@]}" -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -fno-threadsafe-statics \
    -DPAVISE_PM_DIGEST_SEMIHOSTING -specs=nano.specs -nostartfiles -L"$fw" -T"$fw/qemu_an500.ld" \
    "${src[@]}" "$fw/startup.cpp" -lm -o "$out/pm_cortex_m7.elf"
  timeout 600 qemu-system-arm -machine mps2-an500 -display none -monitor none -serial null \
    -semihosting-config enable=on,target=native -kernel "$out/pm_cortex_m7.elf" > "$out/cortex_m7.txt" 2>&1
  results+=(cortex_m7)
fi

status=0
for r in "${results[@]}"; do
  echo "== $r"
  cat "$out/$r.txt"
  if [ "$r" != x86_64 ]; then
    if diff <(grep -o '^[a-z0-9]* pm=[0-9a-f]*' "$out/x86_64.txt") <(grep -o '^[a-z0-9]* pm=[0-9a-f]*' "$out/$r.txt") \
      > /dev/null; then
      echo "   pm digests equal x86-64's"
    else
      echo "   PM DIGEST MISMATCH against x86-64"
      status=1
    fi
  fi
done
exit $status
