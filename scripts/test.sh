#!/usr/bin/env bash
# Installs what is needed, builds the portable Release flavour and runs every test.
# Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
scripts/build.sh default
ctest --preset default -j "$(nproc)" "$@"
