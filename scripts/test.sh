#!/usr/bin/env bash
# Quick start, command 2: the whole test suite.
# Installs what is missing, checks formatting, builds with warnings as errors and runs every
# test through ctest; then builds again with AddressSanitizer + UndefinedBehaviorSanitizer and
# runs the unit tests under them. Tests that need ../shared/data say SKIPPED when it is absent.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
jobs="$(nproc)"

echo "== formatting (.clang-format)"
mapfile -t sources < <(cd "$root" && git ls-files '*.cpp' '*.hpp' 2>/dev/null || find . -name '*.[ch]pp' -not -path './build*')
(cd "$root" && clang-format --dry-run -Werror "${sources[@]}")

echo "== build and test (Release, -Werror)"
VIGIL_BUILD_DIR="$root/build" "$root/scripts/build.sh"
ctest --test-dir "$root/build" --output-on-failure --parallel "$jobs"

if [ "${VIGIL_SKIP_SANITIZERS:-0}" != 1 ]; then
  echo "== build and unit tests under ASan + UBSan"
  VIGIL_BUILD_DIR="$root/build-sanitize" VIGIL_BUILD_TYPE=RelWithDebInfo \
    "$root/scripts/build.sh" -DVIGIL_SANITIZE=ON -DVIGIL_BUILD_BENCH=OFF
  # GDAL/PROJ keep caches for the process lifetime; leaks are not what this run looks for.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$root/build-sanitize" --output-on-failure --parallel "$jobs"
fi
