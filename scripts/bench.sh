#!/usr/bin/env bash
# Every benchmark of BENCHMARKS.md in one run (issue "Speed"); prints the
# figures, asserts nothing. Takes about 3 minutes after scripts/setup.sh:
#   1. cargo bench --bench sweep      core sweeps, native, and run_json / packed
#   2. scripts/build-wasm.sh          the release wasm module into www/pkg
#   3. node scripts/bench-wasm.mjs    the same sweeps in wasm under Node
#   4. node scripts/bench-page.mjs    the page in headless Chromium
#   5. the shipped size of www/, raw and gzip -9
# Run it on a quiet machine: the figures are wall-clock times.
set -euo pipefail
# shellcheck source=scripts/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$PSP3_ROOT"

say "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(rustc --version), node $(node --version)"
run cargo bench --bench sweep
run scripts/build-wasm.sh
run node scripts/bench-wasm.mjs
[ -d tests/page/node_modules/playwright-core ] || die "playwright-core missing; run scripts/setup.sh"
run node scripts/bench-page.mjs

say "shipped size of www/ (every file but the TypeScript declarations), bytes raw and gzip -9"
total_raw=0
total_gz=0
while IFS= read -r f; do
    raw=$(wc -c <"$f")
    gz=$(gzip -9c "$f" | wc -c)
    printf '  %-24s %9d %9d\n' "$f" "$raw" "$gz"
    total_raw=$((total_raw + raw))
    total_gz=$((total_gz + gz))
done < <(find www -type f ! -name '*.d.ts' | sort)
printf '  %-24s %9d %9d\n' "total" "$total_raw" "$total_gz"
