#!/usr/bin/env bash
# The main job: installs dependencies, builds Release and starts sgplan-server on 127.0.0.1:50051.
# Extra arguments go to the server (e.g. --data-root DIR). Stop it with Ctrl-C.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${SGPLAN_JOBS:-2}" --target sgplan-server sgplan

exec build/bin/sgplan-server --listen "${SGPLAN_LISTEN:-127.0.0.1:50051}" "$@"
