//! `mass.rs` writes the derivatives of I(q), h_u(q) and M_ur(q) out by the product rule.
//! This test checks them against central finite differences of the undifferentiated
//! quantities, on the shipped example with a hinged panel (a body that rotates with its
//! coordinate) and two sliding dampers, at a configuration away from q = 0.

mod common;
use common::{example, system};
use sam::mass::{MassProperties, Needs};

const ALL: Needs = Needs {
    inertia_rs: true,
    m_s: true,
};

/// Largest |a − b| over 3×3 matrices and vectors, scaled by `scale`.
fn close(a: f64, b: f64, scale: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-6 * scale,
        "{what}: product rule {a:.9e}, finite difference {b:.9e}"
    );
}

#[test]
fn val_mass_derivatives_match_finite_differences() {
    let s = system(&example("two_dampers_and_panel.toml"));
    let n = s.n();
    assert!(n >= 3, "the example should move several bodies");
    let q: Vec<f64> = (0..n).map(|r| 0.05 + 0.03 * r as f64).collect();
    let at = |q: &[f64]| s.mass_properties(q, ALL);
    let mp = at(&q);
    let h = 1e-5;
    let shifted = |r: usize, d: f64| -> MassProperties {
        let mut x = q.clone();
        x[r] += d;
        at(&x)
    };
    let scale = mp.inertia.amax().max(1.0);
    for s_ in 0..n {
        let (p, m) = (shifted(s_, h), shifted(s_, -h));
        let fd = |f: &dyn Fn(&MassProperties) -> f64| (f(&p) - f(&m)) / (2.0 * h);
        for i in 0..3 {
            for j in 0..3 {
                // I_{,s}
                close(
                    mp.inertia_r[s_][(i, j)],
                    fd(&|x| x.inertia[(i, j)]),
                    scale,
                    &format!("I_,{s_} [{i}][{j}]"),
                );
                // I_{,rs} = ∂(I_{,r})/∂q_s
                for r in 0..n {
                    close(
                        mp.inertia_rs[r][s_][(i, j)],
                        fd(&|x| x.inertia_r[r][(i, j)]),
                        scale,
                        &format!("I_,{r}{s_} [{i}][{j}]"),
                    );
                }
            }
        }
        for u in 0..n {
            for i in 0..3 {
                // h_{u,s}
                close(
                    mp.h_ur[u][s_][i],
                    fd(&|x| x.h[u][i]),
                    scale,
                    &format!("h_{u},{s_} [{i}]"),
                );
            }
            for r in 0..n {
                // M_{ur,s}
                close(
                    mp.m_s[s_][(u, r)],
                    fd(&|x| x.m[(u, r)]),
                    scale,
                    &format!("M_{u}{r},{s_}"),
                );
            }
        }
    }
    // Not a vacuous check: the panel's rotation makes these derivatives nonzero.
    assert!(mp.inertia_r.iter().any(|a| a.amax() > 1e-3 * scale));
    assert!(mp.m_s.iter().any(|a| a.amax() > 1e-6));
}

#[test]
fn val_convective_terms_equal_the_contracted_m_ur_s() {
    // κ_u = Σ_{r,s} (M_ur,s − ½ M_rs,u) q̇_r q̇_s, formed body by body without M_ur,s, against
    // the same sum over the materialized M_ur,s (itself checked against finite differences
    // above), on a hinged panel with two sliding dampers (rotational and translational
    // terms) and on two lumped booms (foreshortening: g_,rs ≠ 0).
    for file in ["two_dampers_and_panel.toml", "spinning_booms.toml"] {
        let s = system(&example(file));
        let n = s.n();
        let q: Vec<f64> = (0..n).map(|r| 0.05 + 0.03 * (r as f64).sin()).collect();
        let qd: Vec<f64> = (0..n).map(|r| 0.2 - 0.07 * (r as f64).cos()).collect();
        let mp = s.mass_properties(&q, ALL);
        let kappa = sam::mass::convective(n, &s.jets(&q), &qd);
        let mut scale: f64 = 0.0;
        let mut worst: f64 = 0.0;
        for (u, k) in kappa.iter().enumerate() {
            let mut full = 0.0;
            for r in 0..n {
                for t in 0..n {
                    full += (mp.m_s[t][(u, r)] - 0.5 * mp.m_s[u][(r, t)]) * qd[r] * qd[t];
                }
            }
            scale = scale.max(full.abs());
            worst = worst.max((full - k).abs());
        }
        assert!(
            scale > 0.0,
            "{file}: the test must exercise the velocity terms"
        );
        assert!(
            worst <= 1e-12 * scale,
            "{file}: κ differs by {worst:e} (scale {scale:e})"
        );
    }
}
