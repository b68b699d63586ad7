#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds twin with warnings as errors and runs every
# test, then the sanitizer job (scripts/sanitizers.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTWIN_WERROR=ON
cmake --build build -j"$(nproc)"
# a test that hangs fails after 5 minutes rather than holding the suite
ctest --test-dir build --output-on-failure --timeout 300 -j"$(nproc)"
# the same suite under ASan + UBSan, and short runs of every shipped scene
bash scripts/sanitizers.sh
