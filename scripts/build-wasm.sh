#!/usr/bin/env bash
# Build the WebAssembly module and its JS glue into www/pkg (git-ignored):
#   cargo build --lib --target wasm32-unknown-unknown --profile wasm-release
#   wasm-bindgen --target web --remove-name-section --remove-producers-section --out-dir www/pkg --out-name psp3 <the .wasm>
# The profile (Cargo.toml) keeps the module small without slowing the
# numerics (BENCHMARKS.md, "Shipped size").
# Run scripts/setup.sh first if the target or wasm-bindgen is missing.
set -euo pipefail
# shellcheck source=scripts/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$PSP3_ROOT"

target_dir="${CARGO_TARGET_DIR:-$PSP3_ROOT/target}"
wasm="$target_dir/wasm32-unknown-unknown/wasm-release/psp3.wasm"

say "building the wasm library (profile wasm-release)"
run cargo build --lib --target wasm32-unknown-unknown --profile wasm-release

command -v wasm-bindgen >/dev/null 2>&1 || die "wasm-bindgen not found; run scripts/setup.sh"
want="$(wasm_bindgen_pin)"
have="$(wasm-bindgen --version | awk '{print $2}')"
[ "$have" = "$want" ] || die "wasm-bindgen is $have but Cargo.toml pins $want; run scripts/setup.sh"

say "generating JS bindings into www/pkg"
run wasm-bindgen --target web --remove-name-section --remove-producers-section --out-dir www/pkg --out-name psp3 "$wasm"
say "www/pkg: $(find www/pkg -maxdepth 1 -type f -printf '%f ')"
