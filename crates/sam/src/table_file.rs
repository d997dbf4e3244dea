//! Tables streamed to disk: each row is written as it is produced, so memory does not
//! grow with the length of a run, and an interrupted run keeps what it computed.
//!
//! A table `OUT.csv` is written as `OUT.csv.partial` (a visible name, never a hidden
//! temporary file) and renamed to `OUT.csv` only when complete ([`TableFile::finish`]).
//! Rows are formatted with `ryu` into one buffer of whole lines; the buffer goes to the
//! file in one `write` when it holds about a page ([`BUFFER_BYTES`]), and at least every
//! [`FLUSH_INTERVAL`], so after any interruption, even SIGKILL, the partial file holds the
//! header and whole rows only. (The kernel completes a write that fits in one page before
//! a kill takes effect; a write of a few pages could in principle be cut at a page
//! boundary by a SIGKILL landing during it, so the writes are kept about a page long.)
//!
//! A write that fails (a full disk) is undone: the file is cut back to the last whole row
//! that reached it ([`TableFile::rows_kept`]), so a partial table never ends in a torn row
//! while sam is alive to mend it.
//!
//! The `.partial` file is taken with [`claim`]: created fresh (a symbolic link of that
//! name is removed, never followed) and held under an exclusive advisory lock while it is
//! written, so a second sam writing the same output is refused before it starts, naming
//! the first; a `.partial` left by a stopped or killed run (whose lock died with it) is
//! replaced.
//!
//! The lock outlives the rename: [`TableFile::finish_held`] renames the finished table to
//! `OUT.csv` and hands back a [`Hold`] that keeps the lock on it, now under its final
//! name, while the command draws a plot or a report page from it. [`claim`] refuses a
//! second sam whose output's final file is so held, so nobody replaces `OUT.csv` under a
//! plot being drawn from it.

use crate::engine::Row;
use crate::error::{Result, SamError};
use crate::output::{format_row, header_line, partial_path};
use std::fs::File;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Longest time a formatted row may wait in memory before it reaches the file.
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(500);

/// Bytes of whole lines gathered before they are written (about a page).
pub const BUFFER_BYTES: usize = 4096;

/// A table being written: `OUT.csv.partial` until [`TableFile::finish`] renames it.
#[derive(Debug)]
pub struct TableFile {
    out: PathBuf,
    partial: PathBuf,
    file: File,
    buffer: Vec<u8>,
    exact: bool,
    rows: u64,
    /// Rows, and bytes (header included), that reached the file whole.
    rows_kept: u64,
    bytes_kept: u64,
    last_flush: Instant,
}

impl TableFile {
    /// Creates `OUT.csv.partial` (replacing one left by a stopped or killed run, refusing
    /// one another running sam writes: [`claim`]) and writes the header of the table of
    /// coordinates `names` (with the exact model's columns if `exact`).
    pub fn create(out: &Path, names: &[String], exact: bool) -> Result<TableFile> {
        let partial = partial_path(out);
        let (file, _) = claim(&partial, true)?;
        TableFile::over(out, partial, file, names, exact)
    }

    /// The table `out` written through `file`, open on `partial` (new and empty).
    fn over(
        out: &Path,
        partial: PathBuf,
        file: File,
        names: &[String],
        exact: bool,
    ) -> Result<TableFile> {
        let header = header_line(names, exact).map_err(|e| SamError::Write {
            path: partial.clone(),
            io: std::io::Error::other(e),
        })?;
        TableFile::with_header(out, partial, file, &header, exact)
    }

    /// Creates `OUT.csv.partial` as [`TableFile::create`] does, for a table of other rows
    /// than a run's (a design chart's): `header` is its first line, newline included, and
    /// rows are appended as whole lines ([`TableFile::write_line`]).
    pub fn create_lines(out: &Path, header: &str) -> Result<TableFile> {
        let partial = partial_path(out);
        let (file, _) = claim(&partial, true)?;
        TableFile::with_header(out, partial, file, header.as_bytes(), false)
    }

    /// The table `out` written through `file` (open on `partial`, new and empty), its
    /// first line `header`.
    fn with_header(
        out: &Path,
        partial: PathBuf,
        file: File,
        header: &[u8],
        exact: bool,
    ) -> Result<TableFile> {
        let mut t = TableFile {
            out: out.to_path_buf(),
            partial,
            file,
            buffer: Vec::with_capacity(BUFFER_BYTES + 4096),
            exact,
            rows: 0,
            rows_kept: 0,
            bytes_kept: 0,
            last_flush: Instant::now(),
        };
        t.buffer.extend_from_slice(header);
        if let Err(e) = t.flush() {
            // Not even the header fits: nothing worth keeping.
            let _ = std::fs::remove_file(&t.partial);
            return Err(e);
        }
        Ok(t)
    }

    /// The file being written (`OUT.csv.partial`).
    pub fn partial(&self) -> &Path {
        &self.partial
    }

    /// The file it becomes when complete (`OUT.csv`).
    pub fn target(&self) -> &Path {
        &self.out
    }

    /// Rows written so far (the header not counted).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Rows that reached the file whole (after [`TableFile::keep_partial`], or a failed
    /// write: the rows the partial file holds).
    pub fn rows_kept(&self) -> u64 {
        self.rows_kept
    }

    /// Appends one row (in the layout of [`crate::output::header`]).
    pub fn write_row(&mut self, row: &Row) -> Result<()> {
        format_row(row, self.exact, &mut self.buffer);
        self.rows += 1;
        if self.buffer.len() >= BUFFER_BYTES || self.last_flush.elapsed() >= FLUSH_INTERVAL {
            self.flush()?;
        }
        Ok(())
    }

    /// Appends one row already formatted (a table made by [`TableFile::create_lines`]):
    /// `line` is a whole line, its newline included, and reaches the file at once, in one
    /// `write` (such rows come slowly, a design chart's point each, and one may be the last
    /// for minutes).
    pub fn write_line(&mut self, line: &str) -> Result<()> {
        self.buffer.extend_from_slice(line.as_bytes());
        self.rows += 1;
        self.flush()
    }

    /// Sends the gathered rows to the file, in one `write` of whole lines. If the write
    /// fails (a full disk), the file is cut back to the rows it held before, and the rows
    /// gathered are dropped.
    pub fn flush(&mut self) -> Result<()> {
        self.last_flush = Instant::now();
        let written = self.file.write_all(&self.buffer);
        let lines = self.buffer.len();
        self.buffer.clear();
        match written {
            Ok(()) => {
                self.bytes_kept += lines as u64;
                self.rows_kept = self.rows;
                Ok(())
            }
            Err(io) => {
                // Undo a write cut short: back to the last whole row, and the next write
                // (if any) goes there.
                let _ = self.file.set_len(self.bytes_kept);
                let _ = self.file.seek(SeekFrom::Start(self.bytes_kept));
                self.rows = self.rows_kept;
                Err(SamError::Write {
                    path: self.partial.clone(),
                    io,
                })
            }
        }
    }

    /// The table is complete: flushes it and renames `OUT.csv.partial` to `OUT.csv`.
    pub fn finish(self) -> Result<PathBuf> {
        self.finish_held().map(|(path, _)| path)
    }

    /// [`TableFile::finish`], keeping the lock on the finished `OUT.csv` until the
    /// returned [`Hold`] (and every clone of it) is dropped: meanwhile another sam writing
    /// the same output is refused ([`claim`]), so a plot or a page drawn from `OUT.csv`
    /// is drawn from this table.
    pub fn finish_held(mut self) -> Result<(PathBuf, Hold)> {
        self.flush().map_err(|e| self.kept(e))?;
        std::fs::rename(&self.partial, &self.out).map_err(|io| {
            if std::fs::symlink_metadata(&self.partial).is_err() {
                // Not sam's doing: another program removed or renamed the file meanwhile.
                write_error(
                    &self.partial,
                    std::io::Error::other(
                        "it was removed or renamed by another program while sam wrote it, so \
                         the table is lost",
                    ),
                )
            } else {
                write_error(&self.out, io)
            }
        })?;
        let hold = Hold {
            _file: Some(std::sync::Arc::new(self.file)),
        };
        Ok((self.out, hold))
    }

    /// The run stopped early: flushes what was written and keeps it as `OUT.csv.partial`
    /// (whose path is returned); `OUT.csv` is not created. A failed flush is cut back to
    /// whole rows and its error says how many are kept.
    pub fn keep_partial(mut self) -> Result<PathBuf> {
        self.flush().map_err(|e| self.kept(e))?;
        Ok(self.partial)
    }

    /// `e` (a failed write) saying the rows this table keeps, and where.
    fn kept(&self, e: SamError) -> SamError {
        e.with_advice(&format!(
            "The {} computed {} kept in {}",
            crate::units::count(self.rows_kept, "row", "rows"),
            crate::units::is_are(self.rows_kept),
            self.partial.display()
        ))
    }

    /// The run stopped early, perhaps on a failed write: flushes what it can and keeps
    /// `OUT.csv.partial` with the whole rows it holds, returning its path and their
    /// number. A failed flush is already undone, so it is not an error here.
    pub fn keep_whole_rows(mut self) -> (PathBuf, u64) {
        let _ = self.flush();
        (self.partial, self.rows_kept)
    }

    /// Two tables written side by side (`compare`, `report`) stopped early, perhaps on a
    /// failed write of one: each keeps its whole rows ([`TableFile::keep_whole_rows`]) and
    /// the longer is cut to the rows both hold, so they end at the same time. Returns their
    /// paths and that number of rows.
    pub fn keep_same_rows(files: [TableFile; 2]) -> ([PathBuf; 2], u64) {
        let [mut a, mut b] = files;
        let _ = a.flush();
        let _ = b.flush();
        let rows = a.rows_kept.min(b.rows_kept);
        let _ = a.cut_to(rows);
        let _ = b.cut_to(rows);
        let rows = a.rows_kept.min(b.rows_kept);
        ([a.partial, b.partial], rows)
    }

    /// Cuts the file back to the header and its first `rows` rows (at most those it holds
    /// whole), reading line ends back from its end.
    fn cut_to(&mut self, rows: u64) -> std::io::Result<()> {
        let Some(drop) = self.rows_kept.checked_sub(rows).filter(|d| *d > 0) else {
            return Ok(());
        };
        // The file ends in the `\n` of its last row; row `rows` ends at the
        // (drop + 1)-th `\n` from the end (the header's when `rows` is 0).
        let mut wanted = drop + 1;
        let mut pos = self.bytes_kept;
        let mut chunk = vec![0_u8; 1 << 16];
        while pos > 0 {
            let start = pos.saturating_sub(chunk.len() as u64);
            let part = &mut chunk[..(pos - start) as usize];
            self.file.seek(SeekFrom::Start(start))?;
            self.file.read_exact(part)?;
            for (i, _) in part.iter().enumerate().rev().filter(|(_, b)| **b == b'\n') {
                wanted -= 1;
                if wanted == 0 {
                    let cut = start + i as u64 + 1;
                    self.file.set_len(cut)?;
                    self.file.seek(SeekFrom::Start(cut))?;
                    self.bytes_kept = cut;
                    self.rows_kept = rows;
                    self.rows = rows;
                    return Ok(());
                }
            }
            pos = start;
        }
        Err(std::io::Error::other("fewer lines than rows"))
    }
}

/// The lock on a finished table, kept under its final name ([`TableFile::finish_held`]):
/// while it (or a clone) lives, another sam writing the same output is refused. Dropping
/// the last clone releases it. [`Hold::none`] holds nothing (a table that was not
/// finished).
#[derive(Debug, Clone, Default)]
pub struct Hold {
    /// The finished table, open and locked (never read: it is held for its lock).
    _file: Option<std::sync::Arc<File>>,
}

impl Hold {
    /// A hold of nothing.
    pub fn none() -> Hold {
        Hold { _file: None }
    }
}

/// Another process holds the lock.
struct Held;

/// Takes the exclusive lock of `file` without waiting. A file system that cannot lock
/// (some network and FUSE mounts) is written unlocked, as if the lock were taken: sam
/// then cannot tell a second writer, as before locks were used.
fn locked(file: &File) -> std::result::Result<(), Held> {
    match file.try_lock() {
        Ok(()) | Err(std::fs::TryLockError::Error(_)) => Ok(()),
        Err(std::fs::TryLockError::WouldBlock) => Err(Held),
    }
}

/// What [`claim`] found at the `.partial` path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Found {
    /// Nothing: the file was created, empty.
    Fresh,
    /// A regular file that no running sam holds: left by a run that was stopped or killed.
    /// (With `replace`, [`claim`] never returns this: the old file is removed and a fresh
    /// one created.)
    Stale,
}

/// The identity of a file on disk (device, inode).
#[cfg(unix)]
fn identity(meta: &std::fs::Metadata) -> (u64, u64) {
    use std::os::unix::fs::MetadataExt;
    (meta.dev(), meta.ino())
}

/// Without inodes, any two files are taken to be the same one.
#[cfg(not(unix))]
fn identity(_meta: &std::fs::Metadata) -> (u64, u64) {
    (0, 0)
}

/// Whether `path` (not followed if a link) is still the file `file` is open on.
fn still_named(file: &File, path: &Path) -> bool {
    match (file.metadata(), std::fs::symlink_metadata(path)) {
        (Ok(a), Ok(b)) => identity(&a) == identity(&b),
        _ => false,
    }
}

/// The process holding a `flock` on `file`, from Linux's `/proc/locks` (`None` elsewhere
/// or if it cannot be told).
fn lock_holder(file: &File) -> Option<u32> {
    if !cfg!(target_os = "linux") {
        return None;
    }
    let (dev, ino) = identity(&file.metadata().ok()?);
    // Linux's encoding of a device number: 12 bits of major, 20 of minor.
    let major = ((dev >> 8) & 0xfff) | ((dev >> 32) & !0xfff);
    let minor = (dev & 0xff) | ((dev >> 12) & !0xff);
    let exact = format!("{major:02x}:{minor:02x}:{ino}");
    let suffix = format!(":{ino}");
    let locks = std::fs::read_to_string("/proc/locks").ok()?;
    // Lines read `1: FLOCK  ADVISORY  WRITE 4242 00:2a:1234 0 EOF`; waiters have `->`.
    let holders: Vec<(u32, bool)> = locks
        .lines()
        .filter(|l| l.contains("FLOCK") && !l.contains("->"))
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            let pid = f.get(4)?.parse().ok()?;
            let id = f.get(5)?;
            id.ends_with(&suffix).then_some((pid, *id == exact))
        })
        .collect();
    match holders.iter().find(|(_, exact)| *exact) {
        Some((pid, _)) => Some(*pid),
        None if holders.len() == 1 => Some(holders[0].0),
        None => None,
    }
}

fn write_error(path: &Path, io: std::io::Error) -> SamError {
    SamError::Write {
        path: path.to_path_buf(),
        io,
    }
}

/// The error of a `.partial` file that another running sam holds (`doing`: "is writing
/// it"), or of a finished output it still holds ("is still drawing from it").
fn busy(path: &Path, holder: Option<u32>, doing: &str) -> SamError {
    let who = match holder {
        Some(pid) => format!("another sam (process {pid})"),
        None => "another sam".to_string(),
    };
    write_error(
        path,
        std::io::Error::new(
            std::io::ErrorKind::WouldBlock,
            format!(
                "{who} {doing}; wait for that run to end (or stop it), or choose another \
                 output"
            ),
        ),
    )
}

/// What another sam is doing with the finished output it holds.
const DRAWING: &str = "is still drawing its plot or report from it";

/// The output `partial` stands for (`OUT.csv.partial` → `OUT.csv`).
fn target_of(partial: &Path) -> Option<PathBuf> {
    let name = partial.file_name()?.to_str()?.strip_suffix(".partial")?;
    (!name.is_empty()).then(|| partial.with_file_name(name))
}

/// Refuses `partial` when its output's final file (`OUT.csv`) is held by another sam
/// that finished it and still draws from it ([`TableFile::finish_held`]). Only a regular
/// file is looked at (never followed if a link); one that cannot be opened holds nothing.
fn target_free(partial: &Path) -> Result<()> {
    let Some(target) = target_of(partial) else {
        return Ok(());
    };
    match std::fs::symlink_metadata(&target) {
        Ok(m) if m.is_file() => {}
        _ => return Ok(()),
    }
    // Opened to read only, to take its lock for a moment: nothing is written to it.
    let Ok(file) = File::open(&target) else {
        return Ok(());
    };
    match file.try_lock() {
        Err(std::fs::TryLockError::WouldBlock) => Err(busy(&target, lock_holder(&file), DRAWING)),
        // Taken (and released when `file` closes), or a file system without locks.
        Ok(()) | Err(std::fs::TryLockError::Error(_)) => Ok(()),
    }
}

/// Takes `partial` (an output's `NAME.partial`) for this process: opens it and holds an
/// exclusive advisory lock (`flock`) on it until the returned file is dropped, so that
/// two sam writing the same output cannot both write it: the second is refused,
/// naming the first's process.
///
/// - Absent: created (`create_new`, so nothing is followed) → [`Found::Fresh`].
/// - A symbolic link: the link itself is removed (its target is never touched) and a
///   fresh file created.
/// - A folder, a device or a pipe: refused.
/// - A regular file held by a running sam: refused ("another sam … is writing it").
/// - A regular file nobody holds (left by a stopped or killed run; a lock dies with its
///   process): with `replace`, removed and a fresh file created; otherwise returned
///   locked, as it is → [`Found::Stale`] (a sweep resumes it).
/// - Whatever it is, refused while the output's final file (`OUT.csv`) is held by the sam
///   that finished it and still draws a plot or a page from it ([`TableFile::finish_held`]):
///   "another sam … is still drawing its plot or report from it" (a partial file created
///   for the claim is removed).
///
/// The lock is re-checked against the name after it is taken (the file may have been
/// renamed into place or replaced in between), and the claim retried if they differ.
pub fn claim(partial: &Path, replace: bool) -> Result<(File, Found)> {
    let werr = |io| write_error(partial, io);
    for _ in 0..32 {
        match std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(partial)
        {
            Ok(file) => match locked(&file) {
                Ok(()) if still_named(&file, partial) => {
                    // Ours; refused (and removed) while another sam still draws from the
                    // output it finished under the final name.
                    if let Err(e) = target_free(partial) {
                        let _ = std::fs::remove_file(partial);
                        return Err(e);
                    }
                    return Ok((file, Found::Fresh));
                }
                // Taken by another sam in between, or renamed away: look again.
                Ok(()) | Err(Held) => continue,
            },
            Err(io) if io.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(io) => return Err(werr(io)),
        }
        let meta = match std::fs::symlink_metadata(partial) {
            Ok(m) => m,
            Err(io) if io.kind() == std::io::ErrorKind::NotFound => continue,
            Err(io) => return Err(werr(io)),
        };
        if meta.file_type().is_symlink() {
            match std::fs::remove_file(partial) {
                Ok(()) => continue,
                Err(io) if io.kind() == std::io::ErrorKind::NotFound => continue,
                Err(io) => return Err(werr(io)),
            }
        }
        if meta.is_dir() {
            return Err(werr(std::io::Error::other(
                "it is a folder, where sam writes a file; remove it or choose another output",
            )));
        }
        if !meta.is_file() {
            return Err(werr(std::io::Error::other(
                "it is not a regular file (a device or a pipe); remove it or choose another \
                 output",
            )));
        }
        let file = match std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(partial)
        {
            Ok(f) => f,
            Err(io) if io.kind() == std::io::ErrorKind::NotFound => continue,
            Err(io) => return Err(werr(io)),
        };
        match file.metadata() {
            Ok(m) if identity(&m) == identity(&meta) => {}
            _ => continue, // replaced in between
        }
        match locked(&file) {
            Ok(()) if !still_named(&file, partial) => continue,
            Ok(()) if !replace => return target_free(partial).map(|()| (file, Found::Stale)),
            // Ours now, and stale: removed (the lock held until then), then created anew.
            Ok(()) => match std::fs::remove_file(partial) {
                Ok(()) => continue,
                Err(io) if io.kind() == std::io::ErrorKind::NotFound => continue,
                Err(io) => return Err(werr(io)),
            },
            Err(Held) => return Err(busy(partial, lock_holder(&file), "is writing it")),
        }
    }
    Err(werr(std::io::Error::other(
        "other programs keep creating and removing it; choose another output",
    )))
}

#[cfg(test)]
mod tests {
    use super::{claim, Found, TableFile};
    use crate::engine::Row;

    fn row(t_s: f64) -> Row {
        Row {
            t_s,
            alpha_deg: 1.0,
            h_mag: 1.0,
            h_n: crate::jet::Vec3::zeros(),
            omega: crate::jet::Vec3::zeros(),
            eps: [0.0, 0.0, 0.0, 1.0],
            q: vec![0.0],
            q_dot: vec![0.0],
            energy_balance_j: Some(0.0),
            energy_j: Some(0.0),
        }
    }

    #[test]
    fn err_a_partial_held_by_a_writer_is_refused_naming_its_process() {
        let dir = tempfile::tempdir().expect("tempdir");
        let partial = dir.path().join("out.csv.partial");
        let (_held, found) = claim(&partial, true).expect("first claim");
        assert_eq!(found, Found::Fresh);
        // flock is per open file: a second claim in this process conflicts like another's.
        let err = claim(&partial, true).expect_err("held").to_string();
        assert!(
            err.ends_with(&format!(
                "out.csv.partial: cannot write: another sam (process {}) is writing it; wait \
                 for that run to end (or stop it), or choose another output",
                std::process::id()
            )),
            "{err}"
        );
        drop(_held);
        // Its lock died with it: now stale, kept for a sweep, replaced for a table.
        assert_eq!(claim(&partial, false).expect("stale").1, Found::Stale);
        assert_eq!(claim(&partial, true).expect("replaced").1, Found::Fresh);
    }

    #[test]
    fn err_a_finished_table_held_for_its_plot_refuses_a_second_writer() {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("s.csv");
        let names = ["x".to_string()];
        let mut first = TableFile::create(&out, &names, false).expect("first");
        first.write_row(&row(0.0)).expect("row");
        let (path, hold) = first.finish_held().expect("finished");
        assert_eq!(path, out);
        let held = hold.clone();
        drop(hold);
        // Another writer of the same output, and an atomic write of it, are refused while
        // a clone of the hold lives; neither leaves a partial file behind.
        let err = TableFile::create(&out, &names, false)
            .expect_err("held")
            .to_string();
        assert!(
            err.ends_with(&format!(
                "s.csv: cannot write: another sam (process {}) is still drawing its plot or \
                 report from it; wait for that run to end (or stop it), or choose another \
                 output",
                std::process::id()
            )),
            "{err}"
        );
        assert!(crate::output::write_atomic(&out, b"x\n").is_err());
        assert!(!crate::output::partial_path(&out).exists());
        assert!(std::fs::read_to_string(&out)
            .expect("kept")
            .starts_with("t,"));
        drop(held);
        let second = TableFile::create(&out, &names, false).expect("free once dropped");
        second.finish().expect("second");
        let lines = std::fs::read_to_string(&out)
            .expect("second table")
            .lines()
            .count();
        assert_eq!(lines, 1, "the second table, header only");
    }

    #[test]
    fn regress_line_tables_hold_their_header_and_whole_lines() {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("c.csv");
        let mut t = TableFile::create_lines(&out, "a,b\n").expect("create");
        for k in 0..3 {
            t.write_line(&format!("{k},{k}\n")).expect("line");
        }
        assert_eq!(t.rows(), 3);
        let (partial, rows) = t.keep_whole_rows();
        assert_eq!(rows, 3);
        assert_eq!(
            std::fs::read_to_string(partial).expect("kept"),
            "a,b\n0,0\n1,1\n2,2\n"
        );
    }

    #[test]
    fn regress_two_tables_stopped_apart_are_cut_to_the_rows_both_hold() {
        let dir = tempfile::tempdir().expect("tempdir");
        let names = ["x".to_string()];
        let mut a = TableFile::create(&dir.path().join("a.csv"), &names, false).expect("a");
        let mut b = TableFile::create(&dir.path().join("b.csv"), &names, true).expect("b");
        for k in 0..1000 {
            a.write_row(&row(k as f64)).expect("row");
        }
        a.flush().expect("flush");
        for k in 0..300 {
            b.write_row(&row(k as f64)).expect("row");
        }
        let ([pa, pb], rows) = TableFile::keep_same_rows([a, b]);
        assert_eq!(rows, 300);
        for p in [pa, pb] {
            let text = std::fs::read_to_string(&p).expect("kept");
            let lines: Vec<&str> = text.lines().collect();
            assert_eq!(lines.len(), 301, "{}", p.display());
            assert!(text.ends_with('\n') && lines[300].starts_with("299"));
        }
    }
}
