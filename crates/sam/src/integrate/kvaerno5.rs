//! Kværnø's ESDIRK 5(4): a seven-stage singly diagonally implicit Runge–Kutta method with
//! an explicit first stage, of order 5 with an embedded order-4 solution, stiffly accurate
//! (A. Kværnø, "Singly diagonally implicit Runge–Kutta methods with an explicit first
//! stage", BIT 44 (2004) 489–502, the 5(4) method with γ = 0.26). The coefficients are those
//! OrdinaryDiffEq.jl (`Kvaerno5Tableau`, sdirk_tableaus.jl) and diffrax (`_kvaerno5.py`)
//! print, digit for digit; `val_kvaerno5_order_conditions` proves them: every row sums to its
//! c, the order-5 weights satisfy all 17 Runge–Kutta order conditions up to order 5 and the
//! embedded weights the 8 up to order 4 (and not all of order 5), to round-off.
//!
//! Both solutions are stage values: the order-5 one is the seventh stage (b = the last row
//! of A, stiffly accurate), the order-4 one the sixth (c₆ = 1). The order-5 method is A- and
//! L-stable (R(∞) = 0); the embedded one is A-stable only (R̂(∞) = −0.748), so on modes far
//! stiffer than the step the raw estimate y − ŷ does not vanish. diffsol filters it through
//! the Newton matrix, (I − hγJ)⁻¹(y − ŷ) (Shampine's filter), which scales such a mode's
//! part down by 1/|hγλ|, so that a stiff structural mode that is barely excited does not set
//! the step.
//!
//! Against ESDIRK34 (order 3) it spends seven stages a step instead of four, but at the
//! tight tolerances sam's α contract asks for it takes far fewer steps (figures in
//! [`super::bdf`]).

use diffsol::{Tableau, TableauMat, TableauVec};

/// γ, the diagonal of every implicit stage.
const GAMMA: f64 = 0.26;

/// The lower triangle of A below the diagonal, row by row (stage 2 to 7).
const A: [&[f64]; 6] = [
    &[GAMMA],
    &[0.13, 0.840_333_209_967_908_1],
    &[
        0.223_719_614_783_205_05,
        0.476_755_323_197_997,
        -0.064_708_953_631_126_15,
    ],
    &[
        0.166_485_643_232_483_2,
        0.104_500_188_415_917_2,
        0.036_314_822_720_987_15,
        -0.130_907_044_510_739_98,
    ],
    &[
        0.138_556_402_312_682_24,
        0.0,
        -0.042_453_372_017_520_43,
        0.024_466_578_980_031_41,
        0.619_430_390_724_806_8,
    ],
    &[
        0.136_597_511_776_402_9,
        0.0,
        -0.054_969_087_965_383_76,
        -0.041_186_267_283_210_46,
        0.629_933_048_990_164,
        0.069_624_794_482_027_28,
    ],
];

/// Stages.
pub(crate) const STAGES: usize = 7;

/// The Butcher matrix, a[i][j] the weight of stage j in stage i.
pub(crate) fn butcher() -> [[f64; STAGES]; STAGES] {
    let mut a = [[0.0; STAGES]; STAGES];
    for (i, row) in A.iter().enumerate() {
        a[i + 1][..row.len()].copy_from_slice(row);
        a[i + 1][i + 1] = GAMMA;
    }
    a
}

/// The weights of the order-5 solution b (the last row of A) and of the order-4 one b̂ (the
/// sixth row).
pub(crate) fn weights() -> ([f64; STAGES], [f64; STAGES]) {
    let a = butcher();
    (a[STAGES - 1], a[STAGES - 2])
}

/// The stage times c_i = Σ_j a_ij. The last two are exactly 1 in floating point (diffsol
/// refuses a stiffly accurate tableau whose last c is not 1).
pub(crate) fn nodes() -> [f64; STAGES] {
    butcher().map(|row| row.iter().sum())
}

/// The tableau in diffsol's form: A column-major, b, c and d = b − b̂. diffsol's error
/// estimate is Σ_i d_i·h·k_i = y − ŷ (`RungeKutta::error_norm`: the stage increments h·k_i
/// weighted by d), filtered by (I − hγJ)⁻¹. `order` is 4, the order of the embedded
/// solution: diffsol's PI controller scales steps by err^(−1/(order + 1)) and the estimate,
/// the order-4 solution's local error, is O(h⁵).
pub(crate) fn tableau() -> Tableau<f64> {
    let a = butcher();
    let (b, b_hat) = weights();
    let column_major: Vec<f64> = (0..STAGES)
        .flat_map(|j| (0..STAGES).map(move |i| a[i][j]))
        .collect();
    let c = nodes();
    let d: Vec<f64> = b.iter().zip(&b_hat).map(|(x, y)| x - y).collect();
    Tableau::new(
        TableauMat::from_slice(STAGES, STAGES, &column_major),
        TableauVec::from_slice(&b),
        TableauVec::from_slice(&c),
        TableauVec::from_slice(&d),
        4,
        None,
    )
}

#[cfg(test)]
mod tests {
    use super::{butcher, nodes, tableau, weights, GAMMA, STAGES};
    use nalgebra::Complex;

    type Vector = [f64; STAGES];

    /// A·v.
    fn times(a: &[Vector; STAGES], v: &Vector) -> Vector {
        a.map(|row| row.iter().zip(v).map(|(x, y)| x * y).sum())
    }

    /// The elementwise product u·v.
    fn product(u: &Vector, v: &Vector) -> Vector {
        std::array::from_fn(|i| u[i] * v[i])
    }

    /// bᵀv.
    fn dot(b: &Vector, v: &Vector) -> f64 {
        b.iter().zip(v).map(|(x, y)| x * y).sum()
    }

    /// The Runge–Kutta order conditions up to `order` (Butcher; Hairer, Nørsett & Wanner,
    /// *Solving ODEs I*, Table II.2.2): for each rooted tree, its elementary weight bᵀΦ and
    /// 1/γ(tree), with c = A·1 (1, 2, 4 and 8 trees of orders 1–4, 17 in all up to order 5).
    fn conditions(b: &Vector, order: usize) -> Vec<(&'static str, f64, f64)> {
        let a = butcher();
        let one = [1.0; STAGES];
        let c = times(&a, &one);
        let c2 = product(&c, &c);
        let c3 = product(&c2, &c);
        let ac = times(&a, &c);
        let ac2 = times(&a, &c2);
        let aac = times(&a, &ac);
        let all = [
            (1, "Σb", dot(b, &one), 1.0),
            (2, "Σbc", dot(b, &c), 1.0 / 2.0),
            (3, "Σbc²", dot(b, &c2), 1.0 / 3.0),
            (3, "ΣbAc", dot(b, &ac), 1.0 / 6.0),
            (4, "Σbc³", dot(b, &c3), 1.0 / 4.0),
            (4, "Σb·c·Ac", dot(b, &product(&c, &ac)), 1.0 / 8.0),
            (4, "ΣbAc²", dot(b, &ac2), 1.0 / 12.0),
            (4, "ΣbAAc", dot(b, &aac), 1.0 / 24.0),
            (5, "Σbc⁴", dot(b, &product(&c3, &c)), 1.0 / 5.0),
            (5, "Σb·c²·Ac", dot(b, &product(&c2, &ac)), 1.0 / 10.0),
            (5, "Σb·c·Ac²", dot(b, &product(&c, &ac2)), 1.0 / 15.0),
            (5, "Σb·c·AAc", dot(b, &product(&c, &aac)), 1.0 / 30.0),
            (5, "Σb(Ac)²", dot(b, &product(&ac, &ac)), 1.0 / 20.0),
            (5, "ΣbAc³", dot(b, &times(&a, &c3)), 1.0 / 20.0),
            (
                5,
                "ΣbA(c·Ac)",
                dot(b, &times(&a, &product(&c, &ac))),
                1.0 / 40.0,
            ),
            (5, "ΣbAAc²", dot(b, &times(&a, &ac2)), 1.0 / 60.0),
            (5, "ΣbAAAc", dot(b, &times(&a, &aac)), 1.0 / 120.0),
        ];
        all.into_iter()
            .filter(|&(p, ..)| p <= order)
            .map(|(_, name, weight, exact)| (name, weight, exact))
            .collect()
    }

    /// R(z) = 1 + z bᵀ(I − zA)⁻¹1, the stability function of the method with weights `b`
    /// (A lower triangular: forward substitution).
    fn stability(z: Complex<f64>, b: &Vector) -> Complex<f64> {
        let a = butcher();
        let mut y = [Complex::new(0.0, 0.0); STAGES];
        for i in 0..STAGES {
            let known: Complex<f64> = (0..i).map(|j| y[j] * a[i][j]).sum();
            y[i] = (Complex::new(1.0, 0.0) + z * known) / (Complex::new(1.0, 0.0) - z * a[i][i]);
        }
        Complex::new(1.0, 0.0) + z * (0..STAGES).map(|j| y[j] * b[j]).sum::<Complex<f64>>()
    }

    /// The stage values at z → −∞ (R(∞) of a stiffly accurate method is its last stage's):
    /// Y₁ = 1 (explicit stage) and, for i ≥ 2, (1 − zγ)Y_i = 1 + z Σ_{j<i} a_ij Y_j gives
    /// Y_i = −Σ_{j<i} a_ij Y_j / γ in the limit.
    fn stages_at_infinity() -> Vector {
        let a = butcher();
        let mut y = [0.0; STAGES];
        y[0] = 1.0;
        for i in 1..STAGES {
            y[i] = -(0..i).map(|j| a[i][j] * y[j]).sum::<f64>() / a[i][i];
        }
        y
    }

    /// The tableau is the one Kværnø published (BIT 44, 2004, the 5(4) pair with γ = 0.26,
    /// as OrdinaryDiffEq.jl and diffrax print it): checked against the order conditions, not
    /// against another copy of the digits. Row sums give c, with c₁ = 0 and c₆ = c₇ = 1
    /// exactly; b satisfies all 17 conditions up to order 5, b̂ the 8 up to order 4 and
    /// fails order 5 (so y − ŷ is a true O(h⁵) estimate); b is the last row of A (stiffly
    /// accurate), R(∞) = 0 (L-stable) and |R(iy)| ≤ 1 on the imaginary axis with the only
    /// pole at 1/γ > 0 (A-stable); the embedded method is A-stable with R̂(∞) = −0.748.
    /// The tableau handed to diffsol has these a, b, c and d = b − b̂.
    #[test]
    fn val_kvaerno5_order_conditions() {
        let (a, c) = (butcher(), nodes());
        let (b, b_hat) = weights();
        assert_eq!(
            (c[0], c[STAGES - 2], c[STAGES - 1]),
            (0.0, 1.0, 1.0),
            "{c:?}"
        );
        for (i, row) in a.iter().enumerate() {
            assert!(
                row[i + 1..].iter().all(|&x| x == 0.0),
                "A not lower triangular"
            );
            assert_eq!(
                row[i],
                if i == 0 { 0.0 } else { GAMMA },
                "diagonal of row {i}"
            );
        }
        assert_eq!(b, a[STAGES - 1], "stiffly accurate");
        for (name, weights, order) in [("b", &b, 5), ("b̂", &b_hat, 4)] {
            let list = conditions(weights, order);
            assert_eq!(list.len(), if order == 5 { 17 } else { 8 });
            for (condition, weight, exact) in list {
                assert!(
                    (weight - exact).abs() < 1e-15,
                    "{name}: {condition} = {weight}, not {exact}"
                );
            }
        }
        let missed = conditions(&b_hat, 5)
            .into_iter()
            .map(|(_, weight, exact)| (weight - exact).abs())
            .fold(0.0, f64::max);
        assert!(missed > 1e-4, "b̂ is of order 5 ({missed:e})");

        let at_infinity = stages_at_infinity();
        assert!(
            at_infinity[STAGES - 1].abs() < 1e-14,
            "R(∞) = {at_infinity:?}"
        );
        assert!(
            (at_infinity[STAGES - 2] + 0.748_298).abs() < 1e-6,
            "R̂(∞) {at_infinity:?}"
        );
        // Far along the negative axis R tends to 0 (and R̂ to −0.748) as the limit says
        // (both approach it like 1/|z|).
        let far = Complex::new(-1e8, 0.0);
        assert!(stability(far, &b).norm() < 1e-6);
        assert!((stability(far, &b_hat) - at_infinity[STAGES - 2]).norm() < 1e-6);
        for k in 0..=600 {
            let y = 10f64.powf(-3.0 + 9.0 * f64::from(k) / 600.0);
            for w in [&b, &b_hat] {
                let r = stability(Complex::new(0.0, y), w).norm();
                assert!(r <= 1.0 + 1e-12, "|R(i·{y})| = {r}");
            }
        }

        let t = tableau();
        assert_eq!(t.order(), 4);
        for i in 0..STAGES {
            assert_eq!((t.b()[i], t.c()[i]), (b[i], c[i]));
            assert_eq!(t.d()[i], b[i] - b_hat[i]);
            for j in 0..STAGES {
                assert_eq!(t.a(i, j), a[i][j], "a({i}, {j})");
            }
        }
    }

    /// One step of the method with weights `b` on y' = f(t, y) (scalar, non-stiff: each
    /// implicit stage by fixed-point iteration to round-off).
    fn step(f: &dyn Fn(f64, f64) -> f64, t: f64, y: f64, h: f64, b: &Vector) -> f64 {
        let (a, c) = (butcher(), nodes());
        let mut k = [0.0; STAGES];
        for i in 0..STAGES {
            let known: f64 = (0..i).map(|j| a[i][j] * k[j]).sum();
            let mut ki = f(t + c[i] * h, y + h * known);
            for _ in 0..100 {
                ki = f(t + c[i] * h, y + h * (known + a[i][i] * ki));
            }
            k[i] = ki;
        }
        y + h * dot(b, &k)
    }

    /// y(1) of y' = y cos t + t, y(0) = 1 (non-autonomous: its error expansion exercises
    /// every elementary differential) by `steps` equal steps with weights `b`.
    fn solve(steps: u32, b: &Vector) -> f64 {
        let f = |t: f64, y: f64| y * t.cos() + t;
        let h = 1.0 / f64::from(steps);
        (0..steps).fold(1.0, |y, i| step(&f, f64::from(i) * h, y, h, b))
    }

    /// The orders in practice: halving the step divides the global error by about 2⁵ (b) and
    /// 2⁴ (b̂), against 2048 steps of b. The steps must be fine enough for the leading term
    /// to dominate: from 8 to 16 steps the embedded solution's errors (3.8e-8, 1.0e-8) give
    /// an observed order of 1.9 (its error terms of orders 4 and 5 nearly cancel at h = 1/8),
    /// from 32 to 64 steps 3.8 (measured).
    #[test]
    fn val_kvaerno5_observed_orders() {
        let (b, b_hat) = weights();
        let reference = solve(2048, &b);
        for (name, w, coarse_steps, order) in [("b", &b, 16, 5.0), ("b̂", &b_hat, 32, 4.0)] {
            let coarse = (solve(coarse_steps, w) - reference).abs();
            let fine = (solve(2 * coarse_steps, w) - reference).abs();
            let observed = (coarse / fine).log2();
            assert!(
                (observed - order).abs() < 0.3,
                "{name}: observed order {observed} ({coarse:e} → {fine:e})"
            );
        }
    }
}
