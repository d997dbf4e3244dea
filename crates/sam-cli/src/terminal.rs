//! What a terminal shows beyond the summary: the input echo, and progress bars (the
//! simulated time and rate of the model being integrated, or the cases of a sweep done) or
//! a spinner (checks and analyses); nothing of it when output is piped or with --quiet.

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

/// On a terminal (and without --quiet) the input echo; piped, only the title; with
/// --quiet nothing, so that the summary stands alone (docs/output.md, "Progress").
pub fn intro(system: &System, quiet: bool) {
    if quiet {
        return;
    }
    if interactive() {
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

/// A spinner with the elapsed time for work that has no measure of its progress (the
/// checks and the eigenproblems of `sam check` and `sam stability`: about a minute for a
/// model of a few hundred coordinates), on a terminal and without --quiet; nothing
/// otherwise. It ticks on its own thread; cleared when dropped.
pub struct Working(Option<ProgressBar>);

impl Working {
    /// Shows `what` (e.g. "checking boom.toml") beside the spinner.
    pub fn new(what: String, quiet: bool) -> Working {
        Working((interactive() && !quiet).then(|| {
            let spinner = ProgressBar::new_spinner();
            spinner.set_style(
                ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            spinner.set_message(what);
            spinner.enable_steady_tick(std::time::Duration::from_millis(120));
            spinner
        }))
    }
}

impl Drop for Working {
    fn drop(&mut self) {
        if let Some(spinner) = &self.0 {
            spinner.finish_and_clear();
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

/// A message for stderr: on a terminal each of its lines folded at 80 columns, the folds
/// indented under the text after `error: ` (7 columns); piped, as it is (a sentence a
/// line, for logs and grep).
pub fn for_stderr(message: &str) -> String {
    if !std::io::stderr().is_terminal() {
        return message.to_string();
    }
    fold(message)
}

/// Each line of `message` folded at 80 columns with a hanging indent of 7.
fn fold(message: &str) -> String {
    message
        .lines()
        .map(|line| sam::summary::wrap(line, 80, 7))
        .collect::<Vec<_>>()
        .join("\n")
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_long_message_folds_at_80_columns_keeping_its_words_and_sentences() {
        let line = "error: huge.toml: the run would take at least 1.79e10 integrator steps, \
                    more than the budget of 1e8: fastest rate 3.13e7 rad/s (mode 3.13e7 \
                    rad/s + spin 1.00 rad/s, 2π/rate = 2.01e-7 s)";
        let message = format!("{line}\nA second sentence.");
        let folded = super::fold(&message);
        assert!(folded.lines().all(|l| l.chars().count() <= 80), "{folded}");
        let first = super::fold(line);
        assert!(
            first.lines().count() > 1 && first.lines().skip(1).all(|l| l.starts_with("       "))
        );
        let words = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
        assert_eq!(words(&folded), words(&message));
        assert!(folded.ends_with("\nA second sentence."), "{folded}");
    }
}
