#!/usr/bin/env bash
# Install what building and testing psp3 needs, skipping whatever is there:
#   - the wasm32-unknown-unknown Rust target,
#   - wasm-bindgen-cli at exactly the version Cargo.toml pins,
#   - with --with-browser: Debian's chromium and chromium-driver,
#   - with --with-node: the page-test packages (npm ci in tests/page).
# Safe to run again; it only installs what is missing or at the wrong version.
set -euo pipefail
# shellcheck source=scripts/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

usage() {
    sed -n '2,7p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
    echo "usage: scripts/setup.sh [--with-browser] [--with-node]"
}

with_browser=0
with_node=0
for arg in "$@"; do
    case "$arg" in
        --with-browser) with_browser=1 ;;
        --with-node) with_node=1 ;;
        -h | --help)
            usage
            exit 0
            ;;
        *)
            usage >&2
            die "unknown argument: $arg"
            ;;
    esac
done

cd "$PSP3_ROOT"

# --- Rust target -----------------------------------------------------------
command -v rustup >/dev/null 2>&1 || die "rustup not found; install Rust from https://rustup.rs"
if rustup target list --installed | grep -qx 'wasm32-unknown-unknown'; then
    say "Rust target wasm32-unknown-unknown: installed"
else
    say "Rust target wasm32-unknown-unknown: adding"
    run rustup target add wasm32-unknown-unknown
fi

# --- wasm-bindgen CLI at the pinned version --------------------------------
want="$(wasm_bindgen_pin)"
have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
have_runner="$(wasm-bindgen-test-runner --version 2>/dev/null | awk '{print $2}' || true)"
if [ "$have" = "$want" ] && [ "$have_runner" = "$want" ]; then
    say "wasm-bindgen-cli $want: installed (matches Cargo.toml)"
else
    say "wasm-bindgen-cli: have '${have:-none}', Cargo.toml pins $want; installing"
    run cargo install wasm-bindgen-cli --version "$want"
    have="$(wasm-bindgen --version | awk '{print $2}')"
    [ "$have" = "$want" ] || die "wasm-bindgen on PATH is $have after installing $want (check PATH order)"
fi

# --- Chromium + ChromeDriver (Debian) --------------------------------------
if [ "$with_browser" -eq 1 ]; then
    if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; then
        say "chromium + chromedriver: installed"
    else
        say "chromium + chromedriver: installing Debian's packages"
        as_root apt-get update
        as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y chromium chromium-driver
    fi
    # `chromium --version` runs a wrapper script that may print noise on stderr.
    say "  $(/usr/bin/chromium --version 2>/dev/null | head -n1)"
    say "  $(/usr/bin/chromedriver --version 2>/dev/null | head -n1)"
fi

# --- Node packages for the page test ---------------------------------------
if [ "$with_node" -eq 1 ]; then
    command -v node >/dev/null 2>&1 || die "node not found (the page test needs Node.js >= 20)"
    command -v npm >/dev/null 2>&1 || die "npm not found"
    page="$PSP3_ROOT/tests/page"
    want_pw="$(node -p "require('$page/package-lock.json').packages['node_modules/playwright-core'].version")"
    have_pw="$(node -p "try { require('$page/node_modules/playwright-core/package.json').version } catch { '' }")"
    if [ "$have_pw" = "$want_pw" ]; then
        say "tests/page: playwright-core $want_pw installed (matches package-lock.json)"
    else
        say "tests/page: installing from package-lock.json (playwright-core $want_pw)"
        (cd "$page" && run npm ci --no-audit --no-fund)
    fi
fi

say "setup done"
