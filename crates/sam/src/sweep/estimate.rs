//! The work of a sweep shard, estimated before any case runs ([`crate::work::SweepEstimate`]):
//! its cases, the rows of each (t_end and dt are the sweep's, the same for every case),
//! and the stability-forced steps of the stiffest of a few cases sampled evenly over the
//! shard (its first and last, the corners of a grid, among them).

use super::metrics::case_system;
use super::{ModelChoice, Shard, SweepPlan};
use crate::work::{Estimate, SweepEstimate};

/// Cases sampled for the steps of a sweep's estimate.
pub const SAMPLED_CASES: usize = 16;

impl SweepPlan {
    /// The work estimate of `shard` of this sweep. A sampled case that does not build (a
    /// value its checks refuse) is left out: it fails as its own row when it runs.
    pub fn estimate(&self, shard: Shard) -> SweepEstimate {
        let range = shard.range(self.len());
        let cases = range.len();
        let picks = SAMPLED_CASES.min(cases);
        let mut e = SweepEstimate {
            cases: cases as u64,
            models: if self.model == ModelChoice::Both {
                2
            } else {
                1
            },
            rows_per_case: 0,
            table_bytes_per_case: 0.0,
            min_steps_per_case: 0.0,
            stiffest: None,
            sampled: 0,
        };
        for k in 0..picks {
            // Evenly spaced, the first and the last of the shard included.
            let offset = match picks {
                1 => 0,
                p => k * (cases - 1) / (p - 1),
            };
            let index = range.start + offset;
            let Ok(system) = case_system(self, &self.case(index).values) else {
                continue;
            };
            let settings = system.integration();
            let one = Estimate::of(&system, settings);
            e.sampled += 1;
            e.rows_per_case = e.rows_per_case.max(one.rows);
            e.table_bytes_per_case = e.table_bytes_per_case.max(one.table_bytes);
            if e.stiffest.is_none() || one.min_steps > e.min_steps_per_case {
                e.min_steps_per_case = one.min_steps;
                e.stiffest = Some((index, one.steps_reason(settings)));
            }
        }
        e
    }
}
