# shellcheck shell=bash
# Helpers shared by scripts/*.sh: logging, the repo root, the pinned
# wasm-bindgen version and the Chromium flags this machine needs.

# Absolute path of the repository root (the directory above scripts/).
PSP3_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PSP3_ROOT

# Colours only on a terminal (CI logs stay plain); NO_COLOR turns them off.
if [ -t 1 ] && [ -z "${NO_COLOR:-}" ]; then
    C_BOLD=$'\033[1m' C_DIM=$'\033[2m' C_RED=$'\033[1;31m' C_GREEN=$'\033[1;32m'
    C_YELLOW=$'\033[1;33m' C_BLUE=$'\033[1;34m' C_CYAN=$'\033[1;36m' C_OFF=$'\033[0m'
else
    C_BOLD='' C_DIM='' C_RED='' C_GREEN='' C_YELLOW='' C_BLUE='' C_CYAN='' C_OFF=''
fi
export C_BOLD C_DIM C_RED C_GREEN C_YELLOW C_BLUE C_CYAN C_OFF

say() { printf '%s==>%s %s\n' "$C_BLUE" "$C_OFF" "$*"; }
warn() { printf '%swarning:%s %s\n' "$C_YELLOW" "$C_OFF" "$*" >&2; }
die() {
    printf '%serror:%s %s\n' "$C_RED" "$C_OFF" "$*" >&2
    exit 1
}

# Run a command after printing it.
run() {
    printf '%s$ %s%s\n' "$C_DIM" "$*" "$C_OFF"
    "$@"
}

# Run as root: directly if we are root, else through sudo.
as_root() {
    if [ "$(id -u)" -eq 0 ]; then
        run "$@"
    elif command -v sudo >/dev/null 2>&1; then
        run sudo "$@"
    else
        die "need root for: $* (not root, and sudo is not installed)"
    fi
}

# The wasm-bindgen version pinned in Cargo.toml (`wasm-bindgen = "=X"` or
# `wasm-bindgen = { version = "=X", ... }`); falls back to the version
# Cargo.lock resolved when the manifest has no exact pin.
wasm_bindgen_pin() {
    local v
    v="$(sed -nE 's/^wasm-bindgen[[:space:]]*=[[:space:]]*(\{[^}]*version[[:space:]]*=[[:space:]]*)?"=([0-9][^"]*)".*/\2/p' \
        "$PSP3_ROOT/Cargo.toml" | head -n1)"
    if [ -z "$v" ] && [ -f "$PSP3_ROOT/Cargo.lock" ]; then
        v="$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' \
            "$PSP3_ROOT/Cargo.lock")"
        [ -n "$v" ] && warn "Cargo.toml has no exact wasm-bindgen pin; using Cargo.lock's $v"
    fi
    [ -n "$v" ] || die "cannot find the wasm-bindgen version in Cargo.toml or Cargo.lock"
    printf '%s\n' "$v"
}

# Chromium flags for this machine: headless, sandbox off (we run as root in
# a container), and no background connections (the network is closed, and
# Chromium otherwise retries many of them at every start).
# shellcheck disable=SC2034 # used by scripts that source this file
PSP3_CHROMIUM_FLAGS=(
    --headless
    --no-sandbox
    --disable-gpu
    --disable-quic
    --no-first-run
    --disable-background-networking
    --disable-component-update
    --disable-sync
)
