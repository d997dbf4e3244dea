//! Attitude kinematics in Euler parameters ε1..ε4 (ε4 the scalar part).
//!
//! Roth & Kane 1976, (47) and (48); EQUATIONS.md, "Attitude kinematics". C_ij = n_i · b_j,
//! so a vector's N-components are C times its b-components. At t = 0, ε = (0, 0, 0, 1).

use crate::jet::Vec3;
use crate::scalar::Real;
use nalgebra::{Matrix3, Vector3};

/// C from Euler parameters, (47) (over `f64`, or a dual number for Jacobians).
pub fn direction_cosines<T: Real>(e: &[T; 4]) -> Matrix3<T> {
    let [e1, e2, e3, e4] = *e;
    let (one, two) = (T::from(1.0), T::from(2.0));
    Matrix3::new(
        one - two * (e2 * e2 + e3 * e3),
        two * (e1 * e2 - e3 * e4),
        two * (e3 * e1 + e2 * e4),
        two * (e1 * e2 + e3 * e4),
        one - two * (e3 * e3 + e1 * e1),
        two * (e2 * e3 - e1 * e4),
        two * (e3 * e1 - e2 * e4),
        two * (e2 * e3 + e1 * e4),
        one - two * (e1 * e1 + e2 * e2),
    )
}

/// Cᵀ v, the b-components of a vector whose N-components are `v_n`, without forming C:
/// with ε = (ε1, ε2, ε3) and t = ε × v, (47) gives C v = v + 2 ε4 t + 2 ε × t, so
/// Cᵀ v = v − 2 ε4 t + 2 ε × t (the same entries as [`direction_cosines`] for any ε,
/// unit or not; 27 operations against 51 for C and the product).
#[inline]
pub fn n_to_b<T: Real>(e: &[T; 4], v_n: &Vector3<T>) -> Vector3<T> {
    let (eps, two) = (Vector3::new(e[0], e[1], e[2]), T::from(2.0));
    let t = eps.cross(v_n);
    let u = eps.cross(&t);
    Vector3::new(
        v_n[0] + two * (u[0] - e[3] * t[0]),
        v_n[1] + two * (u[1] - e[3] * t[1]),
        v_n[2] + two * (u[2] - e[3] * t[2]),
    )
}

/// ε̇ from ε and ω (b-components), (48) (over `f64`, or a dual number for Jacobians).
pub fn euler_parameter_rates<T: Real>(e: &[T; 4], w: &Vector3<T>) -> [T; 4] {
    let [e1, e2, e3, e4] = *e;
    let (w1, w2, w3) = (w[0], w[1], w[2]);
    let half = T::from(0.5);
    [
        half * (w1 * e4 - w2 * e3 + w3 * e2),
        half * (w1 * e3 + w2 * e4 - w3 * e1),
        half * (-w1 * e2 + w2 * e1 + w3 * e4),
        half * (-w1 * e1 - w2 * e2 - w3 * e3),
    ]
}

/// Angle between b1 and a vector given by its b-components, degrees; 0 for the zero
/// vector, which has no direction (H = 0: nothing turns; the summary says so).
///
/// Exact for vectors of any size that double precision holds: `hypot` neither underflows
/// (|H| ≈ 1e-200 N m s) nor overflows, and atan2 of the transverse and axial parts is
/// accurate at small and large angles alike.
pub fn angle_from_b1_deg(v_b: &Vec3) -> f64 {
    if v_b.iter().all(|x| *x == 0.0) {
        return 0.0;
    }
    v_b[1].hypot(v_b[2]).atan2(v_b[0]).to_degrees()
}

/// |v| without the underflow or overflow of the sum of squares: |H| of a system turning at
/// 1e-200 rad/s is about 1e-197 N m s, not 0.
pub fn magnitude(v: &Vec3) -> f64 {
    let scale = v.amax();
    if scale == 0.0 || !scale.is_finite() {
        return v.norm();
    }
    scale * (v / scale).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jet::Mat3;

    #[test]
    fn val_angle_and_magnitude_of_tiny_and_huge_vectors() {
        // The sum of squares underflowed: α was 0 and |H| 0 for |H| ≈ 1e-200 N m s.
        for scale in [1e-200, 1.0, 1e200] {
            let v = Vec3::new(1.0, 1.0, 0.0) * scale;
            assert!((angle_from_b1_deg(&v) - 45.0).abs() < 1e-12, "{scale}");
            assert!(
                (magnitude(&v) / scale - 2f64.sqrt()).abs() < 1e-15,
                "{scale}"
            );
        }
        assert_eq!(angle_from_b1_deg(&Vec3::zeros()), 0.0);
        assert_eq!(magnitude(&Vec3::zeros()), 0.0);
    }

    #[test]
    fn c_is_a_rotation_and_rates_follow_omega() {
        let e = [0.1, -0.2, 0.3, (1.0f64 - 0.14).sqrt()];
        let c = direction_cosines(&e);
        assert!((c * c.transpose() - Mat3::identity()).amax() < 1e-14);
        assert!((c.determinant() - 1.0).abs() < 1e-14);
        // Ċ = C [ω]× for C_ij = n_i·b_j; check by a finite difference of (48).
        let w = Vec3::new(0.3, -0.5, 0.7);
        let d = euler_parameter_rates(&e, &w);
        let h = 1e-6;
        let ep: [f64; 4] = std::array::from_fn(|i| e[i] + h * d[i]);
        let em: [f64; 4] = std::array::from_fn(|i| e[i] - h * d[i]);
        let cdot = (direction_cosines(&ep) - direction_cosines(&em)) / (2.0 * h);
        let expected = c * w.cross_matrix();
        assert!((cdot - expected).amax() < 1e-8);
    }

    #[test]
    fn n_to_b_is_c_transposed() {
        // A unit ε and one off the unit sphere (as integration leaves it): the same entries.
        let v = Vec3::new(1.5, -0.25, 3.0);
        for e in [
            [0.1, -0.2, 0.3, (1.0f64 - 0.14).sqrt()],
            [0.3, 0.5, -0.7, 0.9],
        ] {
            let by_c = direction_cosines(&e).transpose() * v;
            assert!((n_to_b(&e, &v) - by_c).amax() < 1e-14 * v.amax() * 4.0);
        }
    }

    #[test]
    fn angle_of_axes() {
        assert!((angle_from_b1_deg(&Vec3::new(1.0, 1.0, 0.0)) - 45.0).abs() < 1e-12);
        assert!((angle_from_b1_deg(&Vec3::new(0.0, 0.0, 2.0)) - 90.0).abs() < 1e-12);
    }
}
