//! The output grid's times t_k = k·dt as a user reads them: for an interval written as a
//! short decimal, t_k is the double nearest the decimal number k·dt (dt = 0.1 s gives
//! t_24 = 2.4, where the floating-point product 24 × 0.1 is 2.4000000000000004), so the
//! tables' shortest round-trip numbers read `2.4`.
//!
//! dt's shortest round-trip decimal (`ryu`) is m / 10^d with an integer m; then
//! t_k = (k m) / 10^d, one correctly rounded division of two exact integers. Where that
//! cannot be exact (k m beyond 2⁵³ on the grid's last row, or 10^d beyond 10²²: dt = 1/3 s
//! written with 16 digits, say), every t_k is the product k·dt, as before. The time the
//! integrator reaches for row k differs from t_k by at most a unit of its last place.

/// The times of one output grid (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// dt, s.
    dt_s: f64,
    /// dt = units / scale exactly in decimal (None: t_k = k·dt).
    decimal: Option<(f64, f64)>,
}

/// Largest integer up to which every integer is a double.
const EXACT_INTEGERS: f64 = 9_007_199_254_740_992.0; // 2⁵³

impl Grid {
    /// The grid t_k for k = 0..=`last_row`, every `dt_s` seconds.
    pub fn new(dt_s: f64, last_row: usize) -> Grid {
        let decimal = decimal_parts(dt_s)
            .filter(|&(units, _)| units * last_row as f64 <= EXACT_INTEGERS)
            .map(|(units, d)| (units, pow10(d)));
        Grid { dt_s, decimal }
    }

    /// t_k, s.
    pub fn t_s(&self, k: usize) -> f64 {
        match self.decimal {
            Some((units, scale)) => (k as f64 * units) / scale,
            None => k as f64 * self.dt_s,
        }
    }
}

/// 10^d for 0 ≤ d ≤ 22, exactly (every product on the way is a power of ten a double holds);
/// beyond, rounded.
fn pow10(d: i32) -> f64 {
    (0..d).fold(1.0, |p, _| p * 10.0)
}

/// (m, d) with dt = m / 10^d, m a whole number below 2⁵³ and 0 ≤ d ≤ 22 (10^d exact), from
/// dt's shortest round-trip decimal; None if dt has no such form or is not positive.
fn decimal_parts(dt_s: f64) -> Option<(f64, i32)> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return None;
    }
    let mut buffer = ryu::Buffer::new();
    let text = buffer.format_finite(dt_s);
    let (mantissa, exponent) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().ok()?),
        None => (text, 0),
    };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let fraction = fraction.trim_end_matches('0');
    let digits: u64 = format!("{whole}{fraction}").parse().ok()?;
    // dt = digits × 10^(exponent − fraction digits).
    let d = i32::try_from(fraction.len()).ok()? - exponent;
    let (units, d) = if d < 0 {
        (digits as f64 * pow10(-d), 0)
    } else {
        (digits as f64, d)
    };
    (units <= EXACT_INTEGERS && d <= 22 && units.fract() == 0.0).then_some((units, d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regress_decimal_grid_times_read_as_written() {
        let g = Grid::new(0.1, 1000);
        assert_eq!(24.0 * 0.1, 2.4000000000000004, "the product this replaces");
        assert_eq!(g.t_s(24), 2.4);
        assert_eq!(g.t_s(1), 0.1);
        assert_eq!(g.t_s(0), 0.0);
        for k in 0..=1000 {
            // The double nearest k/10: the correctly rounded quotient.
            assert_eq!(g.t_s(k), k as f64 / 10.0);
            assert!(ryu::Buffer::new().format(g.t_s(k)).len() <= 6, "{k}");
        }
        assert_eq!(Grid::new(1e-4, 10).t_s(3), 3e-4);
        assert_eq!(Grid::new(2.5e-3, 10).t_s(7), 0.0175);
        assert_eq!(Grid::new(1.0, 2000).t_s(2000), 2000.0);
        assert_eq!(Grid::new(50.0, 10).t_s(3), 150.0);
    }

    #[test]
    fn regress_grid_without_short_decimal_is_the_product() {
        let third = 1.0 / 3.0;
        let g = Grid::new(third, 100);
        for k in [0, 1, 7, 100] {
            assert_eq!(g.t_s(k), k as f64 * third);
        }
        assert_eq!(decimal_parts(0.0), None);
        assert_eq!(decimal_parts(f64::NAN), None);
        assert_eq!(decimal_parts(0.25), Some((25.0, 2)));
        assert_eq!(decimal_parts(1e21), None, "10²¹ units: beyond 2⁵³");
    }
}
