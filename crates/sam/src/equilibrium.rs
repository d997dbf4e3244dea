//! Whether q = 0 is a minimum of the potential V: if not, q diverges from it.
//!
//! About q = q̇ = 0 the internal equations are U q̈ + C q̇ + K q = (spin terms), with U of
//! (49) and K = Ṽ_{,rs} ([`crate::time_scales`]). If the generalized eigenproblem
//! K v = λ U v has a negative eigenvalue λ (V has a saddle or a maximum at q = 0, e.g. a
//! spring constant of the wrong sign), the combination of coordinates along v grows like
//! exp(t·√|λ|): q diverges with the rate √|λ| (e-folding time 1/√|λ|), whatever the
//! integrator does. The test uses V alone; the spin's centrifugal stiffness
//! (ω·Ĩ_{,rs}·ω) is not counted, so a model that only the spin stabilizes is flagged too
//! (`sam stability` gives the verdict with the spin).
//!
//! Policy (docs/output.md, "Bounded work"): `sam check` warns; `run`, `compare`, `report`
//! and each sweep case refuse before any work when t_end holds more than
//! [`MAX_E_FOLDINGS`] e-foldings (a growth of 4.9e8 times), unless `--force`; otherwise
//! they run and warn, since watching a short divergence can be the point.

use crate::model::System;
use crate::units::num;
use nalgebra::{DMatrix, SymmetricEigen};

/// Most e-foldings over t_end run without `--force`: e^20 ≈ 4.9e8, a growth that takes any
/// disturbance far past the small motion the linear model assumes, after which a run only
/// records the runaway while its steps shrink (the paper's damper with σ = −10⁴ N/m took
/// the exact model 6.8 million steps to 36 e-foldings).
pub const MAX_E_FOLDINGS: f64 = 20.0;

/// A negative eigenvalue smaller in size than this fraction of the largest |λ| (or of
/// |ω(0)|²) is round-off, not a saddle.
const NEGATIVE_RELATIVE_TOLERANCE: f64 = 1e-9;

/// How q = 0 fails to be a minimum of V.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// The most negative λ of Ṽ_{,rs} v = λ U v, 1/s².
    pub lambda_1_s2: f64,
    /// The growth rate √|λ|, 1/s.
    pub rate_1_s: f64,
    /// The direction v as a combination of the coordinates, largest component 1, e.g.
    /// "x" or "+1.000·x -0.250·y" (components below 1e-3 left out).
    pub direction: String,
    /// Ṽ_{,rr} of the direction's coordinate (with its unit) if v is that coordinate alone.
    pub stiffness: Option<String>,
}

impl Divergence {
    /// The divergence of `system` from q = 0, if V has no minimum there.
    pub fn of(system: &System) -> Option<Divergence> {
        let t = system.tilde();
        let n = system.n();
        if n == 0 {
            return None;
        }
        let k = (&t.forces.v_rs + t.forces.v_rs.transpose()) * 0.5;
        if !k.iter().all(|x| x.is_finite()) || k.iter().all(|&x| x == 0.0) {
            return None;
        }
        // Cheap first test (Sylvester's law of inertia): K + τ s U is positive definite
        // exactly when every λ exceeds −τ s; only a failure pays for the eigenvalues.
        let scale = (0..n)
            .map(|r| (k[(r, r)] / t.u[(r, r)]).abs())
            .fold(system.omega0_rad_s().norm_squared(), f64::max);
        let shifted = &k + &t.u * (NEGATIVE_RELATIVE_TOLERANCE * scale);
        if shifted.iter().all(|x| x.is_finite()) && shifted.cholesky().is_some() {
            return None;
        }
        let chol = t.u.clone().cholesky()?;
        let l = chol.l();
        // L⁻¹ K L⁻ᵀ: the same eigenvalues as K v = λ U v, symmetric.
        let right = l.solve_lower_triangular(&k)?; // L⁻¹ K
        let a = l.solve_lower_triangular(&right.transpose())?; // L⁻¹ (L⁻¹ K)ᵀ = L⁻¹ K L⁻ᵀ
        let a = (&a + a.transpose()) * 0.5;
        let eig = SymmetricEigen::new(a);
        let (j, &lambda) = eig
            .eigenvalues
            .iter()
            .enumerate()
            .min_by(|x, y| x.1.total_cmp(y.1))?;
        let scale = eig.eigenvalues.amax().max(scale);
        if lambda.is_nan() || lambda >= -NEGATIVE_RELATIVE_TOLERANCE * scale {
            return None;
        }
        // v = L⁻ᵀ y in the coordinates' own units.
        let y = DMatrix::from_column_slice(n, 1, eig.eigenvectors.column(j).as_slice());
        let v = l.tr_solve_upper_triangular(&y)?;
        let big = v.amax();
        let names = system.coordinates();
        let parts: Vec<usize> = (0..n).filter(|&r| v[r].abs() > 1e-3 * big).collect();
        let (direction, stiffness) = match parts.as_slice() {
            [r] => {
                let unit = crate::units::coordinate_units(system)[*r];
                let per = match unit {
                    crate::units::Unit::Metre => "N/m",
                    crate::units::Unit::Radian => "N m/rad",
                };
                (
                    names[*r].clone(),
                    Some(format!("{} {per}", num(k[(*r, *r)], 4))),
                )
            }
            _ => {
                let mut sorted = parts.clone();
                sorted.sort_by(|&a, &b| v[b].abs().total_cmp(&v[a].abs()));
                let shown: Vec<String> = sorted
                    .iter()
                    .take(4)
                    .map(|&r| format!("{:+.3}·{}", v[r] / big, names[r]))
                    .collect();
                let more = sorted.len().saturating_sub(4);
                let tail = if more > 0 {
                    format!(" … ({more} more coordinates)")
                } else {
                    String::new()
                };
                (format!("{}{tail}", shown.join(" ")), None)
            }
        };
        Some(Divergence {
            lambda_1_s2: lambda,
            rate_1_s: (-lambda).sqrt(),
            direction,
            stiffness,
        })
    }

    /// The e-folding time 1/√|λ|, s.
    pub fn e_folding_time_s(&self) -> f64 {
        1.0 / self.rate_1_s
    }

    /// e-foldings over `t_end_s`.
    pub fn e_foldings(&self, t_end_s: f64) -> f64 {
        self.rate_1_s * t_end_s
    }

    /// Whether a run to `t_end_s` is refused without `--force` (more than
    /// [`MAX_E_FOLDINGS`] e-foldings).
    pub fn is_absurd(&self, t_end_s: f64) -> bool {
        self.e_foldings(t_end_s) > MAX_E_FOLDINGS
    }

    /// "the potential V has no minimum at q = 0: along x (Ṽ_,xx = -10000 N/m) ...", the
    /// finding in one sentence, without the advice.
    pub fn finding(&self, t_end_s: f64) -> String {
        let along = match &self.stiffness {
            Some(s) => format!("along {} (where Ṽ_,rs = {s})", self.direction),
            None => format!("along {}", self.direction),
        };
        format!(
            "the potential V has no minimum at q = 0: its stiffness Ṽ_,rs has the negative \
             eigenvalue λ = {} 1/s² (of Ṽ_,rs v = λ U v, U of (49)) {along}, so q diverges \
             as exp(t / {} s) (rate {} 1/s), {} e-foldings over t_end = {} s",
            num(self.lambda_1_s2, 4),
            num(self.e_folding_time_s(), 4),
            num(self.rate_1_s, 4),
            num(self.e_foldings(t_end_s), 3),
            num(t_end_s, 6)
        )
    }

    /// The advice after the finding.
    pub fn advice(&self) -> String {
        format!(
            "Check the signs in `potential` (a spring needs a positive constant); to watch \
             the divergence, keep t_end below {} s ({MAX_E_FOLDINGS} e-foldings)",
            num(MAX_E_FOLDINGS * self.e_folding_time_s(), 3)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn damper(sigma: &str) -> System {
        let text = include_str!("../../../examples/nutation_damper.toml")
            .replace("sigma = 52.748 ", &format!("sigma = {sigma} "));
        System::from_toml_str(&text, "damper.toml").expect("the example loads")
    }

    #[test]
    fn val_negative_spring_diverges_at_sqrt_sigma_over_u() {
        // One coordinate: λ = σ / U, U = 50.98907 kg (sam check's U line).
        let s = damper("-10000");
        let d = Divergence::of(&s).expect("diverges");
        let u = s.tilde().u[(0, 0)];
        assert!((d.lambda_1_s2 - (-10000.0 / u)).abs() < 1e-9 * 196.0);
        assert!((d.rate_1_s - (10000.0 / u).sqrt()).abs() < 1e-9);
        assert_eq!(d.direction, "x");
        assert_eq!(d.stiffness.as_deref(), Some("-10000 N/m"));
        assert!(d.is_absurd(2000.0) && !d.is_absurd(1.0));
    }

    #[test]
    fn val_a_proper_spring_is_a_minimum() {
        assert_eq!(Divergence::of(&damper("52.748")), None);
        assert_eq!(Divergence::of(&damper("0.0")), None);
    }
}
