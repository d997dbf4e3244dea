//! Shared test problems with known answers, used by the tests and the benchmarks alike.
//!
//! - [`NUTATION_DAMPER`], [`NUTATION_DAMPER_CONSTANTS`]: the paper's example, in both forms
//!   (the files shipped in `examples/`).
//! - [`rigid_body`]: a torque-free rigid body (n = 0), whose motion is known from Euler's
//!   equations.
//! - [`spring_chain`]: a generated system of n particles on springs along a rigid hub,
//!   for scaling studies (n ≥ 100 is cheap to describe).

/// `examples/nutation_damper.toml`.
pub const NUTATION_DAMPER: &str = include_str!("../../../examples/nutation_damper.toml");
/// `examples/nutation_damper_constants.toml`.
pub const NUTATION_DAMPER_CONSTANTS: &str =
    include_str!("../../../examples/nutation_damper_constants.toml");

/// A rigid box with principal moments `inertia_kgm2`, spinning at `omega0_rad_s` (n = 0).
pub fn rigid_body(
    inertia_kgm2: [f64; 3],
    omega0_rad_s: [f64; 3],
    t_end_s: f64,
    dt_s: f64,
) -> String {
    format!(
        r#"title = "Rigid body"
form = "functions"
[[bodies]]
name = "B"
mass = 1.0
position = [0, 0, 0]
inertia = [{}, {}, {}]
[initial]
omega = [{}, {}, {}]
[integration]
t_end = {t_end_s}
dt = {dt_s}
rtol = 1e-12
atol = 1e-14
"#,
        inertia_kgm2[0],
        inertia_kgm2[1],
        inertia_kgm2[2],
        omega0_rad_s[0],
        omega0_rad_s[1],
        omega0_rad_s[2]
    )
}

/// A rigid hub carrying `n` particles, each sliding parallel to b1 on its own spring and
/// dashpot, at points spread around the hub (so that b1, b2, b3 stay principal axes).
pub fn spring_chain(n: usize, t_end_s: f64, dt_s: f64) -> String {
    let mut s = String::from(
        "title = \"Hub with particles on springs\"\nform = \"functions\"\n\
         [parameters]\nm_H = 5000.0\nm_p = 0.5\nk = 2.0\nc = 0.3\n\
         [[bodies]]\nname = \"hub\"\nmass = \"m_H\"\nposition = [0, 0, 0]\ninertia = [800, 2200, 2300]\n",
    );
    for i in 0..n {
        // Points in symmetric quadruples (±y, ±z) so the products of inertia vanish at q = 0.
        let k = i / 4;
        let radius = 1.0 + 0.01 * k as f64;
        let (y, z) = match i % 4 {
            0 => (radius, 0.0),
            1 => (-radius, 0.0),
            2 => (0.0, radius),
            _ => (0.0, -radius),
        };
        s.push_str(&format!(
            "[[bodies]]\nname = \"p{i}\"\nmass = \"m_p\"\nposition = [\"x{i}\", {y}, {z}]\n"
        ));
    }
    let mut potential = Vec::with_capacity(n);
    for i in 0..n {
        s.push_str(&format!(
            "[[coordinates]]\nname = \"x{i}\"\ninitial = {}\ndissipation = \"-c*x{i}_dot\"\n",
            if i % 3 == 0 { 0.01 } else { 0.0 }
        ));
        potential.push(format!("k*x{i}^2/2"));
    }
    s.push_str(&format!(
        "[forces]\npotential = \"{}\"\n[initial]\nomega = [1.0, 0.05, 0.02]\n\
         [integration]\nt_end = {t_end_s}\ndt = {dt_s}\nrtol = 1e-9\natol = 1e-12\n",
        potential.join(" + ")
    ));
    s
}

/// A nodal boom on a spinning hub, with the fixed length and mass of
/// `examples/large_boom.toml` (hub 1000 kg, inertia diag(3000, 1500, 2000) kg m², a beam
/// along +b2 from (0, 0.8, 0) m, 10 m, 2 kg/m, EI = 2000 N m² in both planes): `elements`
/// elements of length 10 m / N, so refining the mesh refines the same boom. `mass` is
/// `"lumped"` (two deflections per node: n = 2N) or `"consistent"` (deflections and slopes:
/// n = 4N); `damping` is the appendage's damping line, e.g. `damping_ratio = 0.01` or
/// `rayleigh = [0.0, 1e-4]`.
pub fn boom(elements: usize, mass: &str, damping: &str, t_end_s: f64, dt_s: f64) -> String {
    format!(
        r#"title = "Hub with a nodal boom of {elements} elements"
form = "functions"
[[bodies]]
name = "hub"
mass = 1000.0
inertia = [3000.0, 1500.0, 2000.0]
position = [0, 0, 0]
[[appendages]]
name = "boom"
kind = "beam"
body = "hub"
root = [0, 0.8, 0]
direction = [0, 1, 0]
bending = [[1, 0, 0], [0, 0, 1]]
length = 10.0
mass_per_length = 2.0
EI = [2000.0, 2000.0]
elements = {elements}
mass = "{mass}"
{damping}
[initial]
omega = [0.5, 0.0, 0.02]
[integration]
t_end = {t_end_s}
dt = {dt_s}
"#
    )
}
