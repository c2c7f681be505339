#!/usr/bin/env bash
# The README's first command: installs the dependencies, builds, and runs the demo on the
# bundled inputs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
exec build/release/lightplan demo "$@"
