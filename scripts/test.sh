#!/usr/bin/env bash
# The whole test suite: what the README's test command runs and CI calls.
#   1. every unit, integration and doc test, in debug (dependencies at opt-level 2);
#   2. that the geometry library and CLI build alone, without the GUI feature;
#   3. the real-window test (release build, Xvfb, xdotool).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test
cargo check --no-default-features --lib --bins
bash scripts/real-window-test.sh
