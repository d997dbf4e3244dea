//! Assembling `sam report`: run the linear model (and, for a functions-form file, the
//! exact one beside it, [`crate::compare::to_tables`]), the rigid-body reference, and
//! gather the echo, the derived quantities, the summaries, the verdict and the figures
//! into one page, headed by its provenance (sam's version, the date, the command line)
//! and closed by the input file itself.
//!
//! The tables stream to `DIR/linear.csv` and `DIR/exact.csv` through `.partial` files as
//! the runs go, as `sam run`'s do, and the figures are drawn from those tables as they
//! stream back ([`crate::plot::run_figure_of_table`]), so memory does not grow with the
//! number of rows. The tables' locks are kept, under their final names, until the page is
//! written, so no other sam replaces a table while a figure is drawn from it
//! ([`crate::table_file::TableFile::finish_held`]). Every run is made within [`Options::max_steps`]
//! and polls the caller's stop flag: a stop (SIGINT or SIGTERM in the CLI) ends the report
//! at a whole row, keeps the partial tables and writes no page ([`Report::page`]).

use super::html::{html_page, Section};
use super::{derived, echo};
use crate::compare::{to_tables, Differences};
use crate::engine::Model;
use crate::exact::ExactModel;
use crate::integrate::Control;
use crate::linear::LinearModel;
use crate::model::System;
use crate::output::write_atomic;
use crate::plot::{compare_figure_of_tables, run_figure_of_table, to_svg, TableStats};
use crate::summary::{wrap, Summary};
use crate::table_file::Hold;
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

/// A report written, or stopped on request before its page.
#[derive(Debug, Clone)]
pub struct Report {
    /// The page written, `DIR/report.html`; `None` if a stop came first.
    page: Option<PathBuf>,
    /// The tables: complete, or their `.partial` files if a stop came during the runs.
    pub tables: Vec<PathBuf>,
    /// Rows in each table.
    pub rows: u64,
    /// Whether the tables are complete (renamed into place): false if a stop came during
    /// the runs.
    pub tables_complete: bool,
    /// Set if a stop ended the report: the model being integrated and the time of its
    /// last whole row, s.
    pub stopped: Option<(Model, f64)>,
    /// The differences between the models (functions form, complete runs).
    pub differences: Option<Differences>,
    /// The HTML page (self-contained; empty if stopped).
    pub html: String,
}

/// The motion of the linear model alone (constants form) or of both, streamed to disk.
struct Motion {
    summaries: Vec<Summary>,
    differences: Option<Differences>,
    tables: Vec<PathBuf>,
    rows: u64,
    complete: bool,
    /// The complete tables' locks, held until the page is written: the figures are drawn
    /// from these tables, and no other sam may replace them meanwhile.
    _hold: Vec<Hold>,
}

impl Report {
    /// Runs `system` into `dir` (created if needed): the tables `linear.csv` and (functions
    /// form) `exact.csv`, then the page `report.html`, each through its `.partial` file.
    /// `progress` is told (model, t reached); `stop` is polled after every step and, once
    /// true, ends the report at a whole row (see [`Report::page`]).
    pub fn write(
        system: &System,
        options: &Options,
        dir: &Path,
        stop: &(dyn Fn() -> bool + Sync),
        progress: &mut dyn FnMut(Model, f64),
    ) -> Result<Report> {
        std::fs::create_dir_all(dir).map_err(|io| SamError::Write {
            path: dir.to_path_buf(),
            io,
        })?;
        let names = system.coordinates();
        let units = coordinate_units(system);
        let motion = motion(system, options, dir, stop, progress)?;
        let mut report = Report {
            page: None,
            tables: motion.tables.clone(),
            rows: motion.rows,
            tables_complete: motion.complete,
            stopped: None,
            differences: motion.differences.clone(),
            html: String::new(),
        };
        let model = if system.has_functions() {
            Model::Exact
        } else {
            Model::Linear
        };
        if !motion.complete {
            let t_s = motion.summaries[0].t_end_s;
            report.stopped = Some((model, t_s));
            return Ok(report);
        }
        // The paper's Fig. 2 rigid-body line (see [`crate::compare::rigid_body`]).
        let mut quiet = |_: f64| {};
        let mut control = Control {
            max_steps: options.max_steps,
            stop,
            progress: &mut quiet,
        };
        let rigid = crate::run::rigid_body_alpha(system, &mut control)?;
        if stop() {
            report.stopped = Some((Model::Linear, rigid.last().map_or(0.0, |p| p.0)));
            return Ok(report);
        }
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
                motion.summaries[0].render(names, &units),
            ),
        ];
        let linear_stats = TableStats {
            rows: motion.rows,
            peaks: motion.summaries[0].q_max_abs.clone(),
        };
        let run = run_figure_of_table(
            system.title(),
            system.date(),
            &motion.tables[0],
            &linear_stats,
            &units,
            Model::Linear,
            Some(rigid),
        )?;
        let mut figures = vec![Section::Figure(
            "Figure: motion of the linear model, with the rigid-body line".into(),
            to_svg(&run)?,
        )];
        match (&motion.differences, motion.summaries.get(1)) {
            (Some(d), Some(exact)) => {
                sections.push(Section::Text(
                    "Summary: exact model".into(),
                    exact.render(names, &units),
                ));
                sections.push(Section::Text(
                    "Linear versus exact: differences and verdict".into(),
                    format!("{}{}\n", d.render(names, &units), wrap(&d.verdict(), 80, 9)),
                ));
                let stats = TableStats {
                    rows: motion.rows,
                    peaks: (linear_stats.peaks.iter().zip(&exact.q_max_abs))
                        .map(|(a, b)| a.max(*b))
                        .collect(),
                };
                let fig = compare_figure_of_tables(
                    system.title(),
                    system.date(),
                    [&motion.tables[0], &motion.tables[1]],
                    &stats,
                    d.threshold_deg,
                    &units,
                )?;
                figures.push(Section::Figure(
                    "Figure: linear and exact models overlaid, and their difference".into(),
                    to_svg(&fig)?,
                ));
            }
            _ => sections.push(Section::Text(
                "Linear versus exact: differences and verdict".into(),
                format!("{NOT_AVAILABLE}\n"),
            )),
        }
        sections.extend(figures);
        sections.push(Section::Text(
            format!("Input file: {}", options.input_name),
            options.input_text.clone(),
        ));
        report.html = html_page(system.title(), &sections);
        let page = dir.join("report.html");
        write_atomic(&page, report.html.as_bytes())?;
        report.page = Some(page);
        Ok(report)
    }

    /// The page written, or [`SamError::Stopped`] if a stop came first (the tables, or
    /// their `.partial` files, are in [`Report::tables`]).
    pub fn page(&self) -> Result<&Path> {
        match (&self.page, self.stopped) {
            (Some(p), _) => Ok(p),
            (None, Some((model, t_s))) => Err(SamError::Stopped { model, t_s }),
            (None, None) => Err(SamError::Stopped {
                model: Model::Linear,
                t_s: 0.0,
            }),
        }
    }

    /// The verdict on the linearization, one line, or why there is none.
    pub fn verdict(&self) -> String {
        self.differences
            .as_ref()
            .map_or_else(|| format!("verdict: {NOT_AVAILABLE}"), Differences::verdict)
    }
}

/// The runs of the report, streamed into `dir`.
fn motion(
    system: &System,
    options: &Options,
    dir: &Path,
    stop: &(dyn Fn() -> bool + Sync),
    progress: &mut dyn FnMut(Model, f64),
) -> Result<Motion> {
    let settings = system.integration();
    let linear_csv = dir.join("linear.csv");
    if system.has_functions() {
        let engine = ExactModel::new(system)?;
        let exact_csv = dir.join("exact.csv");
        let mut tell = |t: f64| progress(Model::Exact, t);
        let mut control = Control {
            max_steps: options.max_steps,
            stop,
            progress: &mut tell,
        };
        let pair = to_tables(
            system,
            &engine,
            settings,
            [&linear_csv, &exact_csv],
            options.threshold_deg,
            &mut control,
        )?;
        let [l, e] = pair.summaries;
        Ok(Motion {
            summaries: vec![l, e],
            differences: Some(pair.differences),
            tables: pair.tables.to_vec(),
            rows: pair.rows,
            complete: pair.complete,
            _hold: pair.hold.to_vec(),
        })
    } else {
        let mut tell = |t: f64| progress(Model::Linear, t);
        let mut control = Control {
            max_steps: options.max_steps,
            stop,
            progress: &mut tell,
        };
        let run = crate::run::to_table(
            &LinearModel::new(system),
            system,
            settings,
            &linear_csv,
            &mut control,
        )?;
        Ok(Motion {
            summaries: vec![run.summary],
            differences: None,
            tables: vec![run.table],
            rows: run.stats.rows,
            complete: run.complete,
            _hold: vec![run.hold],
        })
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
