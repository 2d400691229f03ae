#!/usr/bin/env bash
# Set up (without the browser), build the wasm, and serve www/ on
# http://localhost:8000 (PORT=... to change). Ctrl-C stops the server.
set -euo pipefail
# shellcheck source=scripts/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$PSP3_ROOT"

port="${PORT:-8000}"
"$PSP3_ROOT/scripts/setup.sh"
"$PSP3_ROOT/scripts/build-wasm.sh"
say "serving www/ at http://localhost:$port/  (Ctrl-C to stop)"
exec python3 "$PSP3_ROOT/scripts/serve.py" --dir "$PSP3_ROOT/www" --port "$port"
