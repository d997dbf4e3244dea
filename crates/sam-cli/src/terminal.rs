//! What a terminal shows beyond the summary: the input echo, and progress bars (the
//! simulated time and rate of the model being integrated, or the cases of a sweep done);
//! nothing of it when output is piped or with --quiet.

use indicatif::{ProgressBar, ProgressStyle};
use sam::engine::Model;
use sam::model::System;
use std::cell::RefCell;
use std::io::IsTerminal;
use std::time::Instant;

/// Whether both stdout and stderr are a terminal (a person is watching).
pub fn interactive() -> bool {
    std::io::stdout().is_terminal() && std::io::stderr().is_terminal()
}

/// On a terminal (and without --quiet) the input echo; otherwise only the title, so that
/// piped output is the summary alone.
pub fn intro(system: &System, quiet: bool) {
    if interactive() && !quiet {
        print!("{}", sam::report::echo(system));
        println!();
    } else {
        println!("{}", system.title());
    }
}

fn bar(len: u64, template: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template(template)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar
}

/// A progress bar on a terminal (without --quiet): simulated time, rate and ETA of the
/// model being integrated; nothing otherwise. Cleared when dropped.
pub struct Progress {
    bar: Option<ProgressBar>,
    t_end_s: f64,
    /// The model being integrated and when it started (the rate is per model).
    current: RefCell<(Option<Model>, Instant)>,
}

impl Progress {
    /// A bar for integrating `system` to its t_end.
    pub fn new(system: &System, quiet: bool) -> Self {
        Progress {
            bar: (interactive() && !quiet)
                .then(|| bar(1000, "{spinner} {msg} [{wide_bar}] {percent:>3}% eta {eta}")),
            t_end_s: system.integration().t_end_s,
            current: RefCell::new((None, Instant::now())),
        }
    }

    /// `model` has reached `t_s`.
    pub fn update(&self, model: Model, t_s: f64) {
        let Some(bar) = &self.bar else { return };
        let mut current = self.current.borrow_mut();
        if current.0 != Some(model) {
            *current = (Some(model), Instant::now());
            bar.reset_eta();
        }
        let rate = t_s / current.1.elapsed().as_secs_f64().max(1e-9);
        bar.set_position(((t_s / self.t_end_s) * 1000.0) as u64);
        bar.set_message(format!("{model} t = {t_s:.1} s, {rate:.0} s/s"));
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// A bar over the `len` cases of a sweep, on a terminal and without --quiet.
pub fn cases_bar(len: u64, quiet: bool) -> Option<ProgressBar> {
    (interactive() && !quiet).then(|| {
        bar(
            len,
            "{spinner} cases [{bar:30}] {pos}/{len}  {per_sec}  elapsed {elapsed}  eta {eta}",
        )
    })
}
