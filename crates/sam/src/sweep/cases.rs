//! The cases of a sweep: the full product of the grids, times `cases` draws per grid point,
//! numbered 0, 1, 2, … in a fixed order, and the shards that split that list.
//!
//! Case `i` lies at grid point `p = i / cases` (draw `i % cases`); `p` runs over the grids
//! with the first-written variable slowest. Its draws come from a ChaCha12 generator seeded
//! with `seed` on stream `i`, sampled in the order of the variables, so a case's values depend
//! on (seed, i) alone: not on threads, shards or which cases ran before.

use super::SweepPlan;
use crate::overrides::Target;
use rand::SeedableRng;
use rand_chacha::ChaCha12Rng;
use rand_distr::{Distribution, Normal, Uniform};
use std::ops::Range;

/// Most cases a sweep may have, even with `--force` (each finished case's row is held
/// until the table is sorted, and a range's values are held): checked on the sizes of
/// the grids and the number of draws before anything is allocated.
pub const MAX_CASES: usize = 10_000_000;

/// A distribution to draw a variable from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    /// Normal with mean and standard deviation (SI units of the variable).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation, ≥ 0.
        sd: f64,
    },
    /// Uniform on [lo, hi).
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end, > lo.
        hi: f64,
    },
}

/// How a variable varies.
#[derive(Debug, Clone, PartialEq)]
pub enum VarKind {
    /// Each of these values in turn (a grid axis).
    Grid(Vec<f64>),
    /// Drawn afresh for every case.
    Draw(Dist),
}

/// One varied quantity of the system file.
#[derive(Debug, Clone, PartialEq)]
pub struct Var {
    /// Its name in the sweep file (a parameter, `omega1..3`, a coordinate or `NAME_dot`).
    pub name: String,
    /// What it sets in the system file.
    pub target: Target,
    /// Grid values or distribution.
    pub kind: VarKind,
}

/// One case: its number and the value of every variable, in the order of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Case index, 0-based.
    pub index: usize,
    /// Values of [`SweepPlan::vars`], SI units.
    pub values: Vec<f64>,
}

impl SweepPlan {
    /// The grid variables' value counts, in order (empty for pure Monte Carlo).
    pub fn grid_shape(&self) -> Vec<usize> {
        self.vars
            .iter()
            .filter_map(|v| match &v.kind {
                VarKind::Grid(values) => Some(values.len()),
                VarKind::Draw(_) => None,
            })
            .collect()
    }

    /// Number of grid points (1 for pure Monte Carlo).
    pub fn grid_points(&self) -> usize {
        self.grid_shape().iter().product()
    }

    /// Whether any variable is drawn.
    pub fn has_draws(&self) -> bool {
        self.vars.iter().any(|v| matches!(v.kind, VarKind::Draw(_)))
    }

    /// Number of cases.
    pub fn len(&self) -> usize {
        self.grid_points() * self.cases_per_point
    }

    /// Whether the sweep has no cases (never, once checked).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Case `index` (< [`SweepPlan::len`]).
    pub fn case(&self, index: usize) -> Case {
        let mut point = index / self.cases_per_point;
        let shape = self.grid_shape();
        // Row-major: the last grid variable fastest.
        let mut grid_index = vec![0; shape.len()];
        for (k, n) in shape.iter().enumerate().rev() {
            grid_index[k] = point % n;
            point /= n;
        }
        let mut rng = self.seed.map(|seed| {
            let mut rng = ChaCha12Rng::seed_from_u64(seed);
            rng.set_stream(index as u64);
            rng
        });
        let mut axis = 0;
        let values = self
            .vars
            .iter()
            .map(|v| match &v.kind {
                VarKind::Grid(values) => {
                    let x = values[grid_index[axis]];
                    axis += 1;
                    x
                }
                VarKind::Draw(dist) => rng.as_mut().map_or(f64::NAN, |r| draw(dist, r)),
            })
            .collect();
        Case { index, values }
    }

    /// Every case, in order.
    pub fn cases(&self) -> impl Iterator<Item = Case> + '_ {
        (0..self.len()).map(|i| self.case(i))
    }
}

fn draw(dist: &Dist, rng: &mut ChaCha12Rng) -> f64 {
    match *dist {
        Dist::Normal { mean, sd } => match Normal::new(mean, sd) {
            Ok(d) => d.sample(rng),
            Err(_) => mean, // unreachable: sd ≥ 0 and finite was checked
        },
        Dist::Uniform { lo, hi } => match Uniform::new(lo, hi) {
            Ok(d) => d.sample(rng),
            Err(_) => lo, // unreachable: lo < hi, both finite, was checked
        },
    }
}

/// A shard K of N (1-based K) of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, 1..=N.
    pub k: usize,
    /// N ≥ 1.
    pub n: usize,
}

impl Shard {
    /// The whole sweep as one shard.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Reads `K/N`, e.g. `3/8`; `what` names the argument in the message.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("`{text}` is not K/N with 1 <= K <= N, e.g. 3/8");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// The contiguous block of case indices of this shard, out of `total` cases: shard K
    /// holds cases ⌊(K−1)·total/N⌋ .. ⌊K·total/N⌋.
    pub fn range(&self, total: usize) -> Range<usize> {
        let at = |k: usize| ((k as u128 * total as u128) / self.n as u128) as usize;
        at(self.k - 1)..at(self.k)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}
