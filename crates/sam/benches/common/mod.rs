//! Code the benchmarks share: the hand-written yardstick of the paper's example.
#![allow(dead_code, reason = "each benchmark binary uses a different subset")]

pub mod hand_written;
