//! `sam stability`: eigenvalues and verdicts about the simple spins, and design charts
//! (the work is in `sam::stability`). A chart's table streams to `CHART.csv.partial`, one
//! row per point in the chart's order as the points finish, and is renamed to `CHART.csv`
//! when complete; a SIGINT or SIGTERM keeps the points finished ([`crate::signals`]).

use crate::args::StabilityArgs;
use crate::signals::AtOnce;
use anyhow::{Context, Result};
use sam::model::System;
use sam::stability::Verdict;
use sam::table_file::TableFile;
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

fn stability_options(axis: Option<usize>, spin: Option<f64>) -> Result<sam::stability::Options> {
    let axis = match axis {
        Some(k @ 1..=3) => Some(k - 1),
        Some(k) => anyhow::bail!("--axis must be 1, 2 or 3, found {k}"),
        None => None,
    };
    Ok(sam::stability::Options {
        axis,
        spin_rad_s: spin,
    })
}

/// Runs `sam stability`.
pub fn cmd_stability(args: &StabilityArgs) -> Result<()> {
    let options = stability_options(args.axis, args.spin)?;
    if !args.vary.is_empty() {
        return cmd_stability_chart(args, &options);
    }
    // Nothing is written before the analysis ends, so Ctrl-C may end it at once.
    let signals = AtOnce::install("the analysis was stopped; nothing was written".into())?;
    anyhow::ensure!(
        args.output.is_none() && args.plot.is_none(),
        "-o and --plot belong to a design chart: give --vary NAME=LO..HI:N too"
    );
    let working =
        crate::terminal::Working::new(format!("analysing {}", args.file.display()), args.quiet);
    let system = System::from_file(&args.file)?;
    let report = sam::stability::analyse(&system, &options)?;
    drop(working);
    signals.writing();
    if !args.quiet {
        println!("{}", system.title());
    }
    print!("{}", report.render());
    Ok(())
}

/// The chart's table as it is written, shared by the workers' rows, the signal watcher
/// and the end of the command; `None` once taken.
type Shared = Arc<Mutex<Option<TableFile>>>;

fn lock(table: &Shared) -> MutexGuard<'_, Option<TableFile>> {
    table.lock().unwrap_or_else(PoisonError::into_inner)
}

/// A chart stopped or failed: `table` keeps its whole rows in `CHART.csv.partial`, or is
/// removed if it holds no point. "12 of 40 points finished are kept in C.csv.partial"
/// (`total` points), or None.
fn keep(table: TableFile, total: usize) -> Option<String> {
    let (partial, kept) = table.keep_whole_rows();
    if kept == 0 {
        let _ = std::fs::remove_file(&partial);
        return None;
    }
    Some(format!(
        "{kept} of {} finished {} kept in {}",
        sam::units::count(total as u64, "point", "points"),
        sam::units::is_are(kept),
        partial.display()
    ))
}

fn cmd_stability_chart(args: &StabilityArgs, options: &sam::stability::Options) -> Result<()> {
    use sam::stability::chart::{chart_streamed, read_raw, Chart, Range};
    let ranges = args
        .vary
        .iter()
        .map(|v| Range::parse(v))
        .collect::<Result<Vec<_>, _>>()?;
    let out = args
        .output
        .as_ref()
        .context("a design chart (--vary) needs -o CHART.csv for its table")?;
    sam::target::check_file("-o", out, &[&args.file])?;
    crate::check_plot(args.plot.as_deref(), &[&args.file], &[("-o", out)])?;
    let total = ranges
        .iter()
        .fold(1_usize, |n, r| n.saturating_mul(r.points));
    let not_written = format!(
        "{} was not written{}",
        out.display(),
        if args.plot.is_some() {
            ", nor the plot"
        } else {
            ""
        }
    );
    let shared: Shared = Arc::new(Mutex::new(None));
    // A signal ends sam at once: the watcher takes the table (so no row is half written),
    // keeps the points finished and never gives the table back before the program ends.
    let signals = AtOnce::install_with({
        let shared = Arc::clone(&shared);
        let not_written = not_written.clone();
        move || {
            let mut taken = lock(&shared);
            let kept = taken.take().and_then(|t| keep(t, total));
            std::mem::forget(taken);
            match kept {
                Some(kept) => format!("the chart was stopped; the {kept}; {not_written}"),
                None => format!(
                    "the chart was stopped before a point was finished; nothing was kept and \
                     {not_written}"
                ),
            }
        }
    })?;
    let (raw, file) = read_raw(&args.file)?;
    // Each point's row goes to CHART.csv.partial as soon as it and those before it are done.
    *lock(&shared) = Some(TableFile::create_lines(out, &Chart::csv_header(&ranges))?);
    let mut row = |p: &sam::stability::chart::ChartPoint| match lock(&shared).as_mut() {
        Some(table) => table.write_line(&Chart::csv_row(p)),
        None => Ok(()),
    };
    let c = chart_streamed(
        &raw,
        &file,
        &ranges,
        options.axis,
        options.spin_rad_s,
        &mut row,
    );
    signals.writing();
    let table = lock(&shared)
        .take()
        .context("the chart's table was taken before it was complete")?;
    let c = match c {
        Ok(c) => c,
        Err(e) => match keep(table, total) {
            // A failure mid-chart keeps the points before it, as a stop does.
            Some(kept) => anyhow::bail!("{e}\nThe chart's first {kept}"),
            None => return Err(e.into()),
        },
    };
    // The lock is kept, under the final name, until the plot is written.
    let (_, _hold) = table.finish_held()?;
    let count = |v: Option<Verdict>| c.points.iter().filter(|p| p.verdict == v).count();
    if !args.quiet {
        println!("{}", c.title);
    }
    let line = format!(
        "spin about b{}, {}: {} unstable, {} asymptotically stable, {} critical, {} marginal, {} \
         without a simple spin",
        c.axis + 1,
        sam::units::count(c.points.len() as u64, "point", "points"),
        count(Some(Verdict::Unstable)),
        count(Some(Verdict::AsymptoticallyStable)),
        count(Some(Verdict::Critical)),
        count(Some(Verdict::Marginal)),
        count(None)
    );
    print!("{}", sam::summary::labelled("chart", &line));
    println!("table            {}", out.display());
    if let Some(p) = &args.plot {
        sam::stability::figure::write_chart_figure(&c, p)?;
        println!("plot             {}", p.display());
    }
    Ok(())
}
