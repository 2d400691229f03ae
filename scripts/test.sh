#!/usr/bin/env bash
# Run every check the project has, installing what they need first:
#    1 setup        scripts/setup.sh --with-browser --with-node
#    2 fmt          cargo fmt --all -- --check
#    3 clippy       cargo clippy --all-targets -- -D warnings
#    4 clippy-wasm  cargo clippy --lib --target wasm32-unknown-unknown -- -D warnings
#    5 test         cargo test   (native: lib, bins, tests/, doc tests)
#    6 doc          RUSTDOCFLAGS=-D warnings cargo doc --no-deps --document-private-items
#    7 wasm-node    tests/wasm_*.rs (except wasm_browser*) under Node
#    8 wasm-browser tests/wasm_browser*.rs in headless Chromium (chromedriver)
#    9 build-wasm   scripts/build-wasm.sh -> www/pkg
#   10 page         node tests/page/page.test.mjs (headless Chromium, playwright-core)
# Stops at the first failure with a non-zero exit. A wasm stage whose test
# files do not exist yet is skipped with a loud banner; PSP3_STRICT=1 makes
# such a skip a failure. This is what .ci/run runs.
set -euo pipefail
# shellcheck source=scripts/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$PSP3_ROOT"

total=10
n=0
current="(none)"
passed=()
skipped=()
started=$(date +%s)

stage() {
    n=$((n + 1))
    current="$1"
    printf '\n%s━━━━ [%d/%d] %s ━━━━%s\n' "$C_CYAN" "$n" "$total" "$1" "$C_OFF"
    [ $# -gt 1 ] && printf '%s%s%s\n' "$C_DIM" "$2" "$C_OFF"
    return 0
}
ok() {
    passed+=("$current")
    printf '%s✓ %s%s\n' "$C_GREEN" "$current" "$C_OFF"
}
skip() {
    skipped+=("$current: $1")
    printf '%s' "$C_YELLOW"
    printf '┏━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━┓\n'
    printf '┃ SKIPPED: %-58s┃\n' "$current"
    printf '┃ %-67s┃\n' "$1"
    printf '┗━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━┛\n'
    printf '%s' "$C_OFF"
    if [ "${PSP3_STRICT:-0}" = 1 ]; then
        die "PSP3_STRICT=1: a skipped stage counts as a failure"
    fi
}
finished=0
on_exit() {
    local rc=$?
    if [ "$finished" -ne 1 ]; then
        [ "$rc" -eq 0 ] && rc=1
        printf '\n%s✗ test.sh FAILED at stage [%d/%d] %s (exit %d)%s\n' "$C_RED" "$n" "$total" "$current" "$rc" "$C_OFF" >&2
    fi
    exit "$rc"
}
trap on_exit EXIT

# Test targets tests/<name>.rs, by kind.
wasm_node_tests=()
wasm_browser_tests=()
for f in tests/wasm_*.rs; do
    [ -e "$f" ] || continue
    name="$(basename "$f" .rs)"
    case "$name" in
        wasm_browser*) wasm_browser_tests+=("$name") ;;
        *) wasm_node_tests+=("$name") ;;
    esac
done
test_args() { for t in "$@"; do printf -- '--test\n%s\n' "$t"; done; }

stage "setup" "scripts/setup.sh --with-browser --with-node"
scripts/setup.sh --with-browser --with-node
ok

stage "fmt" "cargo fmt --all -- --check"
run cargo fmt --all -- --check
ok

stage "clippy (native)" "cargo clippy --all-targets -- -D warnings"
run cargo clippy --all-targets -- -D warnings
ok

stage "clippy (wasm32)" "cargo clippy --lib --target wasm32-unknown-unknown -- -D warnings"
run cargo clippy --lib --target wasm32-unknown-unknown -- -D warnings
ok

stage "test (native)" "cargo test: unit, integration, binary and doc tests"
run cargo test
ok

stage "doc" "RUSTDOCFLAGS='-D warnings' cargo doc --no-deps --document-private-items (every item's links)"
RUSTDOCFLAGS="-D warnings" run cargo doc --no-deps --document-private-items
ok

export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner

stage "wasm tests (Node)" "wasm-bindgen-test under Node: ${wasm_node_tests[*]:-(none)}"
if [ "${#wasm_node_tests[@]}" -eq 0 ]; then
    skip "no tests/wasm_*.rs (other than wasm_browser*.rs) exist yet"
else
    mapfile -t args < <(test_args "${wasm_node_tests[@]}")
    WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-120}" \
        run cargo test --target wasm32-unknown-unknown "${args[@]}"
    ok
fi

stage "wasm tests (headless Chromium)" "wasm-bindgen-test via chromedriver: ${wasm_browser_tests[*]:-(none)}"
if [ "${#wasm_browser_tests[@]}" -eq 0 ]; then
    skip "no tests/wasm_browser*.rs exist yet"
else
    # The runner picks the browser from wasm_bindgen_test_configure!(run_in_browser)
    # in the test file, finds the driver through $CHROMEDRIVER, and reads extra
    # capabilities from $WASM_BINDGEN_TEST_WEBDRIVER_JSON (default: ./webdriver.json).
    # It adds headless, no-sandbox and disable-dev-shm-usage itself; we add the
    # binary, this machine's flags and a fresh profile.
    tmp="$(mktemp -d)"
    flags_json="$(printf '"%s",' "${PSP3_CHROMIUM_FLAGS[@]}" "--user-data-dir=$tmp/profile")"
    printf '{"goog:chromeOptions": {"binary": "/usr/bin/chromium", "args": [%s]}}\n' \
        "${flags_json%,}" >"$tmp/webdriver.json"
    printf '%swebdriver.json: %s%s\n' "$C_DIM" "$(cat "$tmp/webdriver.json")" "$C_OFF"
    mapfile -t args < <(test_args "${wasm_browser_tests[@]}")
    CHROMEDRIVER=/usr/bin/chromedriver \
        WASM_BINDGEN_TEST_WEBDRIVER_JSON="$tmp/webdriver.json" \
        WASM_BINDGEN_TEST_DRIVER_TIMEOUT="${WASM_BINDGEN_TEST_DRIVER_TIMEOUT:-30}" \
        WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-120}" \
        run cargo test --target wasm32-unknown-unknown "${args[@]}"
    rm -rf "$tmp"
    ok
fi

stage "build-wasm" "scripts/build-wasm.sh -> www/pkg"
scripts/build-wasm.sh
ok

stage "page test" "node tests/page/page.test.mjs (screenshot: artifacts/page.png)"
run node tests/page/page.test.mjs
ok

finished=1
printf '\n%s━━━━ all stages passed in %ds ━━━━%s\n' "$C_GREEN" "$(($(date +%s) - started))" "$C_OFF"
for s in "${passed[@]}"; do printf '  ✓ %s\n' "$s"; done
if [ "${#skipped[@]}" -gt 0 ]; then
    printf '%s' "$C_YELLOW"
    for s in "${skipped[@]}"; do printf '  ⚠ SKIPPED %s\n' "$s"; done
    printf '%s' "$C_OFF"
fi
