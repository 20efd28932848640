#!/usr/bin/env bash
# The mast's architecture: builds the detector library (detect/) and its unit tests for arm64
# (aarch64, NEON) against a Debian 12 arm64 sysroot, with the native build's flags and warnings
# as errors, and runs the tests under qemu-user. The library's vector paths are written in
# OpenCV's universal intrinsics, SSE2 on the host and NEON here; this is where the NEON ones
# compile and run. Usage: scripts/check-arm64.sh [WORK_DIR] [-- CATCH2_ARGS...]
# (default WORK_DIR build-arm64; the sysroot, ~350 MB, is made once and kept there).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="$root/build-arm64"
if [ $# -gt 0 ] && [ "$1" != -- ]; then
  work="$1"
  shift
fi
[ "${1:-}" = -- ] && shift
mkdir -p "$work"
work="$(cd "$work" && pwd)"

needed=()
command -v aarch64-linux-gnu-g++ >/dev/null || needed+=(g++-aarch64-linux-gnu)
command -v qemu-aarch64-static >/dev/null || needed+=(qemu-user-static)
command -v mmdebstrap >/dev/null || needed+=(mmdebstrap)
if [ ${#needed[@]} -gt 0 ]; then
  echo "== installing ${needed[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${needed[@]}" >/dev/null
fi

sysroot="$work/sysroot"
if [ ! -f "$sysroot/.vigil-complete" ]; then
  echo "== arm64 sysroot (Debian 12: libc, libstdc++, OpenCV core and imgproc, Catch2)"
  rm -rf "$sysroot"
  # extract: the packages unpacked, their scripts not run; enough to compile and link against.
  mmdebstrap --quiet --architectures=arm64 --variant=extract \
    --include=libc6-dev,libstdc++-12-dev,libopencv-core-dev,libopencv-imgproc-dev,catch2 \
    bookworm "$sysroot"
  touch "$sysroot/.vigil-complete"
fi

lib="$sysroot/usr/lib/aarch64-linux-gnu"
cxx=(aarch64-linux-gnu-g++ "--sysroot=$sysroot")
flags=(-std=c++20 -O3 -DNDEBUG -Wall -Wextra -Wpedantic -Werror
  -isystem "$sysroot/usr/include/opencv4" -isystem "$sysroot/usr/include/aarch64-linux-gnu/opencv4"
  -I "$root/detect/include")
echo "== compiling detect/ and tests/detect/ for arm64 ($(nproc) jobs)"
objects="$work/obj"
mkdir -p "$objects"
running=0
compile() {  # source, extra flags...: in the background, one compiler per core
  local source="$1"
  shift
  "${cxx[@]}" "${flags[@]}" "$@" -c "$source" -o "$objects/$(echo "${source#"$root"/}" | tr / _).o" &
  running=$((running + 1))
  if [ "$running" -ge "$(nproc)" ]; then
    wait -n # a failed compile stops the script here (set -e)
    running=$((running - 1))
  fi
}
for source in "$root"/detect/src/*.cpp; do
  compile "$source" -fno-trapping-math # as detect/CMakeLists.txt builds the library
done
for source in "$root"/tests/detect/*.cpp "$root"/tests/support/catch_main.cpp \
  "$root"/tests/support/test_support.cpp; do
  compile "$source" -I "$root/tests/support" -I "$root/detect/src" \
    '-DVIGIL_SHARED_DATA_DIR=""' '-DVIGIL_BINARY=""'
done
while [ "$running" -gt 0 ]; do
  wait -n
  running=$((running - 1))
done
"${cxx[@]}" -o "$work/test_detect" "$objects"/*.o -L"$lib" \
  -Wl,-rpath-link,"$lib" -Wl,-rpath-link,"$sysroot/lib/aarch64-linux-gnu" \
  -Wl,-rpath-link,"$lib/lapack" -Wl,-rpath-link,"$lib/blas" -lopencv_imgproc -lopencv_core

# OpenCV's BLAS and LAPACK sit behind Debian's alternatives, which an extracted sysroot lacks.
on_arm64() {
  qemu-aarch64-static -L "$sysroot" \
    -E LD_LIBRARY_PATH=/usr/lib/aarch64-linux-gnu/lapack:/usr/lib/aarch64-linux-gnu/blas \
    "$work/test_detect" "$@"
}
if [ $# -gt 0 ]; then
  echo "== test_detect on arm64 (qemu-aarch64): $*"
  on_arm64 "$@"
  exit
fi
# qemu runs one thread: the test cases are dealt round-robin into one shard per core, each run
# from a list of its names (Catch2's --input-file, whose lines are test specs: the characters
# special there are escaped).
shards="$(nproc)"
echo "== test_detect on arm64 (qemu-aarch64, $shards shards)"
# (Catch2 2's listing exits with the number of test cases listed.)
{ on_arm64 --list-test-names-only || true; } | { grep -v '^$' || true; } |
  sed 's/[][\\,*"]/\\&/g' >"$work/test_names"
if [ ! -s "$work/test_names" ]; then
  echo "test_detect on arm64 listed no test case" >&2
  exit 1
fi
listed="$(wc -l <"$work/test_names")"
[ "$shards" -le "$listed" ] || shards="$listed"
rm -f "$work"/test_names.* "$work"/test_log.*  # an earlier run's shards, which may be more
pids=()
for ((shard = 0; shard < shards; ++shard)); do
  awk -v n="$shards" -v k="$shard" '(NR - 1) % n == k' "$work/test_names" >"$work/test_names.$shard"
  on_arm64 --input-file "$work/test_names.$shard" >"$work/test_log.$shard" 2>&1 &
  pids+=($!)
done
failed=0 ran=0
for ((shard = 0; shard < shards; ++shard)); do
  wait "${pids[$shard]}" || failed=1
  summary="$(grep -E '^(All tests passed|test cases:)' "$work/test_log.$shard" || true)"
  echo "-- shard $shard: $summary"
  # "All tests passed (A assertions in N test cases)" or "test cases: N | ..."
  ran=$((ran + $(echo "$summary" | grep -oE '[0-9]+ test case|test cases: +[0-9]+' |
    grep -oE '[0-9]+' || echo 0)))
done
if [ "$failed" -ne 0 ] || [ "$ran" -ne "$listed" ]; then
  cat "$work"/test_log.*
  echo "test_detect on arm64: $ran of $listed test cases ran, failed: $failed" >&2
  exit 1
fi
echo "test_detect on arm64: all $listed test cases passed"
