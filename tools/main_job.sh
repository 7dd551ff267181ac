#!/usr/bin/env bash
# The main job: set up, build, reproduce the paper's seven cases and refit its
# coefficients to its experiments. Outputs: build/report.json, build/plots/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target aerofit
./build/tools/aerofit reproduce datasets/paper --out build/report.json --plots build/plots
