#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds twin with warnings as errors and runs every
# test, then the sanitizer job (scripts/sanitizers.sh); ends with the time of each step.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/steps.sh
step "install-deps" bash scripts/install-deps.sh
step "release: configure" cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTWIN_WERROR=ON
step "release: build" cmake --build build -j"$(nproc)"
# a test that hangs fails after 5 minutes rather than holding the suite
step "release: tests" ctest --test-dir build --output-on-failure --timeout 300 -j"$(nproc)"
# the same suite under ASan + UBSan, and short runs of every shipped scene
step "sanitizers" bash scripts/sanitizers.sh
steps_table
