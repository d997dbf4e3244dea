//! What sam shows a person: the input echo and the derived quantities (`sam check`), and
//! the one-page HTML report (`sam report`) that gathers them with the summaries and plots.

use crate::forces::Forces;
use crate::model::{Geometry, System};
use std::fmt::Write;

/// The input echo: what sam understood of the file.
pub fn echo(system: &System) -> String {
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
    let _ = writeln!(s, "bodies           {}", system.bodies().len());
    for (k, b) in system.bodies().iter().enumerate() {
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
        };
        let _ = writeln!(
            s,
            "  {:>2} {:<12} {:<10} m = {:.6e} kg   moves with: {}",
            k + 1,
            b.name,
            kind,
            b.mass_kg,
            if deps.is_empty() { "-" } else { &deps }
        );
    }
    let _ = writeln!(s, "coordinates      {}", system.n());
    for r in 0..system.n() {
        let _ = writeln!(
            s,
            "  {:>2} {:<12} q(0) = {:.6e}   q_dot(0) = {:.6e}",
            r + 1,
            system.coordinates()[r],
            system.q0()[r],
            system.q0_dot()[r]
        );
    }
    let w = system.omega0_rad_s();
    let _ = writeln!(
        s,
        "omega(0)         [{:.6e}, {:.6e}, {:.6e}] rad/s",
        w[0], w[1], w[2]
    );
    let it = system.integration();
    let _ = writeln!(
        s,
        "integration      t_end = {} s, dt = {} s, rtol = {:e}, atol = {:e}",
        it.t_end_s, it.dt_s, it.rtol, it.atol
    );
    if let Some(r) = system.b_rotation() {
        let _ = writeln!(
            s,
            "B rotated onto the principal axes of S (columns: new b_i in the file's b):"
        );
        for i in 0..3 {
            let _ = writeln!(
                s,
                "  [{:>10.6} {:>10.6} {:>10.6}]",
                r[(i, 0)],
                r[(i, 1)],
                r[(i, 2)]
            );
        }
    }
    s
}

/// Derived quantities at q = 0: S*, Ĩ, M̃, h̃_r, U, and the simple-spin condition (23).
pub fn derived(system: &System) -> String {
    let t = system.tilde();
    let m = &t.mass;
    let n = system.n();
    let mut s = String::new();
    let g = m.mass_centre_m;
    let _ = writeln!(s, "total mass       {:.6e} kg", m.mass_kg);
    let _ = writeln!(
        s,
        "S* from O        [{:.6e}, {:.6e}, {:.6e}] m",
        g[0], g[1], g[2]
    );
    let i = m.inertia.diagonal();
    let _ = writeln!(
        s,
        "I~ (I1, I2, I3)  [{:.6e}, {:.6e}, {:.6e}] kg m^2",
        i[0], i[1], i[2]
    );
    for r in 0..n {
        let h = m.h[r];
        let _ = writeln!(
            s,
            "h~_{:<12} [{:.6e}, {:.6e}, {:.6e}]",
            system.coordinates()[r],
            h[0],
            h[1],
            h[2]
        );
    }
    let matrix = |s: &mut String, name: &str, a: &nalgebra::DMatrix<f64>| {
        let _ = writeln!(s, "{name}");
        for u in 0..a.nrows() {
            let row: Vec<String> = (0..a.ncols())
                .map(|r| format!("{:>13.6e}", a[(u, r)]))
                .collect();
            let _ = writeln!(s, "  {}", row.join(" "));
        }
    };
    if n > 0 && n <= 12 {
        matrix(&mut s, "M~ (kg, kg m, kg m^2)", &m.m);
        matrix(&mut s, "U = M~ - h~.I~^-1 h~  (49)", &t.u);
    } else if n > 12 {
        let _ = writeln!(
            s,
            "M~, U            {n}×{n} (not printed; U is positive definite)"
        );
    }
    let _ = writeln!(s, "simple spin about b1 (23): {}", system.simple_spin());
    if let Forces::Functions { .. } = system.forces() {
        let _ = writeln!(s, "exact model      available (functions form)");
    } else {
        let _ = writeln!(
            s,
            "exact model      not available (constants form: values at q = 0 only)"
        );
    }
    s
}

/// A part of the HTML report.
#[derive(Debug, Clone, PartialEq)]
pub enum Section {
    /// Preformatted text (escaped), under a heading.
    Text(String, String),
    /// An inline SVG figure, under a heading.
    Figure(String, String),
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A self-contained HTML page: no scripts, no style sheets or images from elsewhere; the
/// figures are inline SVG, so the page opens offline.
pub fn html_page(title: &str, sections: &[Section]) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n\
         <style>\nbody {{ font-family: sans-serif; margin: 2em auto; max-width: 1450px; color: #222; }}\n\
         pre {{ background: #f6f6f6; padding: 0.8em; overflow-x: auto; }}\n\
         figure {{ margin: 0; }} figure svg {{ width: 100%; height: auto; }}\n</style>\n</head>\n<body>\n\
         <h1>{}</h1>\n",
        escape(title),
        escape(title)
    );
    for section in sections {
        match section {
            Section::Text(heading, text) => {
                let _ = write!(
                    s,
                    "<h2>{}</h2>\n<pre>{}</pre>\n",
                    escape(heading),
                    escape(text)
                );
            }
            Section::Figure(heading, svg) => {
                let _ = write!(
                    s,
                    "<h2>{}</h2>\n<figure>\n{svg}\n</figure>\n",
                    escape(heading)
                );
            }
        }
    }
    s.push_str("</body>\n</html>\n");
    s
}
