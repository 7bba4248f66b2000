#!/usr/bin/env bash
# Runs one cargo-fuzz target for SECONDS (default 600) in one process, its corpus growing in
# fuzz/corpus/TARGET from the committed seeds (docs/validation.md, Fuzzing).
# Usage: fuzz/run.sh TARGET [SECONDS]   (needs cargo-fuzz and a nightly toolchain)
set -euo pipefail
target=${1:?usage: fuzz/run.sh TARGET [SECONDS]}
seconds=${2:-600}
cd "$(dirname "$0")"
mkdir -p "corpus/$target"
dict=()
if [ -f "dicts/$target.dict" ]; then dict=("-dict=dicts/$target.dict"); fi
exec cargo +nightly fuzz run "$target" "corpus/$target" "seeds/$target" -- \
    -max_total_time="$seconds" -timeout=60 -rss_limit_mb=4096 -print_final_stats=1 "${dict[@]}"
