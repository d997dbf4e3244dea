//! Design charts: the stability of one spin over a grid of parameter values.
//!
//! Each point of the grid is the system file with some parameters (or initial conditions,
//! or the spin rate `spin`) replaced ([`crate::overrides`]), checked again like any file,
//! and analysed about one axis ([`super::analyse`]). The points are independent and run on
//! all cores (rayon; `RAYON_NUM_THREADS` threads if set, capped as a sweep's are), taken in order, so that they can be handed on (to the table being
//! written) in order as they finish ([`chart_streamed`]). A range is written `NAME=LO..HI:N` (N values, evenly spaced) or
//! `NAME=LO..HI:N:log` (geometrically spaced).
//!
//! ```
//! use sam::stability::chart::{chart, Range};
//! let raw: sam::input::RawSystem = toml::from_str(sam::problems::NUTATION_DAMPER).unwrap();
//! let mu = Range::parse("mu=50..500:4:log").unwrap();
//! let c = chart(&raw, "nutation_damper.toml", &[mu], None, None).unwrap();
//! assert_eq!(c.points.len(), 4);
//! assert!(c.to_csv().starts_with("mu,max_re,efold_s,verdict\n"));
//! ```

use super::{analyse, nearest_axis, Options, StabilityError, Verdict};
use crate::error::SamError;
use crate::input::RawSystem;
use crate::model::System;
use crate::overrides::{apply_all, OverrideError, Target};
use crate::units::written;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};

/// The name that varies the spin rate Ω (rad/s) rather than a field of the file.
pub const SPIN: &str = "spin";
/// The chart table's columns after the varied values ([`Chart::to_csv`]): no varied
/// quantity may take one of these names.
pub const CHART_COLUMNS: [&str; 3] = ["max_re", "efold_s", "verdict"];

/// Most points along one range.
pub const MAX_POINTS_PER_RANGE: usize = 10_000;
/// Most points in one chart.
pub const MAX_POINTS: usize = 1_000_000;

/// One varied quantity: N values from LO to HI.
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    /// A parameter or initial condition of the file, or `spin`.
    pub name: String,
    /// First value (SI units of the field).
    pub lo: f64,
    /// Last value.
    pub hi: f64,
    /// Number of values N ≥ 1.
    pub points: usize,
    /// Geometric spacing (LO, HI > 0).
    pub log: bool,
}

/// Why a chart cannot be drawn. All are found before any point is analysed, except a
/// point whose changed file fails its checks.
#[derive(Debug, thiserror::Error)]
pub enum ChartError {
    /// A `--vary` text is malformed.
    #[error("--vary `{spec}`: {reason} (expected NAME=LO..HI:N or NAME=LO..HI:N:log)")]
    Spec {
        /// The text as given.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// No ranges, more than two, or one name twice.
    #[error("{0}")]
    Ranges(String),
    /// A name the file does not have.
    #[error(transparent)]
    Override(#[from] OverrideError),
    /// The file, or the file with a point's values, fails its checks.
    #[error("{}", point_message(.at.as_deref(), .error))]
    Point {
        /// The point, e.g. `mu = 10.5, sigma = 3`; None for the file itself.
        at: Option<String>,
        /// The check that failed (it names the file and field). Not a `source`: the
        /// message already holds it, and a source is printed a second time by the CLI.
        /// Boxed: a chart's result stays small (clippy's result_large_err).
        error: Box<SamError>,
    },
    /// The analysis cannot be made (spin rate, axis).
    #[error(transparent)]
    Stability(#[from] StabilityError),
    /// The chart's table could not be written ([`chart_streamed`]'s sink failed).
    #[error(transparent)]
    Table(Box<SamError>),
    /// The worker threads cannot be started: more asked for (`RAYON_NUM_THREADS`) than
    /// [`crate::sweep::max_threads`], or the system refused them ([`pool`]).
    #[error("{0}")]
    Threads(String),
}

/// The pool a chart's points run on, built as a sweep's is ([`crate::sweep::thread_pool`]):
/// `RAYON_NUM_THREADS` workers, else one per core, and more than
/// [`crate::sweep::max_threads`] refused before any thread starts (rayon's global pool,
/// used before, started as many as `RAYON_NUM_THREADS` said: 100,000 threads on a 2-core
/// machine).
fn pool() -> Result<rayon::ThreadPool, ChartError> {
    use crate::sweep::{SweepError, MAX_THREADS_PER_CORE};
    crate::sweep::thread_pool(None, "RAYON_NUM_THREADS").map_err(|e| match e {
        SweepError::TooManyThreads {
            threads,
            limit,
            cores,
            ..
        } => ChartError::Threads(format!(
            "RAYON_NUM_THREADS {threads}: a design chart starts at most {limit} threads here \
             ({MAX_THREADS_PER_CORE} for each of this machine's {cores} cores); its points are \
             CPU-bound, so more threads than cores only slow it"
        )),
        other => ChartError::Threads(other.to_string()),
    })
}

/// "FILE: field `F`: reason (at the chart's point m_P = -1)".
fn point_message(at: Option<&str>, error: &SamError) -> String {
    match at {
        Some(at) => format!("{error} (at the chart's point {at})"),
        None => error.to_string(),
    }
}

impl Range {
    /// Parses `NAME=LO..HI:N[:log]`.
    pub fn parse(spec: &str) -> Result<Range, ChartError> {
        let err = |reason: &str| ChartError::Spec {
            spec: spec.to_string(),
            reason: reason.to_string(),
        };
        let (name, rest) = spec.split_once('=').ok_or_else(|| err("no `=`"))?;
        let name = name.trim();
        if name.is_empty() {
            return Err(err("no name before `=`"));
        }
        let mut parts = rest.split(':');
        let range = parts.next().unwrap_or("");
        let (lo, hi) = range
            .split_once("..")
            .ok_or_else(|| err("the range needs `LO..HI`"))?;
        let number = |t: &str, what: &str| -> Result<f64, ChartError> {
            let v: f64 = t
                .trim()
                .parse()
                .map_err(|_| err(&format!("{what} `{}` is not a number", t.trim())))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(err(&format!("{what} must be finite")))
            }
        };
        let (lo, hi) = (number(lo, "LO")?, number(hi, "HI")?);
        let n_text = parts.next().ok_or_else(|| err("missing `:N`"))?;
        let points: usize = n_text
            .trim()
            .parse()
            .map_err(|_| err(&format!("N `{}` is not a whole number", n_text.trim())))?;
        if points == 0 {
            return Err(err("N must be at least 1"));
        }
        if points > MAX_POINTS_PER_RANGE {
            return Err(err(&format!("N must be at most {MAX_POINTS_PER_RANGE}")));
        }
        let log = match parts.next().map(str::trim) {
            None => false,
            Some("log") => true,
            Some(other) => return Err(err(&format!("unknown spacing `{other}` (only `log`)"))),
        };
        if parts.next().is_some() {
            return Err(err("too many `:` fields"));
        }
        if !(lo < hi || (points == 1 && lo == hi)) {
            return Err(err("LO must be less than HI"));
        }
        if log && lo <= 0.0 {
            return Err(err("a log range needs LO > 0"));
        }
        Ok(Range {
            name: name.to_string(),
            lo,
            hi,
            points,
            log,
        })
    }

    /// The N values, LO first and HI last.
    pub fn values(&self) -> Vec<f64> {
        let n = self.points;
        if n == 1 {
            return vec![self.lo];
        }
        (0..n)
            .map(|i| {
                let f = i as f64 / (n - 1) as f64;
                if i == n - 1 {
                    self.hi
                } else if self.log {
                    self.lo * (self.hi / self.lo).powf(f)
                } else {
                    self.lo + (self.hi - self.lo) * f
                }
            })
            .collect()
    }
}

/// One point of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartPoint {
    /// The values of the ranges, in order.
    pub values: Vec<f64>,
    /// The largest real part, 1/s (NaN if no simple spin exists at this point).
    pub max_re_per_s: f64,
    /// 1/|max Re|, s, if unstable or asymptotically stable.
    pub efold_s: Option<f64>,
    /// The verdict; None if no simple spin exists at this point.
    pub verdict: Option<Verdict>,
}

/// A design chart: the spin about one axis over a grid of values.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// The system's title.
    pub title: String,
    /// The axis, 0, 1 or 2.
    pub axis: usize,
    /// The ranges (one or two).
    pub ranges: Vec<Range>,
    /// Points in row-major order: the last range varies fastest.
    pub points: Vec<ChartPoint>,
}

/// Reads a system file as written (for [`chart`]); the name to use in messages with it.
pub fn read_raw(path: &std::path::Path) -> crate::Result<(RawSystem, String)> {
    let file = path.display().to_string();
    let text = crate::input::read::read_text(path, &file)?;
    Ok((parse_raw(&text, &file)?, file))
}

/// Parses a system's TOML text as written (for [`chart`]); `file` names it in messages.
pub fn parse_raw(text: &str, file: &str) -> crate::Result<RawSystem> {
    RawSystem::from_toml(text, file)
}

/// Analyses the spin about `axis` (default: the principal axis nearest ω(0)) at every
/// point of the grid the ranges span; `spin_rad_s` as in [`Options`] unless `spin` varies.
pub fn chart(
    raw: &RawSystem,
    file: &str,
    ranges: &[Range],
    axis: Option<usize>,
    spin_rad_s: Option<f64>,
) -> Result<Chart, ChartError> {
    chart_streamed(raw, file, ranges, axis, spin_rad_s, &mut |_| Ok(()))
}

/// A chart's point handed on as soon as it, and every point before it, is done.
pub type Sink<'a> = dyn FnMut(&ChartPoint) -> crate::Result<()> + Send + 'a;

/// [`chart`], handing each point to `sink` in the order of [`Chart::points`] as soon as
/// it and every point before it are analysed (`sam stability --vary` appends each to its
/// table, [`Chart::csv_row`]). The points run in parallel but are taken in order, so
/// what `sink` has been given is always the grid's first points, however the work is
/// stopped. A point that fails (or a `sink` that fails, [`ChartError::Table`]) ends the
/// chart: no point after it is begun, the ones before it are finished and handed on,
/// and its error is returned.
pub fn chart_streamed(
    raw: &RawSystem,
    file: &str,
    ranges: &[Range],
    axis: Option<usize>,
    spin_rad_s: Option<f64>,
    sink: &mut Sink<'_>,
) -> Result<Chart, ChartError> {
    if ranges.is_empty() || ranges.len() > 2 {
        return Err(ChartError::Ranges(format!(
            "a chart varies one or two quantities, {} given",
            ranges.len()
        )));
    }
    if let Some(r) = ranges
        .iter()
        .find(|r| CHART_COLUMNS.contains(&r.name.as_str()))
    {
        return Err(ChartError::Ranges(format!(
            "--vary {}: `{}` is the name of a column of the chart's table ({}); a varied \
             parameter of that name would make two columns of it: rename the parameter",
            r.name,
            r.name,
            CHART_COLUMNS.join(", ")
        )));
    }
    if ranges.len() == 2 && ranges[0].name == ranges[1].name {
        return Err(ChartError::Ranges(format!(
            "`{}` is varied twice",
            ranges[0].name
        )));
    }
    if spin_rad_s.is_some() && ranges.iter().any(|r| r.name == SPIN) {
        return Err(ChartError::Ranges(
            "--spin and --vary spin=… both set the spin rate Ω: give one (drop --spin to \
             chart over the range of spin, or drop spin from --vary to analyse at the one \
             rate of --spin)"
                .to_string(),
        ));
    }
    let total: usize = ranges.iter().map(|r| r.points).product();
    if total > MAX_POINTS {
        let sizes: Vec<String> = ranges.iter().map(|r| r.points.to_string()).collect();
        return Err(ChartError::Ranges(format!(
            "--vary: a chart has at most {MAX_POINTS} points, this one {} = {total}; give \
             fewer points (the N of NAME=LO..HI:N), or chart a narrower range in parts",
            sizes.join(" × ")
        )));
    }
    for r in ranges.iter().filter(|r| r.name != SPIN) {
        Target::resolve(raw, file, &r.name)?;
    }
    if let Some(k) = axis.filter(|&k| k > 2) {
        return Err(StabilityError::Axis(k + 1).into());
    }
    let pool = pool()?;
    let base = System::from_raw(raw, file).map_err(|error| ChartError::Point {
        at: None,
        error: Box::new(error),
    })?;
    let axis = axis.unwrap_or_else(|| nearest_axis(&base));
    let grid: Vec<Vec<f64>> = match ranges {
        [a] => a.values().into_iter().map(|x| vec![x]).collect(),
        [a, b] => {
            let bv = b.values();
            a.values()
                .into_iter()
                .flat_map(|x| bv.iter().map(move |&y| vec![x, y]))
                .collect()
        }
        _ => Vec::new(),
    };
    let point = |values: &Vec<f64>| point(raw, file, ranges, values, axis, spin_rad_s);
    // The corners first, one by one: a range that breaks the file fails before the work.
    let last = grid.len() - 1;
    let nb = ranges.last().map_or(1, |r| r.points);
    let corners = [0, nb - 1, last + 1 - nb, last];
    for &c in &corners {
        point(&grid[c])?;
    }
    let points = pool.install(|| in_order(&grid, &point, sink))?;
    Ok(Chart {
        title: base.title().to_string(),
        axis,
        ranges: ranges.to_vec(),
        points,
    })
}

/// The points finished, and what is waiting for the points before it.
struct Ordered<'s, 'a> {
    /// The next point to hand on.
    next: usize,
    /// Points done ahead of `next` (at most about one per thread).
    waiting: BTreeMap<usize, ChartPoint>,
    /// The points handed on, in order.
    points: Vec<ChartPoint>,
    /// The first point that failed (by index), with its error.
    failed: Option<(usize, ChartError)>,
    sink: &'s mut Sink<'a>,
}

impl Ordered<'_, '_> {
    /// Records `result` of point `k` and hands on every point now in order.
    fn done(&mut self, k: usize, result: Result<ChartPoint, ChartError>) {
        match result {
            Ok(p) => {
                self.waiting.insert(k, p);
            }
            Err(e) => self.fail(k, e),
        }
        let end = self.failed.as_ref().map_or(usize::MAX, |(f, _)| *f);
        while self.next < end {
            let Some(p) = self.waiting.remove(&self.next) else {
                break;
            };
            if let Err(e) = (self.sink)(&p) {
                let at = self.next;
                self.fail(at, ChartError::Table(Box::new(e)));
                break;
            }
            self.points.push(p);
            self.next += 1;
        }
    }

    /// Keeps the failure of the earliest point.
    fn fail(&mut self, k: usize, e: ChartError) {
        if self.failed.as_ref().is_none_or(|(f, _)| k < *f) {
            self.failed = Some((k, e));
        }
    }
}

/// Analyses every point of `grid` on the threads of the current pool ([`pool`]), taking the points in order (each thread
/// takes the next one not yet begun), and hands them to `sink` in order; see
/// [`chart_streamed`].
fn in_order(
    grid: &[Vec<f64>],
    point: &(dyn Fn(&Vec<f64>) -> Result<ChartPoint, ChartError> + Sync),
    sink: &mut Sink<'_>,
) -> Result<Vec<ChartPoint>, ChartError> {
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let ordered = Mutex::new(Ordered {
        next: 0,
        waiting: BTreeMap::new(),
        points: Vec::with_capacity(grid.len()),
        failed: None,
        sink,
    });
    let work = || loop {
        if failed.load(Ordering::Relaxed) {
            break;
        }
        let k = next.fetch_add(1, Ordering::Relaxed);
        let Some(values) = grid.get(k) else {
            break;
        };
        let result = point(values);
        let mut o = ordered.lock().unwrap_or_else(PoisonError::into_inner);
        o.done(k, result);
        if o.failed.is_some() {
            failed.store(true, Ordering::Relaxed);
        }
    };
    let threads = rayon::current_num_threads().clamp(1, grid.len().max(1));
    rayon::scope(|s| {
        for _ in 0..threads {
            s.spawn(|_| work());
        }
    });
    let o = ordered.into_inner().unwrap_or_else(PoisonError::into_inner);
    match o.failed {
        Some((_, e)) => Err(e),
        None => Ok(o.points),
    }
}

/// "mu = 10.5, sigma = 3": the point's values as a person writes them ([`written`]:
/// `m_P = -1e-300`, where `{v}` wrote 300 digits).
fn describe(ranges: &[Range], values: &[f64]) -> String {
    ranges
        .iter()
        .zip(values)
        .map(|(r, &v)| format!("{} = {}", r.name, written(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn point(
    raw: &RawSystem,
    file: &str,
    ranges: &[Range],
    values: &[f64],
    axis: usize,
    spin_rad_s: Option<f64>,
) -> Result<ChartPoint, ChartError> {
    let mut spin = spin_rad_s;
    let mut changes = Vec::new();
    for (r, &v) in ranges.iter().zip(values) {
        if r.name == SPIN {
            spin = Some(v);
        } else {
            changes.push((r.name.clone(), v));
        }
    }
    let changed = apply_all(raw, file, &changes)?;
    let system = System::from_raw(&changed, file).map_err(|error| ChartError::Point {
        at: Some(describe(ranges, values)),
        error: Box::new(error),
    })?;
    let options = Options {
        axis: Some(axis),
        spin_rad_s: spin,
    };
    let report = analyse(&system, &options)?;
    let sp = report.axes.first().and_then(|a| a.spectrum());
    Ok(ChartPoint {
        values: values.to_vec(),
        max_re_per_s: sp.map_or(f64::NAN, |s| s.max_re_per_s),
        efold_s: sp.and_then(|s| s.efold_s()),
        verdict: sp.map(|s| s.verdict),
    })
}

impl Chart {
    /// The table: one row per point, the values, `max_re` (1/s), `efold_s` (s; `inf` if
    /// critical or marginal) and `verdict` (`unstable`, `asymptotically_stable`,
    /// `critical`, `marginal`, or `no_simple_spin`).
    pub fn to_csv(&self) -> String {
        let mut s = Chart::csv_header(&self.ranges);
        for p in &self.points {
            s.push_str(&Chart::csv_row(p));
        }
        s
    }

    /// The table's first line (newline included): the ranges' names, then
    /// [`CHART_COLUMNS`].
    pub fn csv_header(ranges: &[Range]) -> String {
        let mut s = String::new();
        for r in ranges {
            let _ = write!(s, "{},", r.name);
        }
        s.push_str(&CHART_COLUMNS.join(","));
        s.push('\n');
        s
    }

    /// The table's line of point `p` (newline included), as [`Chart::to_csv`] writes it.
    pub fn csv_row(p: &ChartPoint) -> String {
        let mut s = String::new();
        // As written (`1e-300`, shortest round trip), as the motion tables write numbers.
        for &v in &p.values {
            let _ = write!(s, "{},", written(v));
        }
        let efold = match (p.verdict, p.efold_s) {
            (None, _) => "nan".to_string(),
            (Some(_), None) => "inf".to_string(),
            (Some(_), Some(t)) => format!("{t:.9e}"),
        };
        let verdict = p
            .verdict
            .map_or("no_simple_spin".to_string(), |v| v.token());
        let _ = writeln!(s, "{:.9e},{efold},{verdict}", p.max_re_per_s);
        s
    }

    /// Writes [`Chart::to_csv`] to `path`, atomically.
    pub fn write_csv(&self, path: &std::path::Path) -> crate::Result<()> {
        crate::output::write_atomic(path, self.to_csv().as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::{in_order, ChartError, ChartPoint};
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn at(values: &[f64]) -> ChartPoint {
        ChartPoint {
            values: values.to_vec(),
            max_re_per_s: values[0],
            efold_s: None,
            verdict: None,
        }
    }

    /// 300 points whose work shrinks with their index, so later points finish first:
    /// they are still handed on in order.
    #[test]
    fn regress_points_are_handed_on_in_order_however_they_finish() {
        let grid: Vec<Vec<f64>> = (0..300).map(|k| vec![k as f64]).collect();
        let point = |v: &Vec<f64>| -> Result<ChartPoint, ChartError> {
            std::thread::sleep(std::time::Duration::from_micros(300 - v[0] as u64));
            Ok(at(v))
        };
        let mut seen = Vec::new();
        let points = in_order(&grid, &point, &mut |p| {
            seen.push(p.values[0]);
            Ok(())
        })
        .expect("chart");
        let order: Vec<f64> = (0..300).map(f64::from).collect();
        assert_eq!(seen, order);
        assert_eq!(
            points.iter().map(|p| p.values[0]).collect::<Vec<_>>(),
            order
        );
    }

    /// A point that fails ends the chart: every point before it is handed on, none after
    /// it, few are begun after it, and its error is returned.
    #[test]
    fn err_a_failing_point_keeps_the_points_before_it_and_begins_few_after() {
        let grid: Vec<Vec<f64>> = (0..1000).map(|k| vec![k as f64]).collect();
        let begun = AtomicUsize::new(0);
        let point = |v: &Vec<f64>| -> Result<ChartPoint, ChartError> {
            begun.fetch_add(1, Ordering::Relaxed);
            if v[0] == 100.0 {
                return Err(ChartError::Ranges("point 100 fails".into()));
            }
            Ok(at(v))
        };
        let mut seen = Vec::new();
        let err = in_order(&grid, &point, &mut |p| {
            seen.push(p.values[0]);
            Ok(())
        })
        .expect_err("fails");
        assert_eq!(err.to_string(), "point 100 fails");
        assert_eq!(seen, (0..100).map(f64::from).collect::<Vec<_>>());
        let threads = rayon::current_num_threads();
        assert!(begun.load(Ordering::Relaxed) <= 101 + threads, "{begun:?}");
    }

    /// A sink that fails (a full disk) ends the chart with its error.
    #[test]
    fn err_a_failing_sink_ends_the_chart_with_its_error() {
        let grid: Vec<Vec<f64>> = (0..50).map(|k| vec![k as f64]).collect();
        let point = |v: &Vec<f64>| -> Result<ChartPoint, ChartError> { Ok(at(v)) };
        let mut n = 0;
        let err = in_order(&grid, &point, &mut |_| {
            n += 1;
            if n == 10 {
                return Err(crate::SamError::Write {
                    path: "c.csv.partial".into(),
                    io: std::io::Error::other("disk full"),
                });
            }
            Ok(())
        })
        .expect_err("fails");
        assert!(matches!(err, ChartError::Table(_)), "{err}");
        assert_eq!(n, 10);
    }
}
