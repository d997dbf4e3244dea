//! Kinks: where `abs` meets a zero argument, the derivatives sam computes may not exist.
//!
//! Dual numbers differentiate `abs(u)` at u = 0 as if u were positive (`abs(x)` gets the
//! derivative +1 at x = 0), so a kink at the point where sam needs derivatives (q = 0) would
//! pass silently, and the model would be built from one side's slope. [`Expr::kink`] finds
//! such a point by comparing, along a set of directions d, the derivatives sam uses
//! (evaluated the usual way) with the function's own one-sided derivatives along the ray
//! q = q₀ + t·d, t → 0+ (evaluated with each kinked `abs` taking the branch the ray
//! enters: the sign of the first nonzero of u, u', u'' along the ray). Where the function
//! is differentiable to the order asked the two agree in every direction; where it has a
//! kink they differ in some direction, which [`Kink`] names.
//!
//! The directions are ±e_i for each variable the expression uses, ±(e_i ± e_j) for each
//! pair when it uses at most [`PAIR_LIMIT`] variables, and [`DENSE_DIRECTIONS`] fixed
//! directions mixing all of them, from both sides. Smooth products stay accepted:
//! `x_dot*abs(x_dot)` is once differentiable at 0 (its first derivatives agree on both
//! sides), `abs(x)^3` twice, `abs(x^2)` everywhere.

use super::{Expr, KinkSite};
use num_dual::{Dual2_64, DualNum};

/// |u| as [`Expr::eval`] computes it (dual numbers take the branch of u's value).
fn usual_abs<T: DualNum<Primitive = f64> + Copy>(u: T) -> T {
    u.abs()
}

/// Variables up to which pairs of them are also tried as directions.
pub const PAIR_LIMIT: usize = 12;

/// Fixed directions mixing every variable, tried from both sides.
pub const DENSE_DIRECTIONS: usize = 4;

/// Kinks tried one by one to find the one to blame.
const BLAME_CANDIDATES: usize = 16;

/// Relative difference above which a one-sided derivative differs from sam's.
const RELATIVE_TOLERANCE: f64 = 1e-9;

/// A kink of an expression at a point: a kinked function whose argument is zero there, and
/// the evidence that the derivatives asked for do not exist.
#[derive(Debug, Clone, PartialEq)]
pub struct Kink {
    /// The call as written, e.g. `abs(x)`.
    pub call: String,
    /// Its argument as written, e.g. `x`.
    pub argument: String,
    /// Which derivative differs from one side: 1 (first) or 2 (second).
    pub order: usize,
    /// The direction along which it differs, e.g. `-x` or `x - y`.
    pub direction: String,
    /// The function's own derivative of that order along the direction.
    pub one_sided: f64,
    /// The derivative sam's derivatives at the point give along it.
    pub predicted: f64,
}

impl Expr {
    /// The first kink of the expression at `at` that makes its derivatives up to `order`
    /// (1 or 2) in the variables `slots` fail to exist; `names` names the slots (for the
    /// direction). None if no `abs` has a zero argument at `at`, or if its one-sided
    /// derivatives agree with the two-sided ones in every direction tried.
    pub fn kink(
        &self,
        at: &[f64],
        slots: &[usize],
        names: &[String],
        order: usize,
    ) -> Option<Kink> {
        if self.kinks.is_empty() {
            return None;
        }
        // Which `abs` ops meet a zero argument at `at` (a mask over the program).
        let mut hit = vec![false; self.ops.len()];
        let _: f64 = self.eval_with(at, |k, x: f64| {
            hit[k] |= x == 0.0;
            x.abs()
        });
        let sites: Vec<&KinkSite> = self.kinks.iter().filter(|s| hit[s.op]).collect();
        if sites.is_empty() {
            return None;
        }
        let used = self.vars_used();
        let vars: Vec<usize> = slots.iter().copied().filter(|s| used.contains(s)).collect();
        for d in directions(vars.len()) {
            let Some((order, one_sided, predicted)) = self.differs(at, &vars, &d, &hit, order)
            else {
                continue;
            };
            // Blame the site that alone makes the difference (among the first few), else
            // the first.
            let alone = |s: &&&KinkSite| {
                let mut one = vec![false; self.ops.len()];
                one[s.op] = true;
                self.differs(at, &vars, &d, &one, order).is_some()
            };
            let site = sites
                .iter()
                .take(BLAME_CANDIDATES)
                .find(alone)
                .unwrap_or(&sites[0]);
            return Some(Kink {
                call: site.call.clone(),
                argument: site.argument.clone(),
                order,
                direction: describe(&d, &vars, names),
                one_sided,
                predicted,
            });
        }
        None
    }

    /// Along direction `d` (over `vars`) from `at`: the lowest order ≤ `order` at which the
    /// one-sided derivative (the `abs` at the ops marked in `sites` taking the ray's branch) differs
    /// from the usual one, with both values. Non-finite derivatives are left to the
    /// finiteness checks.
    fn differs(
        &self,
        at: &[f64],
        vars: &[usize],
        d: &[f64],
        sites: &[bool],
        order: usize,
    ) -> Option<(usize, f64, f64)> {
        let mut x: Vec<Dual2_64> = at.iter().map(|&v| Dual2_64::from_re(v)).collect();
        for (&slot, &c) in vars.iter().zip(d) {
            x[slot].v1 = c;
        }
        let usual: Dual2_64 = self.eval(&x);
        let ray: Dual2_64 = self.eval_with(
            &x,
            |k, u: Dual2_64| {
                if sites[k] {
                    ray_abs(u)
                } else {
                    usual_abs(u)
                }
            },
        );
        let pairs = [(1, ray.v1, usual.v1), (2, ray.v2, usual.v2)];
        pairs.into_iter().take(order).find(|&(_, a, b)| {
            a.is_finite()
                && b.is_finite()
                && (a - b).abs() > RELATIVE_TOLERANCE * a.abs().max(b.abs())
        })
    }
}

/// |u| along a ray t → 0+, u = (u(0), u'(0), u''(0)): the branch is the sign of the first
/// nonzero of them; if all are zero, |u| = o(t²) and its jet is zero.
fn ray_abs(u: Dual2_64) -> Dual2_64 {
    let sign = [u.re, u.v1, u.v2].into_iter().find(|&c| c != 0.0);
    match sign {
        Some(s) if s > 0.0 => u,
        Some(s) if s < 0.0 => -u,
        _ => Dual2_64::from_re(0.0),
    }
}

/// The directions tried over `m` variables (coefficients in the order of the variables).
fn directions(m: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    let unit = |i: usize, c: f64| {
        let mut d = vec![0.0; m];
        d[i] = c;
        d
    };
    for i in 0..m {
        out.push(unit(i, 1.0));
        out.push(unit(i, -1.0));
    }
    if m <= PAIR_LIMIT {
        for i in 0..m {
            for j in i + 1..m {
                for (a, b) in [(1.0, 1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0)] {
                    let mut d = vec![0.0; m];
                    d[i] = a;
                    d[j] = b;
                    out.push(d);
                }
            }
        }
    }
    if m > 1 {
        for k in 0..DENSE_DIRECTIONS {
            let d: Vec<f64> = (0..m)
                .map(|i| (0.9 + 1.7 * (i + 1) as f64 * (k + 1) as f64).sin())
                .collect();
            out.push(d.iter().map(|c| -c).collect());
            out.push(d);
        }
    }
    out
}

/// A direction as text: `-x`, `x - y`, or `0.42·x - 0.81·y + …` (at most three terms).
fn describe(d: &[f64], vars: &[usize], names: &[String]) -> String {
    let name = |i: usize| names.get(vars[i]).map_or("?", String::as_str);
    let terms: Vec<(usize, f64)> = d
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, c)| *c != 0.0)
        .collect();
    let unit = terms.iter().all(|(_, c)| c.abs() == 1.0);
    let mut out = String::new();
    for (k, &(i, c)) in terms.iter().take(3).enumerate() {
        let sign = match (k, c < 0.0) {
            (0, true) => "-",
            (0, false) => "",
            (_, true) => " - ",
            (_, false) => " + ",
        };
        if unit {
            out.push_str(&format!("{sign}{}", name(i)));
        } else {
            out.push_str(&format!("{sign}{:.2}·{}", c.abs(), name(i)));
        }
    }
    if terms.len() > 3 {
        out.push_str(" + …");
    }
    out
}
