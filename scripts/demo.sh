#!/usr/bin/env bash
# make demo: core-only demo until the LCM service lands.
set -euo pipefail
BUILD_DIR="${1:-build}"
exec "$BUILD_DIR/bin/raymcl-demo"
