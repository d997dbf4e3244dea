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

use crate::engine::Row;
use crate::error::{Result, SamError};
use crate::output::{format_row, header_line, partial_path};
use std::fs::File;
use std::io::Write;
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
    last_flush: Instant,
}

impl TableFile {
    /// Creates `OUT.csv.partial` (replacing an old one) and writes the header of the
    /// table of coordinates `names` (with the exact model's columns if `exact`).
    pub fn create(out: &Path, names: &[String], exact: bool) -> Result<TableFile> {
        let partial = partial_path(out);
        let file = File::create(&partial).map_err(|io| SamError::Write {
            path: partial.clone(),
            io,
        })?;
        let header = header_line(names, exact).map_err(|e| SamError::Write {
            path: partial.clone(),
            io: std::io::Error::other(e),
        })?;
        let mut t = TableFile {
            out: out.to_path_buf(),
            partial,
            file,
            buffer: Vec::with_capacity(BUFFER_BYTES + 4096),
            exact,
            rows: 0,
            last_flush: Instant::now(),
        };
        t.buffer.extend_from_slice(&header);
        t.flush()?;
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

    /// Appends one row (in the layout of [`crate::output::header`]).
    pub fn write_row(&mut self, row: &Row) -> Result<()> {
        format_row(row, self.exact, &mut self.buffer);
        self.rows += 1;
        if self.buffer.len() >= BUFFER_BYTES || self.last_flush.elapsed() >= FLUSH_INTERVAL {
            self.flush()?;
        }
        Ok(())
    }

    /// Sends the gathered rows to the file, in one `write` of whole lines.
    pub fn flush(&mut self) -> Result<()> {
        self.last_flush = Instant::now();
        let written = self.file.write_all(&self.buffer);
        self.buffer.clear();
        written.map_err(|io| SamError::Write {
            path: self.partial.clone(),
            io,
        })
    }

    /// The table is complete: flushes it and renames `OUT.csv.partial` to `OUT.csv`.
    pub fn finish(mut self) -> Result<PathBuf> {
        self.flush()?;
        std::fs::rename(&self.partial, &self.out).map_err(|io| SamError::Write {
            path: self.out.clone(),
            io,
        })?;
        Ok(self.out)
    }

    /// The run stopped early: flushes what was written and keeps it as `OUT.csv.partial`
    /// (whose path is returned); `OUT.csv` is not created.
    pub fn keep_partial(mut self) -> Result<PathBuf> {
        self.flush()?;
        Ok(self.partial)
    }
}
