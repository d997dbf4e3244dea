//! Shared test problems with known answers, used by the tests and the benchmarks alike
//! (diffsol style): each [`Problem`] gives its input (a system file's text) and the
//! figures its runs must produce ([`Expected`]: a range and where it comes from).
//!
//! | problem | known answer, from |
//! |---|---|
//! | [`paper_example`], [`paper_example_constants`] | the paper's published figures (Roth & Kane 1976, Example and Fig. 2): α(0), max \|x\| ≤ 0.31 m, α grows, \|α_SAM − α_exact\| ≤ 0.2° |
//! | [`paper_rigid_body_line`] | the paper's "rigid body motion" line of Fig. 2: P fixed at x = 0, S axisymmetric, α constant |
//! | [`axisymmetric_rigid_body`] | Euler's analytic solution (n = 0): ω1 constant, (ω2, ω3) turning at λ = (I1 − I2)/I2 · ω1 |
//! | [`tumbling_rigid_body`] | Euler's equations (n = 0), integrated independently ([`euler_rk4`]) |
//! | [`hinged_panel`] | conservation laws of the exact equations: H in N and T + V + dissipated work |
//!
//! [`all`] lists them. `val_problems` runs each and checks it; `benches/runs.rs` times
//! their whole runs. Also:
//!
//! - [`NUTATION_DAMPER`], [`NUTATION_DAMPER_CONSTANTS`]: the paper's example, in both forms
//!   (the files shipped in `examples/`).
//! - [`rigid_body`]: a torque-free rigid body (n = 0) of any principal moments.
//! - [`spring_chain`]: a generated system of n particles on springs along a rigid hub,
//!   for scaling studies (n ≥ 100 is cheap to describe).
//!
//! ```
//! let p = sam::problems::axisymmetric_rigid_body();
//! let system = p.system().unwrap();
//! let engine = sam::linear::LinearModel::new(&system);
//! let traj = sam::integrate::integrate(&engine, system.integration(), &mut |_| {}).unwrap();
//! assert!(p.check(&[&traj]).is_empty());
//! ```

mod expected;
pub use expected::{Expected, Figure, Miss, Problem};

use crate::engine::Model;
use std::ops::RangeInclusive;

/// `examples/nutation_damper.toml`.
pub const NUTATION_DAMPER: &str = include_str!("../../../examples/nutation_damper.toml");
/// `examples/nutation_damper_constants.toml`.
pub const NUTATION_DAMPER_CONSTANTS: &str =
    include_str!("../../../examples/nutation_damper_constants.toml");

/// A rigid box with principal moments `inertia_kgm2`, spinning at `omega0_rad_s` (n = 0).
pub fn rigid_body(
    inertia_kgm2: [f64; 3],
    omega0_rad_s: [f64; 3],
    t_end_s: f64,
    dt_s: f64,
) -> String {
    format!(
        r#"title = "Rigid body"
form = "functions"
[[bodies]]
name = "B"
mass = 1.0
position = [0, 0, 0]
inertia = [{}, {}, {}]
[initial]
omega = [{}, {}, {}]
[integration]
t_end = {t_end_s}
dt = {dt_s}
rtol = 1e-12
atol = 1e-14
"#,
        inertia_kgm2[0],
        inertia_kgm2[1],
        inertia_kgm2[2],
        omega0_rad_s[0],
        omega0_rad_s[1],
        omega0_rad_s[2]
    )
}

/// A rigid hub carrying `n` particles, each sliding parallel to b1 on its own spring and
/// dashpot, at points spread around the hub (so that b1, b2, b3 stay principal axes).
pub fn spring_chain(n: usize, t_end_s: f64, dt_s: f64) -> String {
    let mut s = String::from(
        "title = \"Hub with particles on springs\"\nform = \"functions\"\n\
         [parameters]\nm_H = 5000.0\nm_p = 0.5\nk = 2.0\nc = 0.3\n\
         [[bodies]]\nname = \"hub\"\nmass = \"m_H\"\nposition = [0, 0, 0]\ninertia = [800, 2200, 2300]\n",
    );
    for i in 0..n {
        // Points in symmetric quadruples (±y, ±z) so the products of inertia vanish at q = 0.
        let k = i / 4;
        let radius = 1.0 + 0.01 * k as f64;
        let (y, z) = match i % 4 {
            0 => (radius, 0.0),
            1 => (-radius, 0.0),
            2 => (0.0, radius),
            _ => (0.0, -radius),
        };
        s.push_str(&format!(
            "[[bodies]]\nname = \"p{i}\"\nmass = \"m_p\"\nposition = [\"x{i}\", {y}, {z}]\n"
        ));
    }
    let mut potential = Vec::with_capacity(n);
    for i in 0..n {
        s.push_str(&format!(
            "[[coordinates]]\nname = \"x{i}\"\ninitial = {}\ndissipation = \"-c*x{i}_dot\"\n",
            if i % 3 == 0 { 0.01 } else { 0.0 }
        ));
        potential.push(format!("k*x{i}^2/2"));
    }
    s.push_str(&format!(
        "[forces]\npotential = \"{}\"\n[initial]\nomega = [1.0, 0.05, 0.02]\n\
         [integration]\nt_end = {t_end_s}\ndt = {dt_s}\nrtol = 1e-9\natol = 1e-12\n",
        potential.join(" + ")
    ));
    s
}

/// A nodal boom on a spinning hub, with the fixed length and mass of
/// `examples/large_boom.toml` (hub 1000 kg, inertia diag(3000, 1500, 2000) kg m², a beam
/// along +b2 from (0, 0.8, 0) m, 10 m, 2 kg/m, EI = 2000 N m² in both planes): `elements`
/// elements of length 10 m / N, so refining the mesh refines the same boom. `mass` is
/// `"lumped"` (two deflections per node: n = 2N) or `"consistent"` (deflections and slopes:
/// n = 4N); `damping` is the appendage's damping line, e.g. `damping_ratio = 0.01` or
/// `rayleigh = [0.0, 1e-4]`.
pub fn boom(elements: usize, mass: &str, damping: &str, t_end_s: f64, dt_s: f64) -> String {
    format!(
        r#"title = "Hub with a nodal boom of {elements} elements"
form = "functions"
[[bodies]]
name = "hub"
mass = 1000.0
inertia = [3000.0, 1500.0, 2000.0]
position = [0, 0, 0]
[[appendages]]
name = "boom"
kind = "beam"
body = "hub"
root = [0, 0.8, 0]
direction = [0, 1, 0]
bending = [[1, 0, 0], [0, 0, 1]]
length = 10.0
mass_per_length = 2.0
EI = [2000.0, 2000.0]
elements = {elements}
mass = "{mass}"
{damping}
[initial]
omega = [0.5, 0.0, 0.02]
[integration]
t_end = {t_end_s}
dt = {dt_s}
"#
    )
}

/// Expected figures of a run of `model`.
fn expect(
    figure: Figure,
    model: Model,
    range: RangeInclusive<f64>,
    source: &'static str,
) -> Expected {
    Expected {
        figure,
        model,
        range,
        source,
    }
}

/// The range value ± tolerance.
fn within(value: f64, tolerance: f64) -> RangeInclusive<f64> {
    value - tolerance..=value + tolerance
}

/// Conservation by the equations, kept by DOP853 at the problems' rtol ≤ 1e-9 to within
/// 100·rtol over a run.
const CONSERVED: &str = "conserved by the equations; DOP853 keeps it to 100 rtol";

/// α(0) of the paper's example from Table 1 alone: the angle between b1 and Ĩ·ω(0), with
/// the particle's reduced mass about W* (S* moves with x), deg.
fn paper_alpha0_deg() -> f64 {
    let (m_w, m_p, a) = (5274.824_f64, 52.748_f64, 1.0_f64);
    let (l1, l2, l3) = (2.0_f64, 0.948_f64, 1.008_f64);
    let reduced = m_w * m_p / (m_w + m_p);
    let i1 = m_w * (l2 * l2 + l3 * l3) / 12.0 + reduced * a * a;
    let i2 = m_w * (l3 * l3 + l1 * l1) / 12.0;
    (i2 * 0.1).atan2(i1 * 1.0).to_degrees()
}

/// The figures of the paper's example that hold in both input forms (linear model).
fn paper_linear_figures() -> Vec<Expected> {
    let a0 = paper_alpha0_deg();
    vec![
        expect(
            Figure::InitialAlphaDeg,
            Model::Linear,
            within(a0, 1e-6),
            "Table 1: angle between b1 and I~ omega(0), the particle at its reduced mass",
        ),
        expect(
            Figure::MaxAbsQ(0),
            Model::Linear,
            0.1..=0.31,
            "the paper: x oscillates, 'never acquiring an absolute value in excess of 0.31 m'",
        ),
        expect(
            Figure::AlphaRiseDeg,
            Model::Linear,
            60.0..=90.0,
            "Fig. 2, 'motion with nutation damper': alpha climbs by tens of degrees in 2000 s",
        ),
        expect(Figure::EpsNormDrift, Model::Linear, 0.0..=1e-7, CONSERVED),
    ]
}

/// The paper's example, functions form (`examples/nutation_damper.toml`), over 0..2000 s.
pub fn paper_example() -> Problem {
    let mut expected = paper_linear_figures();
    expected.extend([
        expect(
            Figure::MaxDeltaAlphaDeg,
            Model::Exact,
            0.0..=0.2,
            "the paper: SAM's alpha and the exact equations' 'never differ by more than 0.2 degrees'",
        ),
        expect(Figure::HDrift, Model::Exact, 0.0..=1e-7, CONSERVED),
        expect(Figure::EnergyBalanceDrift, Model::Exact, 0.0..=1e-7, CONSERVED),
    ]);
    Problem {
        name: "paper_example",
        provenance: "Roth & Kane 1976, Example: box W with a sliding damped particle P",
        toml: NUTATION_DAMPER.to_string(),
        expected,
    }
}

/// The paper's example typed as Table 1 (`examples/nutation_damper_constants.toml`).
pub fn paper_example_constants() -> Problem {
    Problem {
        name: "paper_example_constants",
        provenance: "Roth & Kane 1976, Table 1: the example's tilde quantities as printed",
        toml: NUTATION_DAMPER_CONSTANTS.to_string(),
        expected: paper_linear_figures(),
    }
}

/// The paper's "rigid body motion" line of Fig. 2: P fixed at x = 0 (n = 0).
pub fn paper_rigid_body_line() -> Problem {
    let toml = r#"title = "The paper's example with P fixed at x = 0 (rigid body line of Fig. 2)"
form = "functions"
[parameters]
m_W = 5274.824
m_P = 52.748
L1 = 2.0
L2 = 0.948
L3 = 1.008
a = 1.0
[[bodies]]
name = "W"
mass = "m_W"
position = [0, 0, 0]
inertia = ["m_W*(L2^2 + L3^2)/12", "m_W*(L3^2 + L1^2)/12", "m_W*(L1^2 + L2^2)/12"]
[[bodies]]
name = "P"
mass = "m_P"
position = [0, "a", 0]
[initial]
omega = [1.0, 0.1, 0.0]
[integration]
t_end = 2000.0
dt = 1.0
rtol = 1e-9
atol = 1e-12
"#;
    let a0 = paper_alpha0_deg();
    Problem {
        name: "paper_rigid_body_line",
        provenance: "Roth & Kane 1976, Fig. 2 'rigid body motion': S axisymmetric by design",
        toml: toml.to_string(),
        expected: vec![
            expect(
                Figure::InitialAlphaDeg,
                Model::Linear,
                within(a0, 1e-6),
                "Table 1, as for the example",
            ),
            expect(
                Figure::AlphaSpreadDeg,
                Model::Linear,
                0.0..=0.05,
                "the paper: alpha 'must remain equal to its initial value' (I2, I3 agree to 0.03 %)",
            ),
        ],
    }
}

/// A symmetric rigid body (I1 = 7, I2 = I3 = 4 kg m²) spinning about its symmetry axis
/// with a transverse rate: Euler's equations solved in closed form.
pub fn axisymmetric_rigid_body() -> Problem {
    let (i1, i2, spin, transverse) = (7.0_f64, 4.0_f64, 1.0_f64, 0.2_f64);
    let lambda = (i1 - i2) / i2 * spin; // ω̇2 = −λ ω3, ω̇3 = λ ω2 (Euler, I2 = I3)
    let source =
        "Euler's equations, closed form: omega2 = w cos(lambda t), omega3 = w sin(lambda t)";
    let mut expected = Vec::new();
    for t_s in [10.0, 25.0, 40.0] {
        let (c, s) = ((lambda * t_s).cos(), (lambda * t_s).sin());
        for (axis, value) in [(0, spin), (1, transverse * c), (2, transverse * s)] {
            expected.push(expect(
                Figure::OmegaAt { axis, t_s },
                Model::Linear,
                within(value, 1e-8),
                source,
            ));
        }
    }
    let a0 = (i2 * transverse).atan2(i1 * spin).to_degrees();
    expected.extend([
        expect(
            Figure::InitialAlphaDeg,
            Model::Linear,
            within(a0, 1e-9),
            "alpha = atan(I2 w / (I1 omega1)), constant",
        ),
        expect(
            Figure::AlphaSpreadDeg,
            Model::Linear,
            0.0..=1e-6,
            "alpha = atan(I2 w / (I1 omega1)), constant",
        ),
        expect(Figure::HDrift, Model::Linear, 0.0..=1e-9, CONSERVED),
    ]);
    Problem {
        name: "axisymmetric_rigid_body",
        provenance: "torque-free symmetric rigid body (n = 0), Euler's analytic solution",
        toml: rigid_body([i1, i2, i2], [spin, transverse, 0.0], 40.0, 0.5),
        expected,
    }
}

/// A rigid body (3, 5, 7 kg m²) started near its intermediate axis: a large tumbling
/// motion (ω2 reverses), against Euler's equations integrated independently.
pub fn tumbling_rigid_body() -> Problem {
    let (inertia, w0, dt) = ([3.0, 5.0, 7.0], [0.2, 1.0, 0.1], 0.5);
    let reference = euler_rk4(inertia, w0, dt, 81);
    let mut expected = Vec::new();
    for k in [20, 40, 60, 80] {
        for axis in 0..3 {
            let value = reference[k][axis];
            expected.push(expect(
                Figure::OmegaAt {
                    axis,
                    t_s: k as f64 * dt,
                },
                Model::Linear,
                within(value, 1e-8),
                "Euler's equations I omega' = (I omega) x omega, fixed-step RK4 (euler_rk4)",
            ));
        }
    }
    expected.extend([
        expect(Figure::HDrift, Model::Linear, 0.0..=1e-9, CONSERVED),
        expect(Figure::EpsNormDrift, Model::Linear, 0.0..=1e-9, CONSERVED),
    ]);
    Problem {
        name: "tumbling_rigid_body",
        provenance: "torque-free triaxial rigid body (n = 0) near the intermediate axis",
        toml: rigid_body(inertia, w0, 40.0, dt),
        expected,
    }
}

/// `examples/hinged_panel.toml`: a hub with a panel on a damped torsional hinge.
pub fn hinged_panel() -> Problem {
    Problem {
        name: "hinged_panel",
        provenance: "examples/hinged_panel.toml: a body whose orientation changes with q",
        toml: include_str!("../../../examples/hinged_panel.toml").to_string(),
        expected: vec![
            expect(Figure::HDrift, Model::Exact, 0.0..=1e-7, CONSERVED),
            expect(
                Figure::EnergyBalanceDrift,
                Model::Exact,
                0.0..=1e-7,
                CONSERVED,
            ),
            expect(Figure::EpsNormDrift, Model::Exact, 0.0..=1e-7, CONSERVED),
        ],
    }
}

/// Every problem with known answers.
pub fn all() -> Vec<Problem> {
    vec![
        paper_example(),
        paper_example_constants(),
        paper_rigid_body_line(),
        axisymmetric_rigid_body(),
        tumbling_rigid_body(),
        hinged_panel(),
    ]
}

/// An independent reference: ω(t) of a torque-free rigid body with principal moments
/// `inertia_kgm2` on the grid k·dt (k < rows), by fixed-step RK4 of Euler's equations
/// I ω̇ = (Iω) × ω, 500 steps per interval.
pub fn euler_rk4(
    inertia_kgm2: [f64; 3],
    omega0_rad_s: [f64; 3],
    dt_s: f64,
    rows: usize,
) -> Vec<[f64; 3]> {
    let inertia = inertia_kgm2;
    let f = |w: [f64; 3]| {
        let h = [inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2]];
        let c = [
            h[1] * w[2] - h[2] * w[1],
            h[2] * w[0] - h[0] * w[2],
            h[0] * w[1] - h[1] * w[0],
        ];
        [c[0] / inertia[0], c[1] / inertia[1], c[2] / inertia[2]]
    };
    let h = dt_s / 500.0;
    let mut w = omega0_rad_s;
    let mut out = vec![w];
    for _ in 1..rows {
        for _ in 0..500 {
            let k1 = f(w);
            let k2 = f(std::array::from_fn(|i| w[i] + 0.5 * h * k1[i]));
            let k3 = f(std::array::from_fn(|i| w[i] + 0.5 * h * k2[i]));
            let k4 = f(std::array::from_fn(|i| w[i] + h * k3[i]));
            w = std::array::from_fn(|i| {
                w[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        out.push(w);
    }
    out
}
