//! Tables read back row by row: [`TableReader`] checks the header of a table sam wrote
//! and then yields one [`Row`] at a time, so a reader of a table of any length (`sam plot`,
//! the figures drawn after a run) holds one row, not the table.
//!
//! A table that is not one of sam's, or a row that is torn or holds something that is not
//! a number, is refused with a [`SamError::Table`] naming the file, the line and what is
//! wrong ([`TableProblem`]). A line longer than [`MAX_TABLE_LINE_BYTES`] (a file of NUL
//! bytes, `/dev/zero`, a binary file) is refused when the reader reaches that length, so
//! no line is ever held whole in memory beyond the cap.

use crate::engine::Row;
use crate::error::{Result, SamError};
use crate::jet::Vec3;
use crate::output::EXACT_COLUMNS;
use std::fmt;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

/// Longest line of a table sam reads back, bytes (1 MiB). A row of sam's holds
/// 11 + 2n (+ 5) numbers of at most 25 characters each, and its header names of at most
/// 100 characters: under 220 kB at the cap of 1000 coordinates.
pub const MAX_TABLE_LINE_BYTES: usize = 1 << 20;

/// What is wrong with a table read back.
#[derive(Debug, Clone, PartialEq)]
pub enum TableProblem {
    /// The header does not start with the columns every table of sam starts with.
    NotASamTable {
        /// The columns it must start with.
        expected: String,
    },
    /// After `eps_sq` the columns are not pairs `NAME, NAME_dot`.
    ColumnsNotPaired,
    /// A column's name holds a control character (an escape sequence, a carriage return):
    /// sam names its columns with letters, digits and `_` only, so the table is not one
    /// of sam's, and the name is not drawn into a figure's legend.
    ControlInHeader {
        /// The column, 1-based.
        column: usize,
        /// Its name, control characters (line breaks too) escaped, cut to 60 characters.
        name: String,
    },
    /// A row has more or fewer cells than the header.
    WrongColumnCount {
        /// Cells in the row.
        found: usize,
        /// Cells in the header.
        expected: usize,
    },
    /// A cell is not a number.
    NotANumber {
        /// The column's name.
        column: String,
        /// The cell (cut to 40 characters).
        cell: String,
    },
    /// The file is empty (no header).
    Empty,
    /// The table has a header but no rows.
    NoRows,
    /// No row has a finite t and α: a figure of it would be empty axes.
    NothingToDraw {
        /// Rows in the table.
        rows: u64,
    },
    /// A line is longer than [`MAX_TABLE_LINE_BYTES`].
    LineTooLong,
}

impl fmt::Display for TableProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use TableProblem::*;
        match self {
            NotASamTable { expected } => {
                write!(f, "not a sam table: its columns must start with {expected}")
            }
            ColumnsNotPaired => write!(
                f,
                "after eps_sq the columns must come in pairs NAME, NAME_dot"
            ),
            WrongColumnCount { found, expected } => {
                let cells = if *found == 1 { "cell" } else { "cells" };
                write!(
                    f,
                    "the row has {found} {cells} where the header has {expected}: it is \
                     cut short or damaged"
                )
            }
            ControlInHeader { column, name } => write!(
                f,
                "not a sam table: the name of column {column}, `{name}`, holds a control \
                 character (sam names its columns with letters, digits and _ only)"
            ),
            // The cell is the file's text: its control characters are shown escaped, never
            // written raw to the terminal (as in every input error).
            NotANumber { column, cell } => write!(
                f,
                "column {}: `{}` is not a number",
                crate::error::escape_controls(column),
                crate::error::escape_controls(cell)
            ),
            Empty => write!(f, "the file is empty (no header, no rows)"),
            NoRows => write!(f, "the table has a header but no rows"),
            NothingToDraw { rows } => write!(
                f,
                "nothing to draw: t or alpha_deg is NaN or infinite in every row ({}); no \
                 plot was written",
                crate::units::count(*rows, "row", "rows")
            ),
            LineTooLong => write!(
                f,
                "the line is longer than {} bytes: not a sam table (sam's lines are under \
                 220 kB)",
                MAX_TABLE_LINE_BYTES
            ),
        }
    }
}

/// A table of sam opened for reading: its header checked, its rows read one at a time.
#[derive(Debug)]
pub struct TableReader {
    file: String,
    reader: csv::Reader<LineCapped<BufReader<File>>>,
    record: csv::ByteRecord,
    header: Vec<String>,
    coordinates: Vec<String>,
    exact: bool,
    /// Line of the last row read (the header is line 1).
    line: u64,
    rows: u64,
}

/// Longest cell quoted in a message, characters.
const CELL_SHOWN: usize = 40;

impl TableReader {
    /// Opens the table at `path` and checks its header.
    pub fn open(path: &Path) -> Result<TableReader> {
        let file = path.display().to_string();
        let opened = File::open(path).map_err(|io| SamError::Read {
            file: file.clone(),
            io,
        })?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(LineCapped::new(BufReader::with_capacity(1 << 16, opened)));
        let mut record = csv::ByteRecord::new();
        let got = reader
            .read_byte_record(&mut record)
            .map_err(|e| read_error(&file, e))?;
        let table_error = |problem| SamError::Table {
            file: file.clone(),
            line: Some(1),
            problem,
        };
        if !got {
            return Err(SamError::Table {
                file: file.clone(),
                line: None,
                problem: TableProblem::Empty,
            });
        }
        let header: Vec<String> = record
            .iter()
            .map(|c| String::from_utf8_lossy(c).into_owned())
            .collect();
        if let Some((k, name)) = header
            .iter()
            .enumerate()
            .find(|(_, h)| h.chars().any(char::is_control))
        {
            return Err(table_error(TableProblem::ControlInHeader {
                column: k + 1,
                name: crate::expr::one_line(
                    &crate::error::escape_controls(&name.replace('\n', "<U+000A>")),
                    60,
                ),
            }));
        }
        let fixed = crate::output::header(&[], false);
        if header.len() < fixed.len() || header[..fixed.len()] != fixed[..] {
            return Err(table_error(TableProblem::NotASamTable {
                expected: fixed.join(","),
            }));
        }
        let exact = header.len() >= fixed.len() + EXACT_COLUMNS.len()
            && header[header.len() - EXACT_COLUMNS.len()..] == EXACT_COLUMNS[..];
        let end = header.len() - if exact { EXACT_COLUMNS.len() } else { 0 };
        let extra = &header[fixed.len()..end];
        if !extra.len().is_multiple_of(2)
            || extra.chunks(2).any(|p| p[1] != format!("{}_dot", p[0]))
        {
            return Err(table_error(TableProblem::ColumnsNotPaired));
        }
        let coordinates = extra.chunks(2).map(|p| p[0].clone()).collect();
        Ok(TableReader {
            file,
            reader,
            record,
            header,
            coordinates,
            exact,
            line: 1,
            rows: 0,
        })
    }

    /// The coordinates' names, from the `NAME, NAME_dot` column pairs.
    pub fn coordinates(&self) -> &[String] {
        &self.coordinates
    }

    /// Whether the table has the exact model's [`EXACT_COLUMNS`].
    pub fn exact(&self) -> bool {
        self.exact
    }

    /// Rows read so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// A row with room for this table's coordinates, to be filled by [`TableReader::next_into`].
    pub fn blank_row(&self) -> Row {
        let n = self.coordinates.len();
        Row {
            t_s: 0.0,
            alpha_deg: 0.0,
            h_mag: 0.0,
            h_n: Vec3::zeros(),
            omega: Vec3::zeros(),
            eps: [0.0; 4],
            q: vec![0.0; n],
            q_dot: vec![0.0; n],
            energy_balance_j: None,
            energy_j: None,
        }
    }

    /// Reads the next row into `row` (its `q`, `q_dot` resized to the coordinates);
    /// false at the end of the table. The end of a table without rows is an error
    /// ([`TableProblem::NoRows`]).
    pub fn next_into(&mut self, row: &mut Row) -> Result<bool> {
        let got = self
            .reader
            .read_byte_record(&mut self.record)
            .map_err(|e| read_error(&self.file, e))?;
        if !got {
            if self.rows == 0 {
                return Err(SamError::Table {
                    file: self.file.clone(),
                    line: Some(self.line + 1),
                    problem: TableProblem::NoRows,
                });
            }
            return Ok(false);
        }
        self.line = self.record.position().map_or(self.line + 1, |p| p.line());
        let expected = self.header.len();
        if self.record.len() != expected {
            return Err(self.problem(TableProblem::WrongColumnCount {
                found: self.record.len(),
                expected,
            }));
        }
        let n = self.coordinates.len();
        row.q.resize(n, 0.0);
        row.q_dot.resize(n, 0.0);
        let mut fixed = [0.0; 11];
        let mut exact = [0.0; 5];
        let e = 11 + 2 * n; // first of the exact columns, if any
        for k in 0..expected {
            let x = self.cell(k)?;
            match k {
                k if k < 11 => fixed[k] = x,
                k if k < e && (k - 11) % 2 == 0 => row.q[(k - 11) / 2] = x,
                k if k < e => row.q_dot[(k - 12) / 2] = x,
                k => exact[k - e] = x,
            }
        }
        row.t_s = fixed[0];
        row.alpha_deg = fixed[1];
        row.h_mag = fixed[2];
        row.omega = Vec3::new(fixed[3], fixed[4], fixed[5]);
        row.eps = [fixed[6], fixed[7], fixed[8], fixed[9]];
        if self.exact {
            row.h_n = Vec3::new(exact[2], exact[3], exact[4]);
            row.energy_j = Some(exact[0]);
            row.energy_balance_j = Some(exact[0] + exact[1]);
        } else {
            row.h_n = Vec3::new(fixed[2], 0.0, 0.0);
            row.energy_j = None;
            row.energy_balance_j = None;
        }
        self.rows += 1;
        Ok(true)
    }

    /// Cell `k` of the current record as a number.
    fn cell(&self, k: usize) -> Result<f64> {
        let bytes = self.record.get(k).unwrap_or_default();
        std::str::from_utf8(bytes)
            .ok()
            .and_then(|s| s.trim().parse::<f64>().ok())
            .ok_or_else(|| {
                let text = String::from_utf8_lossy(bytes);
                let mut cell: String = text.chars().take(CELL_SHOWN).collect();
                if text.chars().count() > CELL_SHOWN {
                    cell.push('…');
                }
                self.problem(TableProblem::NotANumber {
                    column: self.header[k].clone(),
                    cell,
                })
            })
    }

    fn problem(&self, problem: TableProblem) -> SamError {
        SamError::Table {
            file: self.file.clone(),
            line: Some(self.line),
            problem,
        }
    }
}

fn read_error(file: &str, e: csv::Error) -> SamError {
    // Byte records of a flexible reader fail only on reading; any other kind is named
    // plainly rather than in the csv crate's words.
    let io = match e.into_kind() {
        csv::ErrorKind::Io(io) => io,
        _ => std::io::Error::other("not readable as CSV"),
    };
    if let Some(LineTooLong { line }) = io.get_ref().and_then(|e| e.downcast_ref()) {
        return SamError::Table {
            file: file.to_string(),
            line: Some(*line),
            problem: TableProblem::LineTooLong,
        };
    }
    SamError::Read {
        file: file.to_string(),
        io,
    }
}

/// A line of a table over [`MAX_TABLE_LINE_BYTES`]: the error [`LineCapped`] reads.
#[derive(Debug, thiserror::Error)]
#[error("line {line} is longer than {MAX_TABLE_LINE_BYTES} bytes")]
struct LineTooLong {
    /// The line (1: the header).
    line: u64,
}

/// A reader that fails once a line grows beyond [`MAX_TABLE_LINE_BYTES`], so the CSV
/// reader above it never buffers more than that for one record.
#[derive(Debug)]
struct LineCapped<R> {
    inner: R,
    /// Bytes since the last line break.
    since_break: usize,
    /// The line being read (1: the first).
    line: u64,
}

impl<R> LineCapped<R> {
    fn new(inner: R) -> Self {
        LineCapped {
            inner,
            since_break: 0,
            line: 1,
        }
    }
}

impl<R: Read> Read for LineCapped<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let got = self.inner.read(buf)?;
        let too_long =
            |line| std::io::Error::new(std::io::ErrorKind::InvalidData, LineTooLong { line });
        // Bytes of the current line so far, and where it starts in this read.
        let mut length = self.since_break;
        let mut from = 0;
        for (k, _) in buf[..got].iter().enumerate().filter(|(_, &b)| b == b'\n') {
            if length + (k - from) > MAX_TABLE_LINE_BYTES {
                return Err(too_long(self.line));
            }
            self.line += 1;
            length = 0;
            from = k + 1;
        }
        self.since_break = length + (got - from);
        if self.since_break > MAX_TABLE_LINE_BYTES {
            return Err(too_long(self.line));
        }
        Ok(got)
    }
}
