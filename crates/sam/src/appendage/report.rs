//! What `sam check` says about an appendage: its data, its coordinates and its
//! cantilever frequencies (the first five for a nodal model; the kept ones and the first
//! dropped one, with modal and effective masses, for a modal model).

use super::{Appendage, Damping, ModeInfo};
use crate::beam::MassModel;
use crate::units::{num, with_unit};
use std::f64::consts::PI;
use std::fmt::Write;

const PLANES: [&str; 2] = ["u", "w"];

/// `[a, b, c]` with 7 significant digits each.
fn vector(v: &crate::jet::Vec3) -> String {
    let parts: Vec<String> = v.iter().map(|x| num(*x, 7)).collect();
    format!("[{}]", parts.join(", "))
}

fn header(s: &mut String, masses: bool) {
    let _ = write!(s, "     k plane      f (Hz)  omega (rad/s)");
    if masses {
        let _ = write!(s, "  modal (kg)  effective (kg)      %");
    }
    s.push('\n');
}

fn mode_line(s: &mut String, k: usize, m: &ModeInfo, moving_kg: f64, masses: bool) {
    let _ = write!(
        s,
        "  {:>4} {:>5} {:>11} {:>14}",
        k,
        PLANES[m.plane],
        num(m.omega_rad_s / (2.0 * PI), 6),
        num(m.omega_rad_s, 6)
    );
    if masses {
        let _ = write!(
            s,
            " {:>11} {:>15} {:>6}",
            num(m.modal_mass_kg, 6),
            num(m.effective_mass_kg, 6),
            format!("{:.1}", 100.0 * m.effective_mass_kg / moving_kg)
        );
    }
    s.push('\n');
}

/// The appendage's section of the `sam check` echo (lines within 80 columns).
pub fn describe(a: &Appendage) -> String {
    let p = &a.spec;
    let mut s = String::new();
    let mass = match p.mass_model {
        MassModel::Consistent => "consistent mass",
        MassModel::Lumped => "lumped mass",
    };
    let damping = match p.damping {
        Damping::None => "no damping".to_string(),
        Damping::Ratio(z) => format!("modal damping ratio {}", num(z, 6)),
        Damping::Rayleigh(x, y) => format!("C = {} M + {} K", num(x, 6), num(y, 6)),
    };
    let _ = writeln!(
        s,
        "appendage        {}: beam, {} elements, {mass}",
        p.name, p.elements
    );
    let _ = writeln!(s, "  {damping}");
    let _ = writeln!(
        s,
        "  L = {}, {} kg/m, EI = [{}, {}] N m^2",
        with_unit(p.length_m, "m"),
        num(p.mass_per_length_kg_m, 7),
        num(p.ei_nm2[0], 7),
        num(p.ei_nm2[1], 7)
    );
    let _ = writeln!(
        s,
        "  tip mass {}, total {}",
        with_unit(p.tip_mass_kg, "kg"),
        with_unit(a.mass_kg, "kg")
    );
    let _ = writeln!(
        s,
        "  root {} m, along {}",
        vector(&p.root_m),
        vector(&p.direction)
    );
    let _ = writeln!(
        s,
        "  bending u {}, w {}",
        vector(&p.bending[0]),
        vector(&p.bending[1])
    );
    let _ = writeln!(
        s,
        "  {} mass points, positions exact to 2nd order in the deflections",
        a.points.len()
    );
    let first = a.coordinates.first().cloned().unwrap_or_default();
    let last = a.coordinates.last().cloned().unwrap_or_default();
    // Effective masses are along one bending direction: compare with the moving mass.
    let moving_kg: f64 = a
        .points
        .iter()
        .filter(|(_, g)| g.quadratic.is_some())
        .map(|(m, _)| m)
        .sum();
    match a.kept {
        None => {
            let _ = writeln!(
                s,
                "  coordinates {first} .. {last} ({}, nodal)",
                a.coordinates.len()
            );
            let _ = writeln!(s, "  first five cantilever frequencies:");
            header(&mut s, false);
            for (k, m) in a.cantilever_modes.iter().take(5).enumerate() {
                mode_line(&mut s, k + 1, m, moving_kg, false);
            }
        }
        Some(kept) => {
            let _ = writeln!(
                s,
                "  coordinates {first} .. {last}: tip deflections (m) of the"
            );
            let _ = writeln!(
                s,
                "  {kept} lowest cantilever modes of {}, kept (effective mass: % of {}):",
                a.cantilever_modes.len(),
                with_unit(moving_kg, "kg")
            );
            header(&mut s, true);
            for (k, m) in a.cantilever_modes.iter().take(kept).enumerate() {
                mode_line(&mut s, k + 1, m, moving_kg, true);
            }
            let share: [f64; 2] = [0, 1].map(|plane| {
                a.cantilever_modes
                    .iter()
                    .take(kept)
                    .filter(|m| m.plane == plane)
                    .map(|m| m.effective_mass_kg)
                    .sum::<f64>()
                    / moving_kg
            });
            let _ = writeln!(
                s,
                "  kept effective mass: {:.1} % (u), {:.1} % (w)",
                100.0 * share[0],
                100.0 * share[1]
            );
            match a.cantilever_modes.get(kept) {
                Some(m) => {
                    let _ = writeln!(s, "  first dropped mode:");
                    mode_line(&mut s, kept + 1, m, moving_kg, true);
                }
                None => {
                    let _ = writeln!(s, "  no mode dropped (all kept)");
                }
            }
        }
    }
    s
}
