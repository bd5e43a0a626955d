#!/usr/bin/env bash
# Instruction counts (valgrind callgrind, whole process, release build, embedded defaults) of the
# commands the performance targets are set on, as a Markdown table.
#
#   scripts/instructions.sh            # builds target/release/tracksim first
#   TRACKSIM=path/to/tracksim scripts/instructions.sh   # measures that binary instead
#
# Needs valgrind (3.19 or later) and python3 (to read the lap's JSON). Takes a few minutes:
# callgrind runs a program about 50 times slower than it runs natively.
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ -z "${TRACKSIM:-}" ]]; then
    cargo build --release --quiet --bin tracksim
    TRACKSIM="${CARGO_TARGET_DIR:-target}/release/tracksim"
fi
TRACKSIM="$(realpath "$TRACKSIM")"
command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# ir NAME ARGS...: runs tracksim ARGS under callgrind in $work; prints the total instruction count.
ir() {
    local name=$1
    shift
    (cd "$work" && valgrind --tool=callgrind --callgrind-out-file="$work/$name.cg" \
        "$TRACKSIM" "$@" >"$work/$name.out" 2>"$work/$name.err")
    awk '/^(summary|totals):/ {print $2; exit}' "$work/$name.cg"
}

fmt() { python3 -c "import sys; n=float(sys.argv[1]); print(f'{n/1e9:.2f} G' if n >= 1e9 else f'{n/1e6:.1f} M')" "$1"; }

lap=$(ir lap lap --speed-kph 30 --json)
# Per 2 ms of simulated time (the step the lap target was set at; laps now take 5 ms steps).
steps=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(round(d['sim_time_s']/2e-3))" "$work/lap.out")
quasi=$(ir quasi quasi --json)
compare=$(ir compare compare --json)
plain=$(ir plain compare)
bare=$(ir bare)
startup=$(ir startup transmission --json)
ens_n=16
ensemble=$(ir ensemble ensemble --samples "$ens_n" --json)

echo "tracksim: $TRACKSIM ($(cd "$(dirname "$0")/.." && git describe --always --dirty 2>/dev/null || echo unknown))"
echo
echo "| command | instructions (Ir) | target |"
echo "|---|---|---|"
echo "| \`tracksim lap --speed-kph 30 --json\` ($steps x 2 ms simulated) | $(fmt "$lap") ($((lap / steps)) per 2 ms simulated) | <= 200 M, <= 1,200 per 2 ms |"
echo "| \`tracksim quasi --json\` (8 targets) | $(fmt "$quasi") | <= 150 M |"
echo "| \`tracksim compare --json\` (8 laps + quasi) | $(fmt "$compare") | <= 1.8 G |"
echo "| bare \`tracksim\` (munson.rrd) / \`tracksim compare\` | $(fmt "$bare") / $(fmt "$plain") = $(python3 -c "print(f'{$bare/$plain:.2f}')")x | <= 1.3x |"
echo "| \`tracksim transmission --json\` (startup) | $(fmt "$startup") | <= 10 M |"
echo "| \`tracksim ensemble --samples $ens_n --json\` (quasi method, 8 targets), per sample | $(fmt "$((ensemble / ens_n))") | 1000 samples in <= 60 s on 2 cores |"
