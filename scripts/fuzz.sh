#!/bin/sh
# Build jawsim's libFuzzer targets (tests/fuzz) with clang in build-fuzz/ and
# run each for SECONDS (default 30) from its seeds; the corpus each run grows
# stays in build-fuzz/tests/fuzz/corpus/. scripts/test.sh runs this with the
# default; a long run: sh scripts/fuzz.sh 1800. A finding stops with a
# non-zero status and leaves the input (crash-*, leak-*, timeout-*, oom-*) in
# build-fuzz/tests/fuzz/; copy it into tests/fuzz/regressions/<target>/.
# Without clang or its fuzzer runtime this prints why and exits 0.
set -eu
cd "$(dirname "$0")/.."
seconds="${1:-30}"
if ! command -v clang >/dev/null 2>&1 || ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz: skipped: no clang on this machine (apt-get install clang)"
  exit 0
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DJAW_FUZZ=ON \
  -DJAW_BUILD_TESTS=OFF -DJAW_BUILD_BENCH=OFF -DJAW_INSTALL=OFF \
  -DJAW_FUZZ_SECONDS="$seconds" >build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
if ! [ -f build-fuzz/tests/fuzz/CTestTestfile.cmake ]; then
  grep "fuzz targets skipped" build-fuzz.log || echo "fuzz: skipped"
  exit 0
fi
rm -f build-fuzz.log
cmake --build build-fuzz -j"$(nproc)" --target fuzz_model fuzz_csv fuzz_mesh
(cd build-fuzz/tests/fuzz && ctest --output-on-failure -L fuzz -j"$(nproc)")
