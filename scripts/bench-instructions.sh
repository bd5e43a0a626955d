#!/usr/bin/env bash
# Instruction-count benches (gungraun on callgrind): benches/instructions.rs (1,000 simulation
# steps, a Munson lap at 30 km/h, the quasi tables for 15 and 45 km/h) and
# benches/startup_instructions.rs (the whole `tracksim transmission --json` process).
#
#   scripts/bench-instructions.sh                 # all of them
#   scripts/bench-instructions.sh --bench instructions -- lap   # extra arguments go to cargo bench
#
# Installs gungraun-runner at the version of the gungraun library in Cargo.lock when the one on
# the PATH is missing or another version (the runner and the library must match exactly).
# Needs valgrind. gungraun keeps the previous run's counts under target/gungraun and prints
# the change against them.
set -euo pipefail
cd "$(dirname "$0")/.."

command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }

# The version of the gungraun package in Cargo.lock.
locked_version() {
    awk '/^name = "gungraun"$/ {found = 1; next} found && /^version = / {gsub(/"/, "", $3); print $3; exit}' Cargo.lock
}
version="$(locked_version)"
[[ -n "$version" ]] || { echo "gungraun is not in Cargo.lock" >&2; exit 1; }

installed="$(gungraun-runner --version 2>/dev/null | awk '{print $2}' || true)"
if [[ "$installed" != "$version" ]]; then
    echo "== cargo install gungraun-runner --version $version (found: ${installed:-none})" >&2
    cargo install gungraun-runner --version "$version" --locked
fi

if [[ $# -eq 0 ]]; then
    set -- --bench instructions --bench startup_instructions
fi
exec cargo bench "$@"
