#!/bin/sh
# Install dependencies, build jawsim, run the default chewing simulation and make its
# 3D viewer page: out/chew/report.html (summary, model, plots) and out/chew/view.html.
set -eu
cd "$(dirname "$0")/.."
sh scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
./build/jawsim run examples/chew.yaml -o out/chew --points
./build/jawsim view out/chew
