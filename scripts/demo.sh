#!/bin/sh
# Install dependencies, build jawsim, and run the default chewing simulation.
set -eu
cd "$(dirname "$0")/.."
sh scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
./build/jawsim run examples/chew.yaml -o out/chew
