#!/usr/bin/env bash
# run_fuzzer.sh FUZZER SEED_DIR CORPUS_DIR SECONDS: runs one libFuzzer binary for a bounded time, seeded
# with the example plans; fails on any crash, sanitizer report, leak or input slower than 5 s (a hang).
set -euo pipefail
fuzzer=$1 seeds=$2 corpus=$3 seconds=$4
shift 4  # further arguments: more seed folders (tests/fuzz/regressions: inputs that once crashed)
mkdir -p "$corpus"
artifacts="$corpus/../artifacts-$(basename "$fuzzer")"
mkdir -p "$artifacts"
exec "$fuzzer" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "$corpus" "$seeds" "$@"
