//! `sam sweep`: runs a design sweep or Monte Carlo on every core, one shard of it, or
//! merges shard tables. The work is in [`sam::sweep`]; this parses, reports and draws.

use crate::args::{self, SweepArgs};
use crate::signals::Signals;
use anyhow::{bail, ensure, Context, Result};
use sam::sweep::{store, table, Shard, SweepPlan};
use sam::target::check_file;
use std::path::{Path, PathBuf};

/// Runs `sam sweep`.
pub fn cmd_sweep(args: &SweepArgs) -> Result<()> {
    if args.merge {
        return merge(args);
    }
    ensure!(
        args.inputs.len() == 1,
        "sam sweep takes one sweep file (several tables only with --merge)"
    );
    let file = &args.inputs[0];
    let plan = SweepPlan::from_file(file)?.with_tolerances(&args.tolerances.settings())?;
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(|r| anyhow::anyhow!("--shard {r}"))?,
        None => Shard::ALL,
    };
    if let Some(n) = args.threads {
        ensure!(n >= 1, "--threads must be at least 1");
    }
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(file, shard));
    let inputs = [file.as_path(), Path::new(&plan.system_file)];
    check_file("-o", &out, &inputs)?;
    if let Some(dir) = &args.tables {
        // Every case's table (and its .partial) is checked: none may be an input.
        let names = sam::sweep::case_table_names(&plan, shard.range(plan.len()));
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        sam::target::check_folder("--tables", dir, &names, &inputs)?;
        // Nor may -o be one of them (the sweep would wait on its own table's lock).
        if let Some(name) = out.file_name().and_then(|n| n.to_str()) {
            if names.contains(&name) {
                sam::target::check_distinct(&[("-o", &out), ("--tables", &dir.join(name))])?;
            }
        }
    }
    check_plot_args(&plan, args, &inputs)?;
    if let Some(p) = &args.plot {
        sam::target::check_distinct(&[("-o", &out), ("--plot", p)])?;
    }
    let range = shard.range(plan.len());
    let estimate = plan.estimate(shard);
    estimate
        .check(args.force)
        .map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    println!("sweep            {} ({})", file.display(), describe(&plan));
    if shard != Shard::ALL {
        println!(
            "shard            {shard}: cases {}..{} ({} cases)",
            range.start,
            range.end,
            range.len()
        );
    }
    print!("{}", sam::summary::labelled("work", &work_line(&estimate)));
    let signals = Signals::install()?;
    let bar = crate::terminal::cases_bar(range.len() as u64, args.quiet);
    let started = std::time::Instant::now();
    let options = sam::sweep::RunOptions {
        out: out.clone(),
        shard,
        threads: args.threads,
        tables: args.tables.clone(),
        force: args.force,
    };
    let report = sam::sweep::run(&plan, &options, &|| signals.stop(), &|done, _| {
        if let Some(b) = &bar {
            b.set_position(done as u64);
        }
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let report = report?;
    let seconds = started.elapsed().as_secs_f64();
    let ran = report.done - report.resumed;
    if report.resumed > 0 {
        println!(
            "resumed          {} already in {}",
            cases(report.resumed),
            report.resumed_from.display()
        );
    }
    if report.stopped {
        let partial = store::partial_path(&out);
        signals.check(|signal| {
            format!(
                "interrupted by {signal}: {} of {} cases are done and kept in {} ({ran} run now; \
                 the cases running were stopped and will run again); {} was not written. To \
                 resume, run the same command again: {}",
                report.done,
                report.cases,
                partial.display(),
                out.display(),
                args::command_line()
            )
        })?;
        bail!("the sweep stopped before every case was done");
    }
    println!(
        "ran              {} in {seconds:.2} s on {} thread{} ({:.1} cases/s)",
        cases(ran),
        report.threads,
        if report.threads == 1 { "" } else { "s" },
        ran as f64 / seconds.max(1e-9)
    );
    let t = table::SweepTable::parse(&report.table).map_err(|e| anyhow::anyhow!(e))?;
    print!("{}", table::summary(&plan, &t));
    println!("table            {}", out.display());
    if let Some(fig) = &args.plot {
        sam::sweep::plot::write(&plan, &t, &args.metric, fig)?;
        println!("plot             {}", fig.display());
    }
    if report.failed > 0 {
        eprintln!(
            "warning: {} failed; their reasons are in the `error` column",
            cases(report.failed)
        );
    }
    Ok(())
}

fn check_plot_args(plan: &SweepPlan, args: &SweepArgs, inputs: &[&Path]) -> Result<()> {
    crate::check_plot(args.plot.as_deref(), inputs, &[])?;
    let metrics = sam::sweep::plot::numeric_metrics(plan);
    ensure!(
        metrics.contains(&args.metric),
        "--metric {}: not a numeric column of this sweep; choose one of {}",
        args.metric,
        metrics.join(", ")
    );
    Ok(())
}

/// "2001 rows a case, at least 24 stability-forced steps (stiffest of 16 sampled: case
/// 12); 4.002e+06 rows in all".
fn work_line(e: &sam::work::SweepEstimate) -> String {
    let models = if e.models == 2 { " and model" } else { "" };
    let stiffest = match &e.stiffest {
        Some((case, _)) => format!(" (stiffest of {} sampled: case {case})", e.sampled),
        None => String::new(),
    };
    format!(
        "{} rows a case{models}, at least {} stability-forced steps{stiffest}; {} rows in all",
        e.rows_per_case,
        sam::units::num(e.min_steps_per_case.ceil(), 3),
        sam::units::num(e.total_rows(), 3)
    )
}

fn describe(plan: &SweepPlan) -> String {
    let shape = plan.grid_shape();
    let mut parts = Vec::new();
    if !shape.is_empty() {
        let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
        parts.push(format!("grid {}", dims.join(" x ")));
    }
    if plan.has_draws() {
        parts.push(format!("{} draws", plan.cases_per_point));
    }
    let names: Vec<&str> = plan.vars.iter().map(|v| v.name.as_str()).collect();
    format!(
        "{}: {} of {}; model {}",
        cases(plan.len()),
        parts.join(" x "),
        names.join(", "),
        plan.model.name()
    )
}

fn default_output(file: &Path, shard: Shard) -> PathBuf {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "sweep".into());
    if shard == Shard::ALL {
        PathBuf::from(format!("{stem}.csv"))
    } else {
        PathBuf::from(format!("{stem}.shard-{}-of-{}.csv", shard.k, shard.n))
    }
}

fn merge(args: &SweepArgs) -> Result<()> {
    let Some(out) = &args.output else {
        bail!("--merge needs -o OUT.csv, the table to write");
    };
    for (flag, given) in [
        ("--shard", args.shard.is_some()),
        ("--tables", args.tables.is_some()),
        ("--threads", args.threads.is_some()),
        ("--force", args.force),
        ("--rtol", args.tolerances.rtol.is_some()),
        ("--atol", args.tolerances.atol.is_some()),
    ] {
        ensure!(!given, "{flag} does not apply to --merge");
    }
    let inputs: Vec<&Path> = args.inputs.iter().map(PathBuf::as_path).collect();
    check_file("-o", out, &inputs)?;
    let plan = match &args.plot {
        Some(_) => {
            let side = store::read_part_sidecar(&store::sidecar_path(&args.inputs[0]))?;
            let plan = SweepPlan::from_file(&side.sweep)
                .with_context(|| format!("reading {} to draw the plot", side.sweep))?;
            check_plot_args(&plan, args, &inputs)?;
            if let Some(p) = &args.plot {
                sam::target::check_distinct(&[("-o", out), ("--plot", p)])?;
            }
            Some(plan)
        }
        None => None,
    };
    let cases = store::merge(&args.inputs, out)?;
    println!(
        "merged           {cases} cases from {} parts into {}",
        args.inputs.len(),
        out.display()
    );
    if let (Some(plan), Some(fig)) = (&plan, &args.plot) {
        let bytes = std::fs::read(out).with_context(|| format!("reading {}", out.display()))?;
        let t = table::SweepTable::parse(&bytes).map_err(|e| anyhow::anyhow!(e))?;
        print!("{}", table::summary(plan, &t));
        sam::sweep::plot::write(plan, &t, &args.metric, fig)?;
        println!("plot             {}", fig.display());
    }
    Ok(())
}

/// `1 case`, `N cases`.
fn cases(n: usize) -> String {
    if n == 1 {
        "1 case".into()
    } else {
        format!("{n} cases")
    }
}
