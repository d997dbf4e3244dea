//! # sam: attitude motions of torque-free, deformable spacecraft
//!
//! A revival of Roth & Kane's SAM (Satellite Attitude Motions, 1976). A system S of rigid
//! bodies and particles, joined by springs and dampers, is described once in a TOML file;
//! sam derives everything the equations of motion need, integrates them, and reports.
//!
//! The crate reads in the order the physics flows:
//!
//! - [`input`] → [`model`]: the file as written, then the checked system; [`overrides`]
//!   changes parameters and initial conditions of the file as written (sweeps);
//! - [`expr`], [`jet`], [`forces`]: the user's functions and their derivatives in q;
//! - [`mass`]: mass properties of S for S* (I, h_u, M_ur and derivatives);
//! - [`beam`], [`appendage`]: flexible booms from their engineering data (finite elements,
//!   foreshortening, cantilever modes), as mass points with positions polynomial in q;
//! - [`linear`] (SAM's model, linearized in q) and [`exact`] (nonlinear in q), behind the
//!   [`engine::Engine`] trait, with Jacobian-vector products by dual numbers
//!   ([`jacobian`]); [`compare`] runs both;
//! - [`attitude`]: Euler parameters;
//! - [`integrate`]: DOP853 on a fixed output grid; [`advice`]: what to do when a run fails;
//! - [`summary`], [`output`], [`plot`], [`report`]: figures, tables, plots, the HTML report;
//!   [`target`]: output paths checked before any work;
//!   [`units`]: the coordinates' units and numbers as people read them;
//! - [`sweep`]: design sweeps and Monte Carlo over many cases, on every core;
//! - [`problems`]: shared test problems with known answers (tests and benchmarks).
//!
//! ```
//! let system = sam::model::System::from_toml_str(sam::problems::NUTATION_DAMPER, "nutation_damper.toml").unwrap();
//! let engine = sam::linear::LinearModel::new(&system);
//! let mut settings = *system.integration();
//! settings.t_end_s = 10.0;
//! let traj = sam::integrate::integrate(&engine, &settings, &mut |_| {}).unwrap();
//! assert!((traj.rows[0].alpha_deg - 13.86).abs() < 0.01);
//! ```

#![warn(missing_docs)]
#![allow(
    clippy::needless_range_loop,
    reason = "index loops over r, s, i, j mirror the paper's index notation"
)]

pub mod advice;
pub mod appendage;
pub mod attitude;
pub mod beam;
pub mod check;
pub mod compare;
pub mod engine;
pub mod equilibrium;
pub mod error;
pub mod exact;
pub mod expr;
pub mod forces;
pub mod input;
pub mod integrate;
pub mod jacobian;
pub mod jet;
pub mod linear;
pub mod listing;
pub mod mass;
pub mod model;
pub mod output;
pub mod overrides;
pub mod plot;
pub mod problems;
pub mod report;
pub mod run;
pub mod scalar;
pub mod stability;
pub mod summary;
pub mod sweep;
pub mod table_file;
pub mod table_read;
pub mod target;
pub mod time_scales;
pub mod units;
pub mod work;

pub use error::{Result, SamError};
