//! SIGINT, SIGTERM and SIGHUP during a run: the handler only sets a flag, which the
//! integrator polls after every step ([`sam::integrate::Control::stop`]); the run then
//! stops at a whole row and sam exits with 130 (SIGINT), 143 (SIGTERM) or 129 (SIGHUP: the
//! terminal sam ran in was closed, or its ssh connection dropped), saying what was kept.
//! SIGHUP is taken as SIGTERM is, everywhere below.
//! `sam run` keeps its partial table `OUT.csv.partial`; `sam compare` and `sam report`
//! keep both partial tables and write no plot, verdict or page (nothing hidden). A second
//! signal of the same kind ends the program at once with the same code. `sam stability`
//! ends at the first signal ([`AtOnce`]): a single analysis writes nothing until it is
//! done, and a design chart (`--vary`), whose points are appended to `CHART.csv.partial`
//! as they finish, in order, keeps the points finished in it (the watcher takes the
//! table, so no row is half written, and says how many of the N points are kept). So do
//! `run`, `compare` and `report` end at once while they load the file and set up the
//! engine (seconds on a 1000-coordinate model, before any output exists), until they begin
//! integrating, and `run --plot` and `compare --plot` while they draw the plot from their
//! finished tables ([`plot_at_once`]: the tables are kept, no plot is written).

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use signal_hook::flag;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The flags the handlers set.
pub struct Signals {
    int: Arc<AtomicBool>,
    term: Arc<AtomicBool>,
    hup: Arc<AtomicBool>,
}

/// The signals that stop sam, their names and the exit codes they call for (128 + the
/// signal's number), in the order [`Signals::received`] reports them.
const STOPPING: [(i32, &str, u8); 3] = [
    (SIGINT, "SIGINT", 130),
    (SIGTERM, "SIGTERM", 143),
    (SIGHUP, "SIGHUP", 129),
];

impl Signals {
    /// Installs the handlers of SIGINT, SIGTERM and SIGHUP.
    pub fn install() -> std::io::Result<Signals> {
        let signals = Signals {
            int: Arc::new(AtomicBool::new(false)),
            term: Arc::new(AtomicBool::new(false)),
            hup: Arc::new(AtomicBool::new(false)),
        };
        for (seen, (signal, _, code)) in signals.flags().into_iter().zip(STOPPING) {
            // Registered first, so it sees the flag before this signal sets it: a second
            // signal exits at once.
            flag::register_conditional_shutdown(signal, i32::from(code), Arc::clone(seen))?;
            flag::register(signal, Arc::clone(seen))?;
        }
        Ok(signals)
    }

    /// The flags, in the order of [`STOPPING`].
    fn flags(&self) -> [&Arc<AtomicBool>; 3] {
        [&self.int, &self.term, &self.hup]
    }

    /// Whether a signal asked the run to stop.
    pub fn stop(&self) -> bool {
        self.received().is_some()
    }

    /// The signal received, if any: its name and the exit code it calls for.
    pub fn received(&self) -> Option<(&'static str, u8)> {
        self.flags()
            .into_iter()
            .zip(STOPPING)
            .find(|(seen, _)| seen.load(Ordering::Relaxed))
            .map(|(_, (_, name, code))| (name, code))
    }
}

impl Signals {
    /// `Err(Interrupted)` with the signal's exit code if a signal came; `message` is given
    /// the signal's name and says what was kept.
    pub fn check(&self, message: impl FnOnce(&str) -> String) -> Result<(), Interrupted> {
        match self.received() {
            Some((signal, code)) => Err(Interrupted {
                code,
                message: message(signal),
            }),
            None => Ok(()),
        }
    }
}

/// A run ended by a signal: `main` exits with `code` after printing the message.
#[derive(Debug)]
pub struct Interrupted {
    /// 130, 143 or 129.
    pub code: u8,
    /// What was kept.
    pub message: String,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Interrupted {}

/// For a command that writes nothing until its work is done (`sam stability`): a SIGINT
/// or SIGTERM ends the program at once with 130 or 143, saying that nothing was written,
/// unless the command has begun writing its outputs ([`AtOnce::writing`]); a signal that
/// comes then is let be, so the outputs are written whole. A watcher thread receives the
/// signals (no work happens in the handler), so a long eigenproblem or a chart point of a
/// large model need not poll a flag.
pub struct AtOnce {
    writing: Arc<std::sync::Mutex<bool>>,
}

impl AtOnce {
    /// Installs the handlers and starts the watcher; `stopped` is the message's end,
    /// after "interrupted by SIGINT: ".
    pub fn install(stopped: String) -> std::io::Result<AtOnce> {
        AtOnce::install_with(move || stopped.clone())
    }

    /// [`AtOnce::install`], the message's end made by `stopped` when the signal comes (it
    /// may put in order what was written so far, and say what is kept: it runs on the
    /// watcher thread, and the program ends when it returns).
    pub fn install_with(stopped: impl Fn() -> String + Send + 'static) -> std::io::Result<AtOnce> {
        let mut signals = signal_hook::iterator::Signals::new(STOPPING.map(|s| s.0))?;
        let writing = Arc::new(std::sync::Mutex::new(false));
        let seen = Arc::clone(&writing);
        std::thread::spawn(move || {
            for signal in signals.forever() {
                let Some(&(_, name, code)) = STOPPING.iter().find(|s| s.0 == signal) else {
                    continue;
                };
                // Held while exiting, so the command cannot begin writing meanwhile.
                let writing = seen
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                if !*writing {
                    eprintln!("interrupted by {name}: {}", stopped());
                    std::process::exit(i32::from(code));
                }
            }
        });
        Ok(AtOnce { writing })
    }

    /// Marks the start of the writing: from here on a signal no longer ends the program.
    pub fn writing(&self) {
        *self
            .writing
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner) = true;
    }
}

/// Draws a plot from tables already complete and writes it: a SIGINT or SIGTERM while
/// `draw` runs (reading the tables back, a rigid-body run, drawing: seconds on a table of
/// millions of rows, none of it polling a flag) ends sam at once with 130 or 143, saying
/// `"interrupted by SIGINT: {kept}; the plot was not drawn"`: nothing of the plot exists
/// yet, not even its `.partial`. One that comes while the drawn bytes are written is let
/// be, so the plot is written whole. `signals` are the command's flags: a signal that came
/// before the watcher started, or that stopped `draw`'s rigid-body run before the watcher
/// ended sam, ends it the same way.
pub fn plot_at_once(
    signals: &Signals,
    plot: &std::path::Path,
    kept: &str,
    draw: impl FnOnce() -> anyhow::Result<Vec<u8>>,
) -> anyhow::Result<()> {
    let stopped = format!("{kept}; the plot was not drawn");
    let watcher = AtOnce::install(stopped.clone())?;
    let check = || signals.check(|signal| format!("interrupted by {signal}: {stopped}"));
    check()?;
    let bytes = draw()?;
    watcher.writing();
    check()?;
    sam::output::write_atomic(plot, &bytes)?;
    Ok(())
}
