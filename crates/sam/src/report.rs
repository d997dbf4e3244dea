//! What sam shows a person: the input echo and the derived quantities (`sam check`), and
//! the one-page HTML report (`sam report`, assembled in [`build`], laid out in [`html`])
//! that gathers them with the summaries, the plots, its provenance and the input file.

use crate::forces::Forces;
use crate::listing::{gap_line, listed, Listed};
use crate::model::{Geometry, SimpleSpin, System};
use crate::units::{coordinate_units, num, with_unit, Unit};
use std::fmt::Write;

pub mod build;
pub mod html;

pub use build::{Options, Report};
pub use html::{html_page, Section};

/// The input echo: what sam understood of the file, each figure with its unit.
pub fn echo(system: &System) -> String {
    let units = coordinate_units(system);
    let mut s = String::new();
    let _ = writeln!(s, "{}", system.title());
    if let Some(d) = system.date() {
        let _ = writeln!(s, "date             {d}");
    }
    let _ = writeln!(s, "file             {}", system.source());
    let form = if system.has_functions() {
        "functions"
    } else {
        "constants"
    };
    let _ = writeln!(s, "form             {form}");
    let points = system
        .bodies()
        .iter()
        .filter(|b| matches!(b.geometry, Geometry::Polynomial(_)))
        .count();
    let own = system.bodies().len() - points;
    match system.appendages().len() {
        0 => {
            let _ = writeln!(s, "bodies           {own}");
        }
        k => {
            let _ = writeln!(
                s,
                "bodies           {own} (and {points} mass points of {k} appendage{}, below)",
                if k == 1 { "" } else { "s" }
            );
        }
    }
    for (k, b) in system.bodies().iter().enumerate() {
        if matches!(b.geometry, Geometry::Polynomial(_)) {
            continue; // listed with their appendage below
        }
        let kind = if b.inertia_kgm2.iter().all(|x| *x == 0.0) {
            "particle"
        } else {
            "rigid body"
        };
        let deps = match &b.geometry {
            Geometry::Functions(f) => f
                .deps
                .iter()
                .map(|&r| system.coordinates()[r].clone())
                .collect::<Vec<_>>()
                .join(", "),
            Geometry::Constants(_) => "(constants)".to_string(),
            Geometry::Polynomial(_) => String::new(),
        };
        let _ = writeln!(
            s,
            "  {:>2} {:<12} {:<10} m = {:<14} moves with: {}",
            k + 1,
            b.name,
            kind,
            with_unit(b.mass_kg, "kg"),
            if deps.is_empty() { "-" } else { &deps }
        );
    }
    for a in system.appendages() {
        s.push_str(&crate::appendage::report::describe(a));
    }
    let _ = writeln!(s, "coordinates      {}", system.n());
    // Of many coordinates, the first and those starting farthest from rest.
    let (q0, q0_dot) = (system.q0(), system.q0_dot());
    let sizes: Vec<f64> = (0..units.len())
        .map(|r| q0[r].abs().max(q0_dot[r].abs()))
        .collect();
    let mut next = 0;
    for listed in listed(&sizes) {
        let (r, unit) = match listed {
            Listed::Item(r) => (r, units[r]),
            Listed::Gap(k) => {
                let at_rest = sizes[next..next + k].iter().all(|x| *x == 0.0);
                let why = if at_rest {
                    ", all with q(0) = 0 and q_dot(0) = 0"
                } else {
                    ", starting nearer rest"
                };
                s.push_str(&gap_line(5, k, why));
                next += k;
                continue;
            }
        };
        next = r + 1;
        let _ = writeln!(
            s,
            "  {:>2} {:<12} q(0) = {:<14} q_dot(0) = {}",
            r + 1,
            system.coordinates()[r],
            with_unit(system.q0()[r], unit.symbol()),
            with_unit(system.q0_dot()[r], unit.rate_symbol())
        );
    }
    let _ = writeln!(
        s,
        "omega(0)         {} rad/s",
        vector(system.omega0_rad_s().as_slice())
    );
    let it = system.integration();
    let _ = writeln!(
        s,
        "integration      t_end = {}, dt = {}, rtol = {}, atol = {}",
        with_unit(it.t_end_s, "s"),
        with_unit(it.dt_s, "s"),
        num(it.rtol, 3),
        num(it.atol, 3)
    );
    if let Some(r) = system.b_rotation() {
        let _ = writeln!(
            s,
            "B rotated onto the principal axes of S (columns: new b_i in the file's b):"
        );
        for i in 0..3 {
            let row: Vec<String> = (0..3)
                .map(|j| format!("{:>10}", num(r[(i, j)], 6)))
                .collect();
            let _ = writeln!(s, "  [{}]", row.join(" "));
        }
    }
    s
}

/// `[a, b, c]` with 7 significant digits each.
fn vector(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| num(*x, 7)).collect();
    format!("[{}]", parts.join(", "))
}

/// Unit of h̃_r (kg m² per unit of q_r: kg m for a length, kg m^2 for an angle).
fn h_unit(u: Unit) -> &'static str {
    match u {
        Unit::Metre => "kg m",
        Unit::Radian => "kg m^2",
    }
}

/// Unit of the entries of M̃ and U (kg m² per unit of q_r and of q_s).
fn m_unit(units: &[Unit]) -> &'static str {
    if units.iter().all(|u| *u == Unit::Metre) {
        "kg"
    } else if units.iter().all(|u| *u == Unit::Radian) {
        "kg m^2"
    } else {
        "kg, kg m or kg m^2 as q_r and q_s are m or rad"
    }
}

/// At most this many coordinates have M̃ and U printed in full (wider would not fit in 80
/// columns).
pub const MAX_MATRIX_PRINTED: usize = 6;

/// Derived quantities at q = 0: S*, Ĩ, M̃, h̃_r, U, and the simple-spin condition (23),
/// each with its unit.
pub fn derived(system: &System) -> String {
    let units = coordinate_units(system);
    let t = system.tilde();
    let m = &t.mass;
    let n = system.n();
    let mut s = String::new();
    let _ = writeln!(s, "total mass       {}", with_unit(m.mass_kg, "kg"));
    let _ = writeln!(
        s,
        "S* from O        {} m",
        vector(m.mass_centre_m.as_slice())
    );
    let _ = writeln!(
        s,
        "I~ (I1, I2, I3)  {} kg m^2",
        vector(m.inertia.diagonal().as_slice())
    );
    let sizes: Vec<f64> = m.h.iter().map(|h| h.norm()).collect();
    let mut why = Some(", of smaller |h~_r|");
    for listed in listed(&sizes) {
        let (r, unit) = match listed {
            Listed::Item(r) => (r, &units[r]),
            Listed::Gap(k) => {
                s.push_str(&gap_line(17, k, why.take().unwrap_or_default()));
                continue;
            }
        };
        let _ = writeln!(
            s,
            "h~_{:<13} {} {}",
            system.coordinates()[r],
            vector(m.h[r].as_slice()),
            h_unit(*unit)
        );
    }
    let matrix = |s: &mut String, name: &str, a: &nalgebra::DMatrix<f64>| {
        let _ = writeln!(s, "{name} ({})", m_unit(&units));
        for u in 0..a.nrows() {
            let row: Vec<String> = (0..a.ncols())
                .map(|r| format!("{:>12}", num(a[(u, r)], 7)))
                .collect();
            let _ = writeln!(s, "  {}", row.join(" "));
        }
    };
    if n > 0 && n <= MAX_MATRIX_PRINTED {
        matrix(&mut s, "M~", &m.m);
        matrix(&mut s, "U (49) = M~ - h~.I~^-1 h~", &t.u);
    } else if n > MAX_MATRIX_PRINTED {
        let _ = writeln!(
            s,
            "M~, U            {n}×{n}, not printed; U is positive definite"
        );
    }
    let spin = match system.simple_spin() {
        SimpleSpin::AnyRate => "exists at any rate (b1·I~_,u·b1 = V~_,u = 0 for all u)".to_string(),
        SimpleSpin::OnlyAt { omega_rad_s } => {
            format!("exists only at {}", with_unit(omega_rad_s, "rad/s"))
        }
        SimpleSpin::Never => "does not exist at any spin rate".to_string(),
    };
    let _ = writeln!(s, "simple spin (23) {spin}");
    if let Forces::Functions { .. } = system.forces() {
        match crate::exact::check_jet_size(system) {
            Ok(()) => {
                let _ = writeln!(s, "exact model      available (functions form)");
            }
            Err(crate::SamError::Unsupported {
                reason:
                    crate::error::Unsupported::ExactTooLarge {
                        appendage,
                        elements,
                        ..
                    },
                ..
            }) => {
                let _ = writeln!(
                    s,
                    "exact model      not available: appendage `{appendage}` ({elements} \
                     elements) is too\n                 finely meshed for it (see `sam compare`); \
                     the linear model runs"
                );
            }
            Err(e) => {
                let _ = writeln!(s, "exact model      not available: {e}");
            }
        }
    } else {
        let _ = writeln!(
            s,
            "exact model      not available (constants form: values at q = 0 only)"
        );
    }
    s
}
