#!/bin/sh
# The corpus run (DESIGN §7): every shared model and built-in shape through `ropenet batch`,
# one model at a time on all cores, and the summary (per model and medians) printed.
#   bench/corpus.sh [OUT] [batch options…]     default OUT: build/bench-corpus (resumable:
#                                              delete it to measure again)
# Mass: MASS kg for every model (default 100, as bench/hoist.sh), so the hoist verdicts compare.
set -eu
cd "$(dirname "$0")/.."
bin=./build/ropenet
[ -x "$bin" ] || { echo "build first (make build)"; exit 1; }
out=${1:-build/bench-corpus}
[ $# -gt 0 ] && shift
shapes=$("$bin" shapes | awk '{printf "shape:%s ", $1}')
# shellcheck disable=SC2086
"$bin" batch ../shared/meshes $shapes -o "$out" --jobs 1 --timeout-s 600 --mass-kg "${MASS:-100}" "$@"
cat "$out/summary.md"
