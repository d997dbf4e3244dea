//! Whether q = 0 is a minimum of the potential V: if not, q diverges from it; and the two
//! other runaways a linearization about q = 0 cannot follow: a constant force at q = 0 that
//! no stiffness holds ([`Runaway`]), and a dissipation that adds energy ([`Antidamping`]).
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
//! they run and warn, since watching a short divergence can be the point. An
//! [`Antidamping`] (the damping matrix C = −D̃_{r,ṡ} with a negative eigenvalue σ of
//! C v = σ U v: a "damper" that feeds energy in, e.g. `dissipation = "+mu*x_dot"`) is
//! judged the same way with its rate |σ|, an upper bound of its growth; a [`Runaway`]
//! (Ṽ_{,r} ≠ 0 along a direction Ṽ_{,rs} does not resist: q = 0 is no equilibrium, and
//! q grows like t² under the constant force, e.g. `potential = "sigma*x"`) is refused
//! whatever t_end, unless `--force`.

use crate::model::System;
use crate::units::num;
use nalgebra::{DMatrix, DVector, SymmetricEigen};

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
        let floor = system.omega0_rad_s().norm_squared();
        let (lambda, v) = most_negative(&t.forces.v_rs, &t.u, floor, NEGATIVE_RELATIVE_TOLERANCE)?;
        let names = system.coordinates();
        let stiffness = single_coordinate(&v).map(|r| {
            let per = match crate::units::coordinate_units(system)[r] {
                crate::units::Unit::Metre => "N/m",
                crate::units::Unit::Radian => "N m/rad",
            };
            format!("{} {per}", num(t.forces.v_rs[(r, r)], 4))
        });
        let direction = direction_text(&v, names);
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

/// A negative eigenvalue of C = −D̃_{r,ṡ} smaller in size than this fraction of its largest
/// |σ| (or of |ω(0)|) is round-off, not an energy source.
const ANTIDAMPING_RELATIVE_TOLERANCE: f64 = 1e-9;

/// The coordinate of `v` if it is the only one above a thousandth of the largest component.
fn single_coordinate(v: &DVector<f64>) -> Option<usize> {
    let big = v.amax();
    let parts: Vec<usize> = (0..v.len()).filter(|&r| v[r].abs() > 1e-3 * big).collect();
    match parts.as_slice() {
        [r] => Some(*r),
        _ => None,
    }
}

/// `v` as "x" or "+1.000·x -0.250·y …" (largest component 1, at most four shown).
fn direction_text(v: &DVector<f64>, names: &[String]) -> String {
    if let Some(r) = single_coordinate(v) {
        return names[r].clone();
    }
    let big = v.amax();
    let mut sorted: Vec<usize> = (0..v.len()).filter(|&r| v[r].abs() > 1e-3 * big).collect();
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
    format!("{}{tail}", shown.join(" "))
}

/// The eigenvalues and U-normalized eigenvectors (columns, in the coordinates' units) of
/// A v = λ U v for symmetric `a`: from L⁻¹ A L⁻ᵀ with U = L Lᵀ.
fn generalized_eigen(a: &DMatrix<f64>, u: &DMatrix<f64>) -> Option<(DVector<f64>, DMatrix<f64>)> {
    let chol = u.clone().cholesky()?;
    let l = chol.l();
    let right = l.solve_lower_triangular(a)?; // L⁻¹ A
    let m = l.solve_lower_triangular(&right.transpose())?; // L⁻¹ A L⁻ᵀ
    let m = (&m + m.transpose()) * 0.5;
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let eig = SymmetricEigen::new(m);
    let v = l.tr_solve_upper_triangular(&eig.eigenvectors)?; // L⁻ᵀ Y
    Some((eig.eigenvalues, v))
}

/// The most negative eigenvalue λ of A v = λ U v (A the symmetric part of `a`) and its
/// eigenvector v (in the coordinates' units), when λ < −τ·scale, scale the largest of
/// |A_rr / U_rr|, `floor` and |λ|'s (τ = `tolerance`; smaller is round-off). None for
/// n = 0, an A not finite or zero, or no such λ; a cheap Cholesky of A + τ·scale·U
/// (Sylvester's law of inertia: positive definite exactly when every λ > −τ·scale)
/// spares the eigenvalues when it succeeds. Shared by [`Divergence`] (A = Ṽ_,rs) and
/// [`Antidamping`] (A = −D̃_r,ṡ).
fn most_negative(
    a: &DMatrix<f64>,
    u: &DMatrix<f64>,
    floor: f64,
    tolerance: f64,
) -> Option<(f64, DVector<f64>)> {
    let n = a.nrows();
    let a = (a + a.transpose()) * 0.5;
    if n == 0 || !a.iter().all(|x| x.is_finite()) || a.iter().all(|&x| x == 0.0) {
        return None;
    }
    let scale = (0..n)
        .map(|r| (a[(r, r)] / u[(r, r)]).abs())
        .fold(floor, f64::max);
    let shifted = &a + u * (tolerance * scale);
    if shifted.iter().all(|x| x.is_finite()) && shifted.cholesky().is_some() {
        return None;
    }
    let (lambda, v) = generalized_eigen(&a, u)?;
    let (j, &l) = lambda
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))?;
    if l.is_nan() || l >= -tolerance * lambda.amax().max(scale) {
        return None;
    }
    Some((l, v.column(j).into_owned()))
}

/// The unit of a generalized force on coordinate `r` ("N", or "N m" for an angle), and of
/// a damping coefficient ("N s/m", "N m s/rad").
fn force_units(system: &System, r: usize) -> (&'static str, &'static str, &'static str) {
    match crate::units::coordinate_units(system)[r] {
        crate::units::Unit::Metre => ("N", "N s/m", "m"),
        crate::units::Unit::Radian => ("N m", "N m s/rad", "rad"),
    }
}

/// Where the potential is given: `forces.potential` (functions form) or `forces.v_r`.
fn potential_field(system: &System) -> &'static str {
    match system.forces() {
        crate::forces::Forces::Functions { .. } => "forces.potential",
        crate::forces::Forces::Constants(_) => "forces.v_r",
    }
}

/// q = 0 is no equilibrium: V has a slope Ṽ_{,r} there along a direction its stiffness
/// Ṽ_{,rs} does not resist, so q runs away under that constant force.
#[derive(Debug, Clone, PartialEq)]
pub struct Runaway {
    /// The field that gives V.
    pub field: &'static str,
    /// The direction as a combination of the coordinates ("x", or "+1.000·x -0.5·y").
    pub direction: String,
    /// "V_,x(0) = 52.75 N" when the direction is one coordinate, else the modal force.
    pub slope: String,
    /// "Ṽ_,xx = 0 N/m" for one coordinate, else "no stiffness along it".
    pub stiffness: String,
    /// The constant acceleration of the modal coordinate, |vᵀ Ṽ_{,r}| (v U-normalized).
    pub modal_force: f64,
    /// The coordinate that moves most along the direction, its unit, and its share of v.
    pub coordinate: (String, &'static str, f64),
}

impl Runaway {
    /// The runaway of `system`, if Ṽ_{,r}(0) pushes along a direction Ṽ_{,rs} does not resist.
    pub fn of(system: &System) -> Option<Runaway> {
        let t = system.tilde();
        let n = system.n();
        let g = &t.forces.v_r;
        if n == 0 || g.iter().all(|&x| x == 0.0) || !g.iter().all(|x| x.is_finite()) {
            return None;
        }
        let k = (&t.forces.v_rs + t.forces.v_rs.transpose()) * 0.5;
        if !k.iter().all(|x| x.is_finite()) {
            return None;
        }
        let scale = (0..n)
            .map(|r| (k[(r, r)] / t.u[(r, r)]).abs())
            .fold(system.omega0_rad_s().norm_squared(), f64::max);
        // Cheap first test: every λ of K v = λ U v above τ·scale (K − τ s U positive definite)
        // means K resists every direction and q only settles at an offset.
        let shifted = &k - &t.u * (NEGATIVE_RELATIVE_TOLERANCE * scale);
        if shifted.iter().all(|x| x.is_finite()) && shifted.cholesky().is_some() {
            return None;
        }
        let (lambda, v) = generalized_eigen(&k, &t.u)?;
        let scale = lambda.amax().max(scale);
        // The modal force along each direction no stiffness resists (|λ| ≈ 0; a negative λ
        // is a divergence, reported by `Divergence`).
        let (j, force) = (0..n)
            .filter(|&j| lambda[j].abs() <= NEGATIVE_RELATIVE_TOLERANCE * scale)
            .map(|j| (j, v.column(j).dot(g).abs()))
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        // A force that is round-off against the slope's own size is no force.
        if force.is_nan() || force <= 1e-9 * g.amax() * v.column(j).amax() {
            return None;
        }
        let dir: DVector<f64> = v.column(j).into_owned();
        let names = system.coordinates();
        let r = dir.iamax();
        let (f_unit, _, q_unit) = force_units(system, r);
        let k_unit = if q_unit == "m" { "N/m" } else { "N m/rad" };
        let (slope, stiffness) = match single_coordinate(&dir) {
            Some(r) => (
                format!("Ṽ_,{}(0) = {} {f_unit}", names[r], num(g[r], 4)),
                format!("Ṽ_,{0}{0} = {1} {k_unit}", names[r], num(k[(r, r)], 4)),
            ),
            None => (
                format!(
                    "Ṽ_,r(0) has the component {} along it",
                    num(dir.dot(g) / dir.amax(), 4)
                ),
                "Ṽ_,rs has no stiffness along it".to_string(),
            ),
        };
        Some(Runaway {
            field: potential_field(system),
            direction: direction_text(&dir, names),
            slope,
            stiffness,
            modal_force: force,
            coordinate: (names[r].clone(), q_unit, dir[r].abs()),
        })
    }

    /// How far the largest coordinate runs by `t_end_s`: ½ |vᵀṼ_{,r}| t² times its share of v.
    pub fn distance(&self, t_end_s: f64) -> f64 {
        0.5 * self.modal_force * t_end_s * t_end_s * self.coordinate.2
    }

    /// The finding and the advice, in sentences.
    pub fn message(&self, t_end_s: f64) -> String {
        let (name, unit, _) = &self.coordinate;
        format!(
            "the potential V ({}) has no equilibrium at q = 0: {}, but nothing holds {} ({}), \
             so q runs away under that constant force ({name} about {} {unit} by t_end = {} s, \
             growing like t²) and the motion about q = 0 that sam linearizes is never small.\n\
             Give V its minimum at q = 0 (a spring term such as sigma*{name}^2/2, and no \
             term linear in the coordinates unless a spring balances it), or insist with \
             --force",
            self.field,
            self.slope,
            self.direction,
            self.stiffness,
            crate::time_scales::sig3(self.distance(t_end_s)),
            num(t_end_s, 6)
        )
    }
}

/// A dissipation that adds energy: C = −D̃_{r,ṡ} has a negative eigenvalue σ of
/// C v = σ U v, so the motion along v grows (at up to |σ|) instead of decaying.
#[derive(Debug, Clone, PartialEq)]
pub struct Antidamping {
    /// The field(s) at fault: "the dissipation of `x` (coordinates[1] (x).dissipation)", or
    /// `forces.d_rsdot`.
    pub field: String,
    /// The most negative σ, 1/s.
    pub sigma_1_s: f64,
    /// The direction ("x" or a combination).
    pub direction: String,
    /// "−D̃_x,ẋ = -105.5 N s/m" for one coordinate, else None.
    pub coefficient: Option<String>,
}

impl Antidamping {
    /// The antidamping of `system`, if its damping matrix has a negative eigenvalue.
    pub fn of(system: &System) -> Option<Antidamping> {
        let t = system.tilde();
        let c = -&t.forces.d_rsdot;
        let floor = system.omega0_rad_s().norm();
        let (s, dir) = most_negative(&c, &t.u, floor, ANTIDAMPING_RELATIVE_TOLERANCE)?;
        let names = system.coordinates();
        let functions = matches!(system.forces(), crate::forces::Forces::Functions { .. });
        let single = single_coordinate(&dir);
        let field = match (functions, single) {
            (true, Some(r)) => format!(
                "the dissipation of `{0}` (coordinates[{1}] ({0}).dissipation)",
                names[r],
                r + 1
            ),
            (true, None) => "the coordinates' dissipation".to_string(),
            (false, _) => "forces.d_rsdot".to_string(),
        };
        let coefficient = single.map(|r| {
            let (_, c_unit, _) = force_units(system, r);
            format!("−D̃_{0},{0}_dot = {1} {c_unit}", names[r], num(c[(r, r)], 4))
        });
        Some(Antidamping {
            field,
            sigma_1_s: s,
            direction: direction_text(&dir, names),
            coefficient,
        })
    }

    /// The growth rate bound |σ|, 1/s.
    pub fn rate_1_s(&self) -> f64 {
        -self.sigma_1_s
    }

    /// e-foldings over `t_end_s` at the rate |σ|.
    pub fn e_foldings(&self, t_end_s: f64) -> f64 {
        self.rate_1_s() * t_end_s
    }

    /// Whether a run to `t_end_s` is refused without `--force` (more than
    /// [`MAX_E_FOLDINGS`] e-foldings).
    pub fn is_absurd(&self, t_end_s: f64) -> bool {
        self.e_foldings(t_end_s) > MAX_E_FOLDINGS
    }

    /// The finding in one sentence, without the advice.
    pub fn finding(&self, t_end_s: f64) -> String {
        let coefficient = self
            .coefficient
            .as_ref()
            .map_or(String::new(), |c| format!(" ({c})"));
        format!(
            "{} adds energy: the damping matrix −D̃_r,ṡ has the eigenvalue σ = {} 1/s < 0 \
             (−D̃_r,ṡ v = σ U v) along {}{coefficient}, so the motion can grow as exp(t / {} s), \
             {} e-foldings over t_end = {} s",
            self.field,
            num(self.sigma_1_s, 4),
            self.direction,
            num(1.0 / self.rate_1_s(), 4),
            num(self.e_foldings(t_end_s), 3),
            num(t_end_s, 6)
        )
    }

    /// The advice after the finding.
    pub fn advice(&self) -> String {
        format!(
            "A damper's force opposes its rate: D_r = -c·q_dot with c > 0 (e.g. \"-mu*x_dot\"); \
             to watch the growth, keep t_end below {} s ({MAX_E_FOLDINGS} e-foldings)",
            num(MAX_E_FOLDINGS / self.rate_1_s(), 3)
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
