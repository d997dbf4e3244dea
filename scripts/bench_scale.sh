#!/usr/bin/env bash
# Cost of one linear right-hand-side evaluation against n for generated nodal booms of fixed
# length and mass (crates/sam/benches/scale.rs): prints a line per n (cost with the engine
# sam chooses and with the dense engine, set-up times) and `slope: X` per family (log-log).
# Short criterion settings: the machine is shared.
#
# Usage: scripts/bench_scale.sh [extra criterion arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_PROFILE_RELEASE_INCREMENTAL=true
cargo bench -p sam --bench scale -- --warm-up-time 1 --measurement-time 3 "$@"
