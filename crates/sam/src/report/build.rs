//! Assembling `sam report`: run the linear model (and, for a functions-form file, the
//! exact one), the rigid-body reference, and gather the echo, the derived quantities, the
//! summaries, the verdict and the figures into one page, headed by its provenance (sam's
//! version, the date, the command line) and closed by the input file itself.
//!
//! Every run is made within [`Options::max_steps`] and polls the caller's stop flag: a
//! stop (SIGINT or SIGTERM in the CLI) ends the report with [`SamError::Stopped`] at a
//! whole row, before anything is written.

use super::html::{html_page, Section};
use super::{derived, echo};
use crate::compare::Comparison;
use crate::engine::{Engine, Model};
use crate::exact::ExactModel;
use crate::integrate::{integrate_with, Control, Trajectory};
use crate::linear::LinearModel;
use crate::model::System;
use crate::output::{write_atomic, write_table};
use crate::plot::{compare_figure, run_figure, to_svg};
use crate::summary::{wrap, Summary};
use crate::units::coordinate_units;
use crate::{Result, SamError};
use std::path::{Path, PathBuf};

/// What a report records besides the system: how it was asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// |Δα| in degrees for the linear-versus-exact verdict.
    pub threshold_deg: f64,
    /// The command line that made the report, as the user typed it (for the record).
    pub command_line: String,
    /// The input file's name, as given.
    pub input_name: String,
    /// The input file's text, embedded in the page as it was read.
    pub input_text: String,
    /// The step budget of each run ([`crate::work::Estimate::max_steps`]: `u64::MAX`,
    /// as with `--force`, lifts it and DOP853's stiffness test).
    pub max_steps: u64,
}

/// A finished report: the page and the runs it shows.
#[derive(Debug, Clone)]
pub struct Report {
    /// The HTML page (self-contained).
    pub html: String,
    /// The runs shown.
    runs: Runs,
    /// The coordinates' names, for the tables.
    names: Vec<String>,
}

/// The linear model's run alone (constants form), or both models' and their comparison.
#[derive(Debug, Clone)]
enum Runs {
    Linear(Trajectory),
    Both(Comparison),
}

impl Report {
    /// Runs `system` and assembles its report; `progress` is told (model, t reached);
    /// `stop` is polled after every step and, once true, ends the build with
    /// [`SamError::Stopped`].
    pub fn build(
        system: &System,
        options: &Options,
        stop: &(dyn Fn() -> bool + Sync),
        progress: &mut dyn FnMut(Model, f64),
    ) -> Result<Report> {
        let names = system.coordinates();
        let units = coordinate_units(system);
        let mut motion = |engine: &dyn Engine, on: &System, model: Model| {
            let mut tell = |t: f64| progress(model, t);
            let mut control = Control {
                max_steps: options.max_steps,
                stop,
                progress: &mut tell,
            };
            let trajectory = integrate_with(engine, on.integration(), &mut control)?;
            if stop() {
                let t_s = trajectory.rows.last().map_or(0.0, |r| r.t_s);
                return Err(SamError::Stopped { model, t_s });
            }
            Ok(trajectory)
        };
        let linear = motion(&LinearModel::new(system), system, Model::Linear)?;
        // The paper's Fig. 2 rigid-body line (see [`crate::compare::rigid_body`]).
        let locked = system.locked();
        let rigid = motion(&LinearModel::new(&locked), &locked, Model::Linear)?;
        let mut sections = vec![
            Section::Text("About this report".into(), provenance(options)),
            Section::Text("Input as sam read it".into(), echo(system)),
            Section::Text("Derived quantities at q = 0".into(), derived(system)),
            Section::Text(
                "Stability of the simple spins (sam stability)".into(),
                crate::stability::summary(system).0,
            ),
            Section::Text(
                "Summary: linear model (SAM)".into(),
                Summary::of(&linear).render(names, &units),
            ),
        ];
        let run = run_figure(
            system.title(),
            system.date(),
            &linear.rows,
            names,
            &units,
            Model::Linear,
            Some(&rigid.rows),
        );
        let mut figures = vec![Section::Figure(
            "Figure: motion of the linear model, with the rigid-body line".into(),
            to_svg(&run)?,
        )];
        let runs = if system.has_functions() {
            let engine = ExactModel::new(system)?;
            let exact = motion(&engine, system, Model::Exact)?;
            let c = Comparison::of(linear, exact, options.threshold_deg);
            sections.push(Section::Text(
                "Summary: exact model".into(),
                Summary::of(&c.exact).render(names, &units),
            ));
            sections.push(Section::Text(
                "Linear versus exact: differences and verdict".into(),
                format!("{}{}\n", c.render(names, &units), wrap(&c.verdict(), 80, 9)),
            ));
            let fig = compare_figure(system.title(), system.date(), &c, names, &units);
            figures.push(Section::Figure(
                "Figure: linear and exact models overlaid, and their difference".into(),
                to_svg(&fig)?,
            ));
            Runs::Both(c)
        } else {
            sections.push(Section::Text(
                "Linear versus exact: differences and verdict".into(),
                format!("{NOT_AVAILABLE}\n"),
            ));
            Runs::Linear(linear)
        };
        sections.extend(figures);
        sections.push(Section::Text(
            format!("Input file: {}", options.input_name),
            options.input_text.clone(),
        ));
        Ok(Report {
            html: html_page(system.title(), &sections),
            runs,
            names: names.to_vec(),
        })
    }

    /// The linear model's motion.
    pub fn linear(&self) -> &Trajectory {
        match &self.runs {
            Runs::Linear(t) => t,
            Runs::Both(c) => &c.linear,
        }
    }

    /// The exact model's motion and the comparison (functions form only).
    pub fn comparison(&self) -> Option<&Comparison> {
        match &self.runs {
            Runs::Linear(_) => None,
            Runs::Both(c) => Some(c),
        }
    }

    /// The verdict on the linearization, one line, or why there is none.
    pub fn verdict(&self) -> String {
        self.comparison()
            .map_or_else(|| format!("verdict: {NOT_AVAILABLE}"), Comparison::verdict)
    }

    /// Writes `report.html`, `linear.csv` and (functions form) `exact.csv` into `dir`,
    /// creating it if needed, each atomically; returns the page's path.
    pub fn write(&self, dir: &Path) -> Result<PathBuf> {
        std::fs::create_dir_all(dir).map_err(|io| SamError::Write {
            path: dir.to_path_buf(),
            io,
        })?;
        write_table(&dir.join("linear.csv"), &self.linear().rows, &self.names)?;
        if let Some(c) = self.comparison() {
            write_table(&dir.join("exact.csv"), &c.exact.rows, &self.names)?;
        }
        let page = dir.join("report.html");
        write_atomic(&page, self.html.as_bytes())?;
        Ok(page)
    }
}

const NOT_AVAILABLE: &str =
    "not available: a constants-form file gives the geometry at q = 0 only, which the \
     exact model cannot use";

/// The report's provenance: sam's version, the date (UTC), the command line, the input.
fn provenance(options: &Options) -> String {
    format!(
        "sam              {}\ndate             {}\ncommand          {}\ninput            {} \
         (embedded at the end of this page)\n",
        env!("CARGO_PKG_VERSION"),
        utc_now(),
        options.command_line,
        options.input_name
    )
}

/// The current date and time, UTC, as `2026-12-14 14:20 UTC`.
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (y, m, d) = civil_from_days((secs / 86_400) as i64);
    let minute = (secs % 86_400) / 60;
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        minute / 60,
        minute % 60
    )
}

/// (year, month, day) of the day `days` after 1970-01-01 in the proleptic Gregorian
/// calendar (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms", civil_from_days).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097); // [0, 146096]
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365; // [0, 399]
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100); // [0, 365]
    let mp = (5 * doy + 2) / 153; // [0, 11], March = 0
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::civil_from_days;

    #[test]
    fn civil_dates_of_known_days() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(59), (1970, 3, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
        // 2026-12-14 is 20 801 days after the epoch.
        assert_eq!(civil_from_days(20_801), (2026, 12, 14));
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
    }
}
