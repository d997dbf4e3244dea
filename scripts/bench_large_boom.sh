#!/usr/bin/env bash
# The whole run of the 1000-coordinate boom (examples/large_boom.toml) as `sam run` does it,
# with the method "auto" chooses (crates/sam-cli/benches/large_boom.rs): prints the method
# and why, then wall time against the 60 s goal, steps, RHS evaluations, Jacobian
# evaluations, LU factorizations and the child's peak memory.
#
# Usage: scripts/bench_large_boom.sh [--file PATH | --elements N [--t-end S] | --test]
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_PROFILE_RELEASE_INCREMENTAL=true
cargo bench -p sam-cli --bench large_boom -- "$@"
