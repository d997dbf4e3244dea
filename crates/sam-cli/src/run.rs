//! `sam run`: the table streamed to `OUT.csv.partial` and renamed when complete, the
//! summary computed row by row, the plot drawn from the table once it is written, and
//! SIGINT/SIGTERM stopping the run at a whole row, or ending sam at once while the plot is
//! drawn, the table kept (see [`crate::signals`]).

use crate::args::{Model, RunArgs};
use crate::signals::{AtOnce, Interrupted, Signals};
use crate::terminal::{intro, Progress};
use anyhow::Result;
use sam::engine::Engine;
use sam::exact::ExactModel;
use sam::integrate::Control;
use sam::linear::LinearModel;
use sam::model::Models;
use sam::model::System;
use sam::overrides::load_for;
use sam::target::check_file;
use sam::units::coordinate_units as units;
use sam::work::Estimate;
use std::path::Path;

/// The work estimate of `system` (read from `file`) checked before any work: an absurd
/// run is refused with its numbers unless `force` ([`sam::work`]); a run that diverges
/// from q = 0, but not absurdly, is warned about on stderr ([`sam::equilibrium`]).
pub fn check_work(file: &Path, system: &System, force: bool) -> Result<()> {
    let settings = system.integration();
    let estimate = Estimate::of(system, settings);
    estimate
        .check(settings, force)
        .map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    if let Some(w) = estimate.warning(settings) {
        eprintln!(
            "{}",
            sam::summary::wrap(&format!("warning: {}: {w}", file.display()), 80, 9)
        );
    }
    Ok(())
}

/// `sam run FILE`.
pub fn cmd_run(args: &RunArgs) -> Result<()> {
    let out = args.output_path();
    // The flags first, then the set-up watcher: a signal during loading and engine set-up
    // (seconds on a 1000-coordinate model, none of it polling a flag) ends sam at once,
    // since nothing is written yet; from `setup.writing()` on the integrator polls the flags.
    let signals = Signals::install()?;
    let setup = AtOnce::install(format!(
        "the run was being set up; nothing was computed and {} was not written",
        out.display()
    ))?;
    // The exact model alone has no reach in q(0) (the linear model's limit, docs/input.md).
    let models = match args.model {
        Model::Linear => Models::Both,
        Model::Exact => Models::ExactOnly,
    };
    let system = load_for(&args.file, &args.overrides.settings(), models)?;
    check_file("-o", &out, &[&args.file])?;
    crate::check_plot(args.plot.as_deref(), &[&args.file], &[("-o", &out)])?;
    // Built before echoing, so that a constants file asked for the exact model fails first.
    let engine: Box<dyn Engine> = match args.model {
        Model::Linear => Box::new(LinearModel::new(&system)),
        Model::Exact => Box::new(ExactModel::new(&system)?),
    };
    let settings = *system.integration();
    let force = args.overrides.force;
    check_work(&args.file, &system, force)?;
    intro(&system, args.overrides.quiet);
    // A signal from here on stops the run at a whole row and keeps the partial table.
    setup.writing();
    let stop = || signals.stop();
    let progress = Progress::new(&system, args.overrides.quiet);
    let model = engine.model();
    let mut tell = |t: f64| progress.update(model, t);
    let mut control = Control {
        max_steps: Estimate::max_steps(force),
        stop: &stop,
        progress: &mut tell,
    };
    let run = sam::run::to_table(engine.as_ref(), &system, &settings, &out, &mut control);
    drop(progress);
    let run = run?;
    if let (Some((signal, code)), false) = (signals.received(), run.complete) {
        return Err(Interrupted {
            code,
            message: format!(
                "interrupted by {signal} at t = {} s: the {} computed {} kept in {}; {}",
                sam::units::num(run.summary.t_end_s, 10),
                sam::units::count(run.stats.rows, "row", "rows"),
                sam::units::is_are(run.stats.rows),
                run.table.display(),
                not_written(&[&out])
            ),
        }
        .into());
    }
    if let Some(p) = &args.plot {
        // A signal while the plot is drawn ends sam at once: the table is kept, whole.
        let kept = format!("the table {} is complete", run.table.display());
        crate::signals::plot_at_once(&signals, p, &kept, || {
            let mut quiet = |_: f64| {};
            let mut control = Control {
                max_steps: Estimate::max_steps(force),
                stop: &stop,
                progress: &mut quiet,
            };
            let rigid = sam::run::rigid_body_alpha(&system, &mut control)?;
            // Drawn from the table just written, read once (its rows and peaks are known).
            let stats = sam::plot::TableStats {
                rows: run.stats.rows,
                peaks: run.summary.q_max_abs.clone(),
            };
            let fig = sam::plot::run_figure_of_table(
                system.title(),
                system.date(),
                &run.table,
                &stats,
                &units(&system),
                model,
                Some(rigid),
            )?;
            Ok(sam::plot::render_figure(&fig, p)?)
        })?;
    }
    print!(
        "{}",
        run.summary.render(system.coordinates(), &units(&system))
    );
    let s = run.stats;
    let method = sam::integrate::choose(&settings, &engine.time_scales());
    println!("{}", sam::summary::method_line(&method));
    print!("{}", sam::summary::steps_line(&s));
    let count = sam::units::count;
    println!(
        "table            {} ({})",
        out.display(),
        count(s.rows, "row", "rows")
    );
    if let Some(p) = &args.plot {
        println!("plot             {}", p.display());
    }
    for w in run.summary.warnings() {
        eprintln!("{}", sam::summary::wrap(&format!("warning: {w}"), 80, 9));
    }
    Ok(())
}

/// "OUT.csv was not written", and, where an earlier run's OUT.csv is there, that it is that
/// run's, left as it was (a user reading it would otherwise take it for this run's).
pub(crate) fn not_written(outs: &[&Path]) -> String {
    let names: Vec<String> = outs.iter().map(|p| p.display().to_string()).collect();
    let verb = if outs.len() == 1 { "was" } else { "were" };
    let mut s = format!("{} {verb} not written", names.join(" and "));
    let old: Vec<&String> = outs
        .iter()
        .zip(&names)
        .filter(|(p, _)| p.is_file())
        .map(|(_, n)| n)
        .collect();
    if !old.is_empty() {
        let old: Vec<&str> = old.iter().map(|n| n.as_str()).collect();
        s.push_str(&format!(
            " (the {} there {} an earlier run's, left as it was)",
            old.join(" and "),
            if old.len() == 1 { "is" } else { "are" }
        ));
    }
    s
}
