//! `sam stability`: eigenvalues and verdicts about the simple spins, and design charts
//! (the work is in `sam::stability`).

use crate::args::StabilityArgs;
use crate::signals::AtOnce;
use anyhow::{Context, Result};
use sam::model::System;
use sam::stability::Verdict;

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
    let system = System::from_file(&args.file)?;
    let report = sam::stability::analyse(&system, &options)?;
    signals.writing();
    println!("{}", system.title());
    print!("{}", report.render());
    Ok(())
}

fn cmd_stability_chart(args: &StabilityArgs, options: &sam::stability::Options) -> Result<()> {
    use sam::stability::chart::{chart, read_raw, Range};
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
    let signals = AtOnce::install(format!(
        "the chart was stopped; {} was not written{}",
        out.display(),
        if args.plot.is_some() {
            ", nor the plot"
        } else {
            ""
        }
    ))?;
    let (raw, file) = read_raw(&args.file)?;
    let c = chart(&raw, &file, &ranges, options.axis, options.spin_rad_s)?;
    signals.writing();
    c.write_csv(out)?;
    let count = |v: Option<Verdict>| c.points.iter().filter(|p| p.verdict == v).count();
    println!("{}", c.title);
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
