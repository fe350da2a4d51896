#!/bin/sh
# Install dependencies, build jawsim, and run the whole test suite: the
# Release build, then the same tests in an ASan/UBSan build (optimised, -O2 -g:
# about 5x faster than -O0 with the same checks).
set -eu
cd "$(dirname "$0")/.."
sh scripts/deps.sh test
jobs="$(nproc)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure -j"$jobs")
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DJAW_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$jobs"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j"$jobs")
# The loaders' libFuzzer targets, a bounded run of each (scripts/fuzz.sh; skipped with a
# message where clang or its fuzzer runtime is missing).
sh scripts/fuzz.sh 10
