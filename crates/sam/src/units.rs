//! Units and numbers as sam prints them for people: each internal coordinate's unit,
//! derived from the model (an angle if it turns a body, a length otherwise), and values
//! written with a fixed number of significant digits, in plain decimals where those read
//! better than powers of ten, never as `-0`.

use crate::model::System;

/// The unit of an internal coordinate q_r (SI, as the input is).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// A length, m (a particle's or a body's displacement).
    Metre,
    /// An angle, rad (a rotation of a body relative to B).
    Radian,
}

impl Unit {
    /// The unit's symbol: `m` or `rad`.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Radian => "rad",
        }
    }

    /// The symbol of the coordinate's rate: `m/s` or `rad/s`.
    pub fn rate_symbol(self) -> &'static str {
        match self {
            Unit::Metre => "m/s",
            Unit::Radian => "rad/s",
        }
    }
}

/// The unit of each coordinate of `system`, in order.
///
/// q_r is an angle if some body's partial angular velocity ω^R_{,r} at q = 0 is nonzero (q_r
/// turns that body relative to B: β^R depends on it), and a length otherwise (q_r then
/// moves mass centres only, g^R depends on it). The input is SI, so these are rad and m.
pub fn coordinate_units(system: &System) -> Vec<Unit> {
    let n = system.n();
    let mut turns = vec![false; n];
    for (_, _, jet) in system.jets_at_rest() {
        for (a, &r) in jet.deps.iter().enumerate() {
            // ω_{,r} is rad per unit of q_r: 1 for a rotation angle, 0 for a translation.
            if jet.omega_r.get(a).is_some_and(|w| w.norm() > 1e-12) {
                turns[r] = true;
            }
        }
    }
    // An appendage's slope coordinates are angles though its mass points do not turn.
    for a in system.appendages() {
        for (k, &angle) in a.angles.iter().enumerate() {
            turns[a.offset + k] |= angle;
        }
    }
    turns
        .into_iter()
        .map(|t| if t { Unit::Radian } else { Unit::Metre })
        .collect()
}

/// `x` with `sig` significant digits: plain decimals for 1e-4 ≤ |x| < 1e7, otherwise
/// scientific (`1.234568e-7`); trailing zeros dropped (`1500`, not `1.500000e3`), zero
/// written `0` (never `-0`), and non-finite values as Rust writes them (`NaN`, `inf`).
pub fn num(x: f64, sig: usize) -> String {
    let sig = sig.max(1);
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".into();
    }
    let text = if (1e-4..1e7).contains(&x.abs()) {
        // Digits before the point: floor(log10 |x|) + 1 (may be ≤ 0 for |x| < 1).
        let magnitude = x.abs().log10().floor() as i64 + 1;
        let decimals = (sig as i64 - magnitude).max(0) as usize;
        trim_zeros(format!("{x:.decimals$}"))
    } else {
        let s = format!("{x:.*e}", sig - 1);
        match s.split_once('e') {
            Some((mantissa, exp)) => format!("{}e{exp}", trim_zeros(mantissa.to_string())),
            None => s,
        }
    };
    no_negative_zero(text)
}

/// Three figures with 7 significant digits each, comma-separated: `1400, 700, 1100`.
pub fn nums(x: &[f64; 3]) -> String {
    x.map(|v| num(v, 7)).join(", ")
}

/// A component of a unit vector: 6 decimals, round-off below 1e-9 shown as `0` (never
/// `-0.000000`).
pub fn component(x: f64) -> String {
    num(if x.abs() < 1e-9 { 0.0 } else { x }, 6)
}

/// `x` with 7 significant digits and its unit: `0.3049244 m`.
pub fn with_unit(x: f64, unit: &str) -> String {
    format!("{} {unit}", num(x, 7))
}

/// A relative drift or other small figure: 3 significant digits, scientific below 0.01
/// (`1.02e-4`, where plain decimals would hide the magnitude among zeros).
pub fn small(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-2 {
        no_negative_zero(match format!("{x:.2e}").split_once('e') {
            Some((mantissa, exp)) => format!("{}e{exp}", trim_zeros(mantissa.to_string())),
            None => x.to_string(),
        })
    } else {
        num(x, 3)
    }
}

/// `x` as a person writes it, with every digit it carries (the shortest text that reads
/// back as `x`): plain decimals for 1e-4 ≤ |x| < 1e7 (`0.5`, `-2000`), otherwise a power
/// of ten (`-1e-9`, `1.5e12`); for echoing a value given on the command line or in a
/// file, which [`num`] would round.
pub fn written(x: f64) -> String {
    if !x.is_finite() || x == 0.0 || (1e-4..1e7).contains(&x.abs()) {
        return no_negative_zero(x.to_string());
    }
    format!("{x:e}")
}

/// `1 point`, `3 points`: a count and its noun, `one` or `many` as the count asks.
pub fn count(n: u64, one: &str, many: &str) -> String {
    match n {
        1 => format!("1 {one}"),
        k => format!("{k} {many}"),
    }
}

/// `is` for one, `are` for any other count.
pub fn is_are(n: u64) -> &'static str {
    if n == 1 {
        "is"
    } else {
        "are"
    }
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `-0`, `-0.000` and the like, which rounding makes of tiny negative numbers, become `0`.
fn no_negative_zero(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.parse::<f64>() == Ok(0.0) => rest.to_string(),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_decimals_where_they_read_better() {
        assert_eq!(num(0.304924412, 7), "0.3049244");
        assert_eq!(num(1500.0, 7), "1500");
        assert_eq!(num(5274.824, 7), "5274.824");
        assert_eq!(num(13.855810, 7), "13.85581");
        assert_eq!(num(-2.5, 7), "-2.5");
        assert_eq!(num(2000.0, 7), "2000");
    }

    #[test]
    fn scientific_for_the_tiny_and_the_huge() {
        assert_eq!(num(1.2345678e-9, 3), "1.23e-9");
        assert_eq!(num(-4.0e-12, 3), "-4e-12");
        assert_eq!(num(3.0e9, 7), "3e9");
        assert_eq!(small(1.0234e-4), "1.02e-4");
        assert_eq!(small(0.25), "0.25");
    }

    #[test]
    fn a_coordinate_that_turns_a_body_is_an_angle_one_that_moves_it_a_length() {
        let units = |text: &str, file: &str| {
            coordinate_units(&System::from_toml_str(text, file).expect("a valid example"))
        };
        let both = include_str!("../../../examples/two_dampers_and_panel.toml");
        assert_eq!(
            units(both, "two_dampers_and_panel.toml"),
            [Unit::Metre, Unit::Metre, Unit::Radian]
        );
        // The constants form gives ω̃_{,r} directly: the same answer.
        let constants = crate::problems::NUTATION_DAMPER_CONSTANTS;
        assert_eq!(
            units(constants, "nutation_damper_constants.toml"),
            [Unit::Metre]
        );
        let panel = include_str!("../../../examples/hinged_panel.toml");
        assert_eq!(units(panel, "hinged_panel.toml"), [Unit::Radian]);
    }

    #[test]
    fn values_echoed_as_written() {
        assert_eq!(written(0.5), "0.5");
        assert_eq!(written(-1e-9), "-1e-9");
        assert_eq!(written(1e-20), "1e-20");
        assert_eq!(written(-2000.0), "-2000");
        assert_eq!(written(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(written(1.5e12), "1.5e12");
        assert_eq!(written(f64::INFINITY), "inf");
        assert_eq!(written(-0.0), "0");
        assert_eq!(count(1, "point", "points"), "1 point");
        assert_eq!(count(0, "point", "points"), "0 points");
    }

    #[test]
    fn never_negative_zero() {
        assert_eq!(num(0.0, 7), "0");
        assert_eq!(num(-0.0, 7), "0");
        assert_eq!(num(-1e-300, 7), "-1e-300");
        // Rounding a tiny negative number to plain decimals must not leave a sign.
        assert_eq!(no_negative_zero("-0.000000".into()), "0.000000");
        assert_eq!(with_unit(-0.0, "kg"), "0 kg");
    }
}
