//! A hand-written right-hand side of the paper's example (examples/nutation_damper.toml),
//! the yardstick of the small-system benchmark: what a careful engineer would code by hand
//! for this one spacecraft, with the same DOP853 and tolerances as sam.
//!
//! The same equations as sam's linear model, (46)–(54) of Roth & Kane 1976, worked out by
//! hand for this system (box W with a particle P of mass m_P sliding along w1 through
//! a·w2; μ_r = m_W m_P / (m_W + m_P) is the reduced mass, x the coordinate):
//!
//! ```text
//! Ĩ = J_W + μ_r a² diag(1, 0, 1)     A = Ĩ_{,x}: A_12 = A_21 = −μ_r a     Ĩ_{,xx} = 2 μ_r diag(0, 1, 1)
//! h̃ = (0, 0, −μ_r a), h̃_{,x} = 0     M̃ = μ_r     U = μ_r − μ_r² a² / I_3             (49)
//! ω = ω⁰ − Ĩ⁻¹ (A ω⁰ x + h̃ ẋ)                                                         (46)
//! X = −μ  (the two rank-one terms of (50) cancel for n = 1)                           (50)
//! Y = μ_r (ω⁰_2² + ω⁰_3²) − μ_r² a² (ω⁰_1²/I_2 + ω⁰_2²/I_1) − σ                      (51)
//! Z = μ_r a η̇_3 / I_3 − μ_r a ω⁰_1 ω⁰_2                                               (52)
//! U ẍ = X ẋ + Y x + Z                                                                (54)
//! ```
//!
//! with η = Cᵀ H (H fixed in N by the initial state), ω⁰ = Ĩ⁻¹ η, η̇ = η × ω, and the
//! Euler-parameter rates (48). Attitude kinematics are written out here too, so nothing
//! of sam is used but the integrator crate both share.

use nalgebra::{SVector, Vector3};
use ode_solvers::dop853::Dop853;
use ode_solvers::dop_shared::OutputType;
use ode_solvers::System as OdeSystem;

type State = SVector<f64, 6>;

/// The example's constants (Table 1 of the paper, as in the shipped file).
#[derive(Debug, Clone, Copy)]
pub struct NutationDamper {
    i: [f64; 3],
    mu_r_a: f64,
    mu_r: f64,
    u: f64,
    sigma: f64,
    damping: f64,
    h_n: Vector3<f64>,
}

impl NutationDamper {
    /// The paper's example with ω(0) = (1, 0.1, 0) rad/s, x = ẋ = 0.
    pub fn paper() -> Self {
        let (m_w, m_p) = (5274.824, 52.748);
        let (l1, l2, l3, a) = (2.0f64, 0.948f64, 1.008f64, 1.0f64);
        let mu_r = m_w * m_p / (m_w + m_p);
        let i = [
            m_w * (l2 * l2 + l3 * l3) / 12.0 + mu_r * a * a,
            m_w * (l3 * l3 + l1 * l1) / 12.0,
            m_w * (l1 * l1 + l2 * l2) / 12.0 + mu_r * a * a,
        ];
        let w0 = Vector3::new(1.0, 0.1, 0.0);
        NutationDamper {
            i,
            mu_r_a: mu_r * a,
            mu_r,
            u: mu_r - mu_r * mu_r * a * a / i[2], // (49)
            sigma: 52.748,
            damping: 105.496,
            h_n: Vector3::new(i[0] * w0[0], i[1] * w0[1], i[2] * w0[2]),
        }
    }

    /// η = Cᵀ H from the Euler parameters.
    fn eta(&self, e: &[f64]) -> Vector3<f64> {
        let (e1, e2, e3, e4) = (e[0], e[1], e[2], e[3]);
        let h = &self.h_n;
        // Rows of Cᵀ are the columns of C (C maps b- to N-components).
        let c11 = 1.0 - 2.0 * (e2 * e2 + e3 * e3);
        let c12 = 2.0 * (e1 * e2 - e3 * e4);
        let c13 = 2.0 * (e3 * e1 + e2 * e4);
        let c21 = 2.0 * (e1 * e2 + e3 * e4);
        let c22 = 1.0 - 2.0 * (e3 * e3 + e1 * e1);
        let c23 = 2.0 * (e2 * e3 - e1 * e4);
        let c31 = 2.0 * (e3 * e1 - e2 * e4);
        let c32 = 2.0 * (e2 * e3 + e1 * e4);
        let c33 = 1.0 - 2.0 * (e1 * e1 + e2 * e2);
        Vector3::new(
            c11 * h[0] + c21 * h[1] + c31 * h[2],
            c12 * h[0] + c22 * h[1] + c32 * h[2],
            c13 * h[0] + c23 * h[1] + c33 * h[2],
        )
    }

    /// ω⁰ and ω from (46).
    fn omega(&self, eta: &Vector3<f64>, x: f64, xd: f64) -> (Vector3<f64>, Vector3<f64>) {
        let i = &self.i;
        let w0 = Vector3::new(eta[0] / i[0], eta[1] / i[1], eta[2] / i[2]);
        // A ω⁰ x + h̃ ẋ, then Ĩ⁻¹.
        let c = Vector3::new(
            -self.mu_r_a * w0[1] * x,
            -self.mu_r_a * w0[0] * x,
            -self.mu_r_a * xd,
        );
        (
            w0,
            Vector3::new(
                w0[0] - c[0] / i[0],
                w0[1] - c[1] / i[1],
                w0[2] - c[2] / i[2],
            ),
        )
    }

    /// α, deg, from the state: the angle between b1 and H_lin = (Ĩ + A x) ω + h̃ ẋ, (39).
    pub fn alpha_deg(&self, y: &[f64]) -> f64 {
        let (x, xd) = (y[4], y[5]);
        let (_, w) = self.omega(&self.eta(y), x, xd);
        let i = &self.i;
        let h = Vector3::new(
            i[0] * w[0] - self.mu_r_a * x * w[1],
            i[1] * w[1] - self.mu_r_a * x * w[0],
            i[2] * w[2] - self.mu_r_a * xd,
        );
        (h[1] * h[1] + h[2] * h[2]).sqrt().atan2(h[0]).to_degrees()
    }
}

impl OdeSystem<f64, State> for NutationDamper {
    fn system(&self, _t: f64, y: &State, dy: &mut State) {
        let (x, xd) = (y[4], y[5]);
        let eta = self.eta(y.as_slice());
        let (w0, w) = self.omega(&eta, x, xd);
        let eta_dot = eta.cross(&w);
        let i = &self.i;
        let (mr, mra) = (self.mu_r, self.mu_r_a);
        let yy = mr * (w0[1] * w0[1] + w0[2] * w0[2])
            - mra * mra * (w0[0] * w0[0] / i[1] + w0[1] * w0[1] / i[0])
            - self.sigma; // (51)
        let z = mra * eta_dot[2] / i[2] - mra * w0[0] * w0[1]; // (52)
        let xdd = (-self.damping * xd + yy * x + z) / self.u; // (54)
        let (e1, e2, e3, e4) = (y[0], y[1], y[2], y[3]);
        let (w1, w2, w3) = (w[0], w[1], w[2]);
        dy[0] = 0.5 * (w1 * e4 - w2 * e3 + w3 * e2); // (48)
        dy[1] = 0.5 * (w1 * e3 + w2 * e4 - w3 * e1);
        dy[2] = 0.5 * (-w1 * e2 + w2 * e1 + w3 * e4);
        dy[3] = 0.5 * (-w1 * e1 - w2 * e2 - w3 * e3);
        dy[4] = xd;
        dy[5] = xdd;
    }
}

/// A whole run of the example by hand: DOP853 with sam's parameters over 0..`t_end_s`,
/// dense output every `dt_s`, α on every row.
pub fn whole_run(t_end_s: f64, dt_s: f64, rtol: f64, atol: f64) -> Vec<f64> {
    let sys = NutationDamper::paper();
    let y0 = State::from_column_slice(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    let x_end = t_end_s + 0.5 * dt_s;
    let mut solver = Dop853::from_param(
        sys,
        0.0,
        x_end,
        dt_s,
        y0,
        rtol,
        atol,
        0.9,
        0.0,
        0.333,
        6.0,
        x_end,
        0.0,
        u32::MAX,
        u32::MAX,
        OutputType::Dense,
    );
    solver.integrate().expect("the example integrates");
    let rows = (t_end_s / dt_s + 1e-9).floor() as usize + 1;
    solver
        .y_out()
        .iter()
        .take(rows)
        .map(|y| sys.alpha_deg(y.as_slice()))
        .collect()
}
