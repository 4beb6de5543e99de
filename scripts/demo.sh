#!/usr/bin/env bash
# Main job. Until the live demo lands: build and print the design report of the Table 1 gearbox.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rattle-calib
./build/release/tools/rattle-calib/rattle-calib examples/table1.ini
