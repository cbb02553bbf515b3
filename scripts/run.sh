#!/usr/bin/env bash
# One command for a newcomer: install what is needed, build Release, run the main job.
# Extra arguments go to the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
scripts/build.sh default
exec build/default/app/vssga tune "$@"
