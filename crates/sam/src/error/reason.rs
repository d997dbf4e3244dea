//! [`Reason`]: what is wrong with one field of the input, as a typed value with the
//! figures it names, and its message.

use crate::expr::ExprError;
use crate::input::Form;
use crate::integrate::SettingsError;
use crate::units::{component, num, nums};
use std::fmt;

/// A configuration q at which a check failed; `None` is q = 0.
fn at_q(q: &Option<Vec<f64>>) -> String {
    match q {
        None => String::new(),
        Some(q) => format!(" at q = {q:?}"),
    }
}

/// Longest name of a parameter, a coordinate or an appendage, characters (as for bodies:
/// the name heads a table column and is echoed in messages).
pub const MAX_NAME_CHARS: usize = 100;

/// The rule for names of parameters, coordinates and appendages (docs/input.md).
pub const NAME_RULE: &str = "a name starts with an ASCII letter (a-z, A-Z) or _ and goes on \
     with ASCII letters, digits 0-9 and _, is at most 100 characters long, and is not a \
     function of the expressions or pi";

/// `c` as a message shows it: a control character (a line break too) by its code point.
fn shown_char(c: char) -> String {
    if c.is_control() {
        format!("<U+{:04X}>", u32::from(c))
    } else {
        c.to_string()
    }
}

/// Longest title or date, characters.
pub const MAX_LABEL_CHARS: usize = 300;

/// Longest body name, characters.
pub const MAX_BODY_NAME_CHARS: usize = 100;

/// The rule for body names (docs/input.md): they label the body in the listing, the
/// messages and the report, one cell of a line each.
pub const BODY_NAME_RULE: &str = "a body's name is text of 1 to 100 characters, not blank, \
     without commas, double quotes or control characters (line breaks, tabs)";

/// Whether `name` follows [`BODY_NAME_RULE`].
pub fn is_usable_body_name(name: &str) -> bool {
    !name.trim().is_empty()
        && name.chars().count() <= MAX_BODY_NAME_CHARS
        && !name.chars().any(|c| c.is_control() || c == ',' || c == '"')
}

/// What makes `name` unusable as a parameter's, coordinate's or appendage's name, and the
/// rule ([`NAME_RULE`]).
pub fn unusable_name(name: &str) -> String {
    let shown = crate::error::escape_controls(&crate::expr::one_line(name, 40));
    let why = match name
        .chars()
        .enumerate()
        .find(|&(k, c)| !(c.is_ascii_alphabetic() || c == '_' || (k > 0 && c.is_ascii_digit())))
    {
        _ if name.is_empty() => "is empty".to_string(),
        _ if name.chars().count() > MAX_NAME_CHARS => {
            format!("`{shown}` is {} characters long", name.chars().count())
        }
        Some((0, c)) if c.is_ascii_digit() => format!("`{shown}` starts with a digit"),
        Some((_, c)) => format!("`{shown}` has the character `{}`", shown_char(c)),
        None => format!("`{shown}` is reserved by the expressions"),
    };
    format!("{why}; {NAME_RULE}")
}

/// A derivative for a message: plain decimals (up to 4 places, trailing zeros cut) between
/// 1e-3 and 1e6, powers of ten outside.
fn plain_number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        let s = format!("{x:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".to_string()
        } else {
            s.to_string()
        }
    } else {
        format!("{x:.3e}")
    }
}

fn triple(v: &[f64; 3]) -> String {
    format!("[{:.6}, {:.6}, {:.6}]", v[0], v[1], v[2])
}

/// What is wrong with one field of the input. Each message reads after the field's name.
#[derive(Debug, Clone, PartialEq)]
pub enum Reason {
    /// An expression does not parse or names something undefined.
    Expression {
        /// The text as written.
        text: String,
        /// The parser's error.
        error: Box<ExprError>,
    },
    /// A number that must be constant uses a coordinate.
    DependsOnCoordinates,
    /// A value is infinite or NaN.
    NotFinite {
        /// The value.
        value: f64,
    },
    /// A value that must be positive is not.
    NotPositive {
        /// The value.
        value: f64,
    },
    /// A list has the wrong number of entries.
    WrongLength {
        /// Entries needed.
        expected: usize,
        /// Entries found.
        found: usize,
    },
    /// A 3×3 matrix does not have 3 rows.
    NotThreeRows {
        /// Rows found.
        found: usize,
    },
    /// A 3×3 matrix is not 3 rows of 3.
    NotThreeByThree,
    /// A list needs one entry per internal coordinate.
    NotOnePerCoordinate {
        /// What each entry is, e.g. "row [g1, g2, g3]".
        what: &'static str,
        /// n.
        n: usize,
        /// Entries found.
        found: usize,
    },
    /// A parameter's name is not an identifier or is reserved.
    UnusableParameterName {
        /// The name.
        name: String,
    },
    /// A coordinate's name is not an identifier or is reserved.
    UnusableName {
        /// The name.
        name: String,
    },
    /// A coordinate's name (or its `_dot` rate) is a column the table already has.
    TableColumn {
        /// The name.
        name: String,
    },
    /// A coordinate's name (or its `_dot` rate) is used twice.
    UsedTwice {
        /// The name.
        name: String,
    },
    /// A coordinate's name (or its `_dot` rate) is also a parameter.
    AlsoParameter {
        /// The name.
        name: String,
    },
    /// A parameter is named `NAME_dot`, the rate of the coordinate `NAME`.
    RateIsParameter {
        /// The coordinate's name.
        name: String,
        /// The coordinate's path, e.g. `coordinates[1] (x)`.
        coordinate: String,
    },
    /// The file has no bodies.
    NoBodies,
    /// A required field is absent.
    Missing {
        /// What the field holds.
        what: &'static str,
    },
    /// Two fields that exclude each other are both given.
    BothGiven {
        /// The one.
        first: &'static str,
        /// The other.
        second: &'static str,
    },
    /// A field of the other input form.
    OtherForm {
        /// The form the field belongs to.
        belongs_to: Form,
        /// What to give instead.
        instead: &'static str,
    },
    /// A matrix that must be symmetric is not.
    NotSymmetric,
    /// Ṽ_{,rs} is not symmetric.
    HessianNotSymmetric,
    /// A body's principal moments violate the triangle inequalities or are negative.
    NotPhysicalInertia {
        /// Principal moments, kg m².
        moments_kgm2: [f64; 3],
    },
    /// A rotation axis is not 1, 2 or 3.
    NotAnAxis {
        /// The axis given.
        axis: i64,
    },
    /// β is not a proper rotation.
    NotRotation {
        /// max |β βᵀ − 1|.
        deviation: f64,
        /// det β.
        determinant: f64,
        /// Where (None: q = 0).
        at: Option<Vec<f64>>,
    },
    /// g or β evaluates to a non-finite number.
    NotFiniteAt {
        /// Where (None: q = 0).
        at: Option<Vec<f64>>,
    },
    /// β̃_{,r} β̃ᵀ is not skew-symmetric.
    BetaRateNotSkew,
    /// ω̃_{,r} does not follow from β̃ and β̃_{,r}.
    OmegaRInconsistent {
        /// The ω̃_{,r} that β̃ gives.
        derived: [f64; 3],
    },
    /// ω̃_{,rs} does not follow from β̃.
    OmegaRsInconsistent {
        /// The ω̃_{,rs} that β̃ gives.
        derived: [f64; 3],
    },
    /// V uses a rate.
    PotentialDependsOnRates,
    /// D_r(q, 0) ≠ 0, against the paper's (3).
    DissipationAtRest {
        /// D_r with all rates zero.
        value: f64,
        /// Where (None: q = 0).
        at: Option<Vec<f64>>,
    },
    /// b1, b2, b3 are not principal axes of S at q = 0.
    NotPrincipal {
        /// The nonzero products of inertia (i, j, I_ij in kg m², 1-based indices).
        products: Vec<(usize, usize, f64)>,
        /// The principal axes (columns) in b-components.
        axes: Box<[[f64; 3]; 3]>,
        /// Their moments, kg m².
        moments_kgm2: Box<[f64; 3]>,
    },
    /// A quantity of S at q = 0 overflows (NaN or infinite): the file's sizes are out of
    /// all physical scale.
    NotFiniteAtRest {
        /// The quantity, e.g. "the central inertia Ĩ of S".
        quantity: &'static str,
    },
    /// A central principal moment of S is not positive (all positive, one below 1e-12 of
    /// the largest: [`Reason::MomentsSingular`]).
    MomentsNotPositive {
        /// The moments, kg m².
        moments_kgm2: [f64; 3],
    },
    /// The central principal moments of S are positive, but the smallest is negligible
    /// next to the largest: the inertia is singular to working precision.
    MomentsSingular {
        /// The moments, kg m².
        moments_kgm2: Box<[f64; 3]>,
        /// Smallest over largest.
        ratio: f64,
        /// What contributes most to the inertia, e.g. `appendages[1] (boom_a)`.
        dominant: Box<str>,
        /// Its share of the trace of Ĩ, 0..1.
        share: f64,
    },
    /// A body's mass properties overflow double precision (a position, mass or inertia too
    /// large): checked before the tests of definiteness, which would see NaN.
    MassOverflow {
        /// Which quantity is not finite, e.g. "Ĩ (the inertia of S for S*)".
        quantity: &'static str,
        /// Its non-finite value (inf or NaN).
        value: f64,
        /// The body's figures that overflow, e.g. "m_R |g^R|² ≈ 5.3e401 kg m²".
        cause: Box<str>,
    },
    /// q(0) is beyond the linear model's reach: |A_r q_r| is not smaller than |Ĩ| there.
    OutsideLinearModel {
        /// The coordinate q_r.
        name: Box<str>,
        /// q_r(0) as written.
        value: f64,
        /// Largest |eigenvalue| of Ĩ^(-1/2) (A_r q_r(0)) Ĩ^(-1/2).
        ratio: f64,
        /// The smallest eigenvalue of Ĩ + A_r q_r(0), kg m² (NaN if it overflows).
        smallest_kgm2: f64,
    },
    /// q̇_r(0) drives q_r, within the oscillation its spring makes of it, beyond the model's
    /// reach: the linear model's (as for q(0)), or, for the exact model, where the inertia
    /// of S outgrows Ĩ by more than double precision resolves.
    RateBeyondReach {
        /// The coordinate q_r.
        name: Box<str>,
        /// q̇_r(0) as written.
        value: f64,
        /// The amplitude |q̇_r(0)|·√(M̃_rr/Ṽ_rr).
        excursion: f64,
        /// Linear: the largest |eigenvalue| of Ĩ^(-1/2) A_r q_r Ĩ^(-1/2) there; exact: the
        /// inertia there over Ĩ (∞ if it overflows).
        ratio: f64,
        /// Whether the exact model's limit was the one crossed.
        exact: bool,
    },
    /// An initial value makes ω(0)², H(0)² or the kinetic energy overflow.
    InitialOverflow {
        /// The value, e.g. "ω(0) = [1e200, 0.1, 0] rad/s".
        value: String,
        /// The quantity that overflows, e.g. "|ω(0)|²".
        quantity: &'static str,
    },
    /// Integration settings.
    Settings(SettingsError),
    /// `integration.method` names no method.
    UnknownMethod {
        /// The name given.
        found: String,
    },
    /// A function or one of its first two derivatives is not finite at q = 0.
    SingularAtZero {
        /// Which quantity, e.g. "∂V/∂x".
        what: String,
        /// Its value there (infinite or NaN).
        value: f64,
    },
    /// A kinked function (`abs`) meets its kink at the point where sam needs the
    /// expression's derivatives, so that they do not exist (docs/input.md, "Kinks").
    KinkAtZero {
        /// The kink, with the direction along which a derivative differs.
        kink: Box<crate::expr::Kink>,
        /// The point: "q = 0", or "q = q̇ = 0" for a dissipation.
        point: &'static str,
        /// The highest derivative sam needs there: 1 (dissipation) or 2.
        needs: usize,
    },
    /// A parameter is defined through itself.
    DefinedThroughItself {
        /// The cycle, as `a -> b -> a` (a long one shortened in the middle).
        cycle: String,
    },
    /// Two bodies have the same name.
    DuplicateBody {
        /// The name.
        name: String,
        /// The 1-based index of the first body with that name.
        first: usize,
    },
    /// The title or the date is not one short line ([`MAX_LABEL_CHARS`]).
    NotOneLine {
        /// "title" or "date".
        what: &'static str,
        /// Its length, characters.
        chars: usize,
        /// Its first control character (a line break, a tab), if any.
        control: Option<char>,
    },
    /// A body's name breaks [`BODY_NAME_RULE`].
    UnusableBodyName {
        /// The name.
        name: String,
    },
    /// `[initial] q` / `q_dot` names a coordinate the system does not have.
    NoSuchCoordinate {
        /// The coordinates the system has (those sam makes, shortened if many).
        known: String,
    },
    /// `[initial] q` / `q_dot` names a `[[coordinates]]` entry, which has its own field.
    SetInCoordinates {
        /// Where to give it instead, e.g. `coordinates[1] (x).initial`.
        field: String,
    },
    /// A coordinate moves no mass: M̃_rr = 0.
    MovesNoMass {
        /// The coordinate.
        name: String,
        /// M̃_rr.
        m_rr: f64,
    },
    /// A coordinate that a body's geometry depends on, but that moves no mass at q = 0 to
    /// first order (M̃_rr = 0).
    NoFirstOrderMass {
        /// The coordinate.
        name: String,
        /// M̃_rr.
        m_rr: f64,
        /// The first body that depends on it, e.g. `bodies[2] (P)`.
        body: String,
        /// Whether the body depends on it only at second order (its first derivatives at
        /// q = 0 vanish); otherwise it does at first order but carries no mass or inertia
        /// along it.
        second_order: bool,
    },
    /// A coordinate of the file that no body's geometry mentions: it moves no mass, seen
    /// by name lookup alone, before any mass property is formed.
    MentionedNowhere {
        /// The coordinate.
        name: String,
    },
    /// More coordinates in all than sam takes, [`crate::model::MAX_COORDINATES`].
    TooManyCoordinates {
        /// Where they come from, e.g. "6000 [[coordinates]] entries" or "12
        /// [[coordinates]] entries and appendage `a` (500 consistent elements: 2000
        /// coordinates)".
        parts: String,
        /// Their number so far (refused as soon as it passes the cap).
        n: usize,
        /// Whether appendages make some of them (the message then suggests modes).
        appendages: bool,
    },
    /// U of (49) is singular: some coordinates move no independent mass.
    NoIndependentMass(Box<MasslessCombination>),
    /// An `[[appendages]]` field is wrong (the reason is specific to the appendage).
    Appendage {
        /// What is wrong.
        message: String,
    },
    /// The TOML value is not of the documented kind ([`crate::input::read`]).
    Layout(Box<super::Layout>),
    /// A line of the file is longer than sam reads.
    LineTooLong {
        /// Its 1-based number.
        line: usize,
        /// Its length, characters.
        chars: usize,
        /// The most sam reads ([`crate::input::read::MAX_LINE_CHARS`]).
        max: usize,
    },
}

/// Coordinates whose combination moves no mass of its own (U of (49) singular).
#[derive(Debug, Clone, PartialEq)]
pub struct MasslessCombination {
    /// The coordinates involved.
    pub names: Vec<String>,
    /// The combination that moves nothing, e.g. "-1.000·y +1.000·x".
    pub combination: String,
    /// Smallest eigenvalue of U scaled by the coordinates' own masses.
    pub relative_eigenvalue: f64,
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Reason::*;
        match self {
            Expression { text, error } => {
                write!(
                    f,
                    "`{}`: {error}",
                    crate::expr::excerpt(text, error.position)
                )
            }
            Appendage { message } => write!(f, "{message}"),
            Layout(layout) => write!(f, "{layout}"),
            LineTooLong { line, chars, max } => write!(
                f,
                "line {line} is {chars} characters long; sam reads lines of at most {max} \
                 characters and expressions of at most {} (docs/input.md, \"Limits\")",
                crate::expr::MAX_EXPRESSION_CHARS
            ),
            DependsOnCoordinates => write!(f, "must not depend on the coordinates"),
            SingularAtZero { what, value } if value.is_nan() => write!(
                f,
                "is singular or not differentiable at q = 0: {what} is not defined (NaN) \
                 there; sam needs the value and the first and second derivatives at q = 0 to \
                 be finite (shift the coordinate so that q = 0 is a regular point)"
            ),
            // An infinite value is a singularity (1/x, ln(x)) or a finite value beyond
            // double precision (a spring of 1e308 N/m doubled in ∂²(σx²/2)): say both.
            SingularAtZero { what, .. } => write!(
                f,
                "is singular or not differentiable at q = 0, or overflows double precision \
                 there: {what} is infinite at q = 0 (beyond ±{}).\nsam needs the value and \
                 the first and second derivatives at q = 0 to be finite: shift the coordinate \
                 so that q = 0 is a regular point, or check the parameters it uses for a value \
                 many orders of magnitude off",
                crate::units::num(f64::MAX, 2)
            ),
            KinkAtZero { kink, point, needs } => {
                let which = if kink.order == 1 { "first" } else { "second" };
                let needs = if *needs == 1 {
                    "its first derivatives"
                } else {
                    "its first and second derivatives"
                };
                write!(
                    f,
                    "`{}` has a kink at {point} (its argument `{}` is 0 there): along {} its \
                     {which} derivative is {}, not the {} sam would use; sam needs {needs} \
                     there to be the same from every side (docs/input.md, \"Kinks\")",
                    kink.call,
                    kink.argument,
                    kink.direction,
                    plain_number(kink.one_sided),
                    plain_number(kink.predicted)
                )
            }
            DefinedThroughItself { cycle } => write!(f, "is defined through itself: {cycle}"),
            NotOneLine {
                what,
                chars,
                control,
            } => {
                match control {
                    Some(c) => write!(f, "has the control character `{}`", shown_char(*c))?,
                    None => write!(f, "is {chars} characters long")?,
                }
                write!(
                    f,
                    "; the {what} is one line of at most {MAX_LABEL_CHARS} characters, without \
                     line breaks or other control characters (it heads the listing, the \
                     tables' summaries and the plots)"
                )
            }
            UnusableBodyName { name } => {
                let shown = crate::error::escape_controls(&crate::expr::one_line(name, 40));
                let why = match name
                    .chars()
                    .find(|c| c.is_control() || *c == ',' || *c == '"')
                {
                    _ if name.trim().is_empty() => "is empty".to_string(),
                    _ if name.chars().count() > MAX_BODY_NAME_CHARS => {
                        format!("`{shown}` is {} characters long", name.chars().count())
                    }
                    Some(c) => format!("`{shown}` has the character `{}`", shown_char(c)),
                    None => "is unusable".to_string(),
                };
                write!(f, "is not a usable body name: {why}; {BODY_NAME_RULE}")
            }
            DuplicateBody { name, first } => write!(
                f,
                "`{}` is already the name of bodies[{first}]; each body needs its own name",
                crate::expr::one_line(name, 60)
            ),
            NoSuchCoordinate { known } if known.is_empty() => write!(
                f,
                "is not a coordinate of this system: it has no appendages, and a \
                 [[coordinates]] entry takes its own `initial`"
            ),
            NoSuchCoordinate { known } => {
                write!(
                    f,
                    "is not a coordinate of this system (its appendages' are: {known})"
                )
            }
            SetInCoordinates { field } => {
                write!(
                    f,
                    "is a [[coordinates]] entry: give its initial value as {field}"
                )
            }
            MovesNoMass { name, m_rr } => write!(
                f,
                "U (the paper's (49)) is not positive definite: `{name}` moves no mass \
                 (M̃_rr = {m_rr:.3e}): no body's position or orientation depends on it"
            ),
            NoFirstOrderMass {
                name,
                m_rr,
                body,
                second_order: true,
            } => write!(
                f,
                "U (the paper's (49)) is not positive definite: `{name}` moves no mass at \
                 q = 0 (M̃_rr = {m_rr:.3e}): {body} depends on it only at second order (its \
                 first derivatives at q = 0 vanish), so the linear model gives it no mass; \
                 redefine the coordinate so that it moves something to first order"
            ),
            NoFirstOrderMass {
                name, m_rr, body, ..
            } => write!(
                f,
                "U (the paper's (49)) is not positive definite: `{name}` moves no mass at \
                 q = 0 (M̃_rr = {m_rr:.3e}): {body} depends on it, but carries no mass or \
                 inertia along it (a particle turned by it, or a body turned about an axis of no \
                 moment)"
            ),
            MentionedNowhere { name } => write!(
                f,
                "U (the paper's (49)) is not positive definite: `{name}` moves no mass: no \
                 body's position, rotations or orientation_matrix mentions it"
            ),
            TooManyCoordinates {
                parts,
                n,
                appendages,
            } => write!(
                f,
                "{parts}: n = {n} coordinates in all; sam takes at most n = {} \
                 (docs/input.md, \"Limits\"){}",
                crate::model::MAX_COORDINATES,
                if *appendages {
                    "; keep a few modes (`modes`) or use fewer elements"
                } else {
                    ""
                }
            ),
            NoIndependentMass(c) => write!(
                f,
                "U = M̃ − h̃·Ĩ⁻¹h̃ (the paper's (49)) is not positive definite: {} {} no \
                 independent mass (the combination {} changes nothing the motion \
                 depends on; smallest eigenvalue {:.3e} of U relative to the \
                 coordinates' masses, below {:.0e}). Remove or redefine one of them",
                c.names.join(", "),
                if c.names.len() == 1 { "moves" } else { "move" },
                c.combination,
                c.relative_eigenvalue,
                crate::model::tilde::U_RELATIVE_TOLERANCE
            ),
            NotFinite { value } => write!(f, "value {value} is not finite"),
            NotPositive { value } => {
                write!(
                    f,
                    "must be positive, found {}",
                    crate::units::written(*value)
                )
            }
            WrongLength { expected, found } => {
                write!(f, "needs {expected} components, found {found}")
            }
            NotThreeRows { found } => write!(f, "needs 3 rows of 3, found {found} rows"),
            NotThreeByThree => write!(f, "needs 3 rows of 3"),
            NotOnePerCoordinate { what, n, found } => write!(
                f,
                "needs one {what} per internal coordinate ({n}), found {found}"
            ),
            UnusableParameterName { name } | UnusableName { name } => {
                write!(f, "is not a usable name: {}", unusable_name(name))
            }
            TableColumn { name } => write!(
                f,
                "`{name}` is the name of a column of the output table (t, alpha_deg, H_mag, \
                 omega1..3, eps1..4, eps_sq, T_plus_V, W_dissipated, H_N1..3); choose another"
            ),
            UsedTwice { name } => write!(f, "`{name}` is used twice"),
            AlsoParameter { name } => write!(f, "`{name}` is also a parameter"),
            RateIsParameter { name, coordinate } => write!(
                f,
                "`{name}_dot` is the rate of the coordinate `{name}` ({coordinate}), which \
                 dissipation functions use; give the parameter another name"
            ),
            NoBodies => write!(f, "the system needs at least one body"),
            Missing { what } => write!(f, "is missing ({what})"),
            BothGiven { first, second } => write!(f, "give either {first} or {second}, not both"),
            OtherForm {
                belongs_to,
                instead,
            } => {
                let form = match belongs_to {
                    Form::Functions => "functions",
                    Form::Constants => "constants",
                };
                write!(f, "belongs to the {form} form; {instead}")
            }
            NotSymmetric => write!(f, "must be symmetric"),
            HessianNotSymmetric => write!(f, "Ṽ_{{,rs}} must be symmetric (it is a Hessian)"),
            NotPhysicalInertia { moments_kgm2: m } => write!(
                f,
                "principal moments {} kg m² are not those of a physical body \
                 (each must be ≥ 0 and no larger than the sum of the other two)",
                nums(m)
            ),
            NotAnAxis { axis } => write!(f, "must be 1, 2 or 3, found {axis}"),
            NotRotation {
                deviation,
                determinant,
                at,
            } => write!(
                f,
                "β must be a proper rotation (orthonormal, determinant +1){}; β βᵀ differs from \
                 the identity by {deviation:.3e} and det β = {}",
                at_q(at),
                num(*determinant, 7)
            ),
            NotFiniteAt { at } => write!(f, "is not finite{}", at_q(at)),
            BetaRateNotSkew => write!(
                f,
                "β̃_{{,r}} β̃ᵀ must be skew-symmetric (β stays a rotation as q_r changes)"
            ),
            OmegaRInconsistent { derived } => write!(
                f,
                "ω̃_{{,r}} is inconsistent with β̃ and β̃_{{,r}}: [ω̃_{{,r}}]× = β̃_{{,r}} β̃ᵀ gives {}",
                triple(derived)
            ),
            OmegaRsInconsistent { derived } => write!(
                f,
                "ω̃_{{,rs}} is inconsistent with β̃: β̃_{{,rs}} β̃ᵀ + β̃_{{,r}} β̃_{{,s}}ᵀ gives {}",
                triple(derived)
            ),
            PotentialDependsOnRates => write!(f, "V must depend on q only, not on the rates"),
            DissipationAtRest { value, at } => write!(
                f,
                "D_r(q, 0) must vanish (the paper's (3)): with all rates zero it is {}{}",
                num(*value, 7),
                if at.is_none() {
                    " at q = 0".to_string()
                } else {
                    at_q(at)
                }
            ),
            NotPrincipal {
                products,
                axes,
                moments_kgm2,
            } => {
                let products: Vec<String> = products
                    .iter()
                    .map(|(i, j, v)| format!("I{i}{j} = {} kg m²", num(*v, 7)))
                    .collect();
                let axes: Vec<String> = (0..3)
                    .map(|k| {
                        format!(
                            "b{}' = [{}, {}, {}] (moment {} kg m²)",
                            k + 1,
                            component(axes[0][k]),
                            component(axes[1][k]),
                            component(axes[2][k]),
                            num(moments_kgm2[k], 7)
                        )
                    })
                    .collect();
                write!(
                    f,
                    "b1, b2, b3 are not principal axes of inertia of S for S* at q = 0: \
                     the products of inertia {} are nonzero. The principal axes, in b-components, \
                     are {}. Describe the bodies in those axes, or set \
                     `align_b_to_principal_axes = true` to let sam rotate B onto them",
                    products.join(", "),
                    axes.join("; ")
                )
            }
            NotFiniteAtRest { quantity } => write!(
                f,
                "{quantity} at q = 0 is not finite: the file's sizes overflow the largest \
                 number (about 1.8e308), as a length of 1e160 m gives moments of inertia of \
                 1e320 kg m².\nA parameter is out of all physical scale: give lengths, masses \
                 and stiffnesses in SI units of a physical size"
            ),
            MomentsNotPositive { moments_kgm2: d } => write!(
                f,
                "the central principal moments of inertia of S at q = 0 ({} kg m²) \
                 must all be positive",
                nums(d)
            ),
            MomentsSingular {
                moments_kgm2: d,
                ratio,
                dominant,
                share,
            } => write!(
                f,
                "the central principal moments of S at q = 0 are {} kg m²: the smallest is {} \
                 of the largest, below 1e-12, so the inertia is singular to working precision; \
                 {dominant} makes {:.1} % of the trace of Ĩ: check its values and units",
                nums(d),
                crate::units::small(*ratio),
                100.0 * share
            ),
            MassOverflow {
                quantity,
                value,
                cause,
            } => write!(
                f,
                "makes the mass properties of S at q = 0 overflow: {quantity} is not finite \
                 ({value}): {cause} exceeds double precision (1.8e308)"
            ),
            OutsideLinearModel {
                name,
                value,
                ratio,
                smallest_kgm2,
            } => {
                write!(
                    f,
                    "{name}(0) = {} is beyond the linear model: ",
                    crate::units::written(*value)
                )?;
                if *smallest_kgm2 <= 0.0 {
                    write!(
                        f,
                        "Ĩ + A_r q_r at q(0) is not positive definite (smallest eigenvalue {} \
                         kg m²)",
                        num(*smallest_kgm2, 4)
                    )?
                } else if ratio.is_finite() {
                    write!(f, "A_r q_r at q(0) is {} times Ĩ", num(*ratio, 3))?
                } else {
                    write!(f, "A_r q_r at q(0) overflows")?
                }
                write!(
                    f,
                    "; the model holds while |A_r q_r| ≪ |Ĩ| (docs/input.md, \"Limits\"). The \
                     exact model has no such limit: `sam run --model exact` runs it"
                )
            }
            RateBeyondReach {
                name,
                value,
                excursion,
                ratio,
                exact,
            } => {
                write!(
                    f,
                    "{name}_dot(0) = {} drives {name} about {} from {name}(0) (the amplitude \
                     |q̇(0)|·√(M̃_rr/Ṽ_rr) of its spring's oscillation), ",
                    crate::units::written(*value),
                    num(*excursion, 3)
                )?;
                match (exact, ratio.is_finite()) {
                    (false, true) => write!(
                        f,
                        "where A_r q_r is {} times Ĩ: beyond the linear model, which holds \
                         while |A_r q_r| ≪ |Ĩ| (docs/input.md, \"Limits\")",
                        num(*ratio, 3)
                    ),
                    (false, false) => write!(
                        f,
                        "where A_r q_r overflows: beyond the linear model (docs/input.md, \
                         \"Limits\")"
                    ),
                    (true, true) => write!(
                        f,
                        "where the inertia of S is {} times Ĩ: beyond what double precision \
                         resolves of the spin (docs/input.md, \"Limits\")",
                        num(*ratio, 3)
                    ),
                    (true, false) => write!(
                        f,
                        "where the inertia of S overflows (docs/input.md, \"Limits\")"
                    ),
                }
            }
            InitialOverflow { value, quantity } => write!(
                f,
                "{value} is too large to compute with: {quantity} overflows double \
                 precision (beyond 1.8e308)"
            ),
            Settings(e) => write!(f, "{e}"),
            UnknownMethod { found } => write!(
                f,
                "must be {}, found \"{found}\"",
                crate::integrate::Method::allowed()
            ),
        }
    }
}
