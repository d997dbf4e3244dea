//! Tables: the paper's output list as CSV that loads straight into pandas or Excel.
//!
//! Columns, in order: `t, alpha_deg, H_mag, omega1, omega2, omega3, eps1, eps2, eps3, eps4,
//! eps_sq`, then `NAME, NAME_dot` for each internal coordinate; the exact model's table
//! appends [`EXACT_COLUMNS`] (T + V, the dissipated work, H in N). Units are in
//! `docs/output.md`. Numbers are written in their shortest round-trip form (`ryu`). Every
//! output goes first to a visible `NAME.partial` beside its target and is renamed into
//! place when complete ([`write_atomic`], [`crate::table_file`]), so a failed run never
//! leaves a half-written file under the final name, and nothing hidden.

use crate::engine::Row;
use crate::error::{Result, SamError};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Columns the exact model's table appends after the coordinates: T + V (J), the work
/// dissipated by the D_r since t = 0 (J, positive), and the N-components of H (N m s).
pub const EXACT_COLUMNS: [&str; 5] = ["T_plus_V", "W_dissipated", "H_N1", "H_N2", "H_N3"];

/// Whether a table of `rows` carries [`EXACT_COLUMNS`]: rows of the exact model do.
pub fn has_energy(rows: &[Row]) -> bool {
    rows.first()
        .is_some_and(|r| r.energy_j.is_some() && r.energy_balance_j.is_some())
}

/// The columns every table starts with, before the coordinates' `NAME, NAME_dot` pairs.
pub const STATE_COLUMNS: [&str; 11] = [
    "t",
    "alpha_deg",
    "H_mag",
    "omega1",
    "omega2",
    "omega3",
    "eps1",
    "eps2",
    "eps3",
    "eps4",
    "eps_sq",
];

/// Whether a coordinate named `name` would repeat one of the table's own columns
/// ([`STATE_COLUMNS`], [`EXACT_COLUMNS`]) in its `name` or `name_dot` column.
pub fn is_table_column(name: &str) -> bool {
    let rate = format!("{name}_dot");
    STATE_COLUMNS
        .iter()
        .chain(EXACT_COLUMNS.iter())
        .any(|c| *c == name || *c == rate)
}

/// The header of the table for coordinates `names`, with [`EXACT_COLUMNS`] if `exact`.
pub fn header(names: &[String], exact: bool) -> Vec<String> {
    let mut h: Vec<String> = STATE_COLUMNS.iter().map(|s| s.to_string()).collect();
    for n in names {
        h.push(n.clone());
        h.push(format!("{n}_dot"));
    }
    if exact {
        h.extend(EXACT_COLUMNS.iter().map(|s| s.to_string()));
    }
    h
}

/// Appends `x` in its shortest round-trip form (`ryu`: `0.1`, `1e-7`, `-2.5e21`), which
/// `str::parse::<f64>`, pandas and Excel read back exactly.
fn push_number(x: f64, line: &mut Vec<u8>, buffer: &mut ryu::Buffer) {
    line.extend_from_slice(buffer.format(x).as_bytes());
}

/// Hands `value` the numbers of one row of the table, in the columns of [`header`] (with
/// [`EXACT_COLUMNS`] if `exact`): what [`format_row`] writes, and what Python's tables hold
/// without going through the text.
pub fn row_values(row: &Row, exact: bool, mut value: impl FnMut(f64)) {
    value(row.t_s);
    value(row.alpha_deg);
    value(row.h_mag);
    row.omega.iter().for_each(|&x| value(x));
    row.eps.iter().for_each(|&x| value(x));
    value(row.eps_sq());
    for (&q, &q_dot) in row.q.iter().zip(&row.q_dot) {
        value(q);
        value(q_dot);
    }
    if exact {
        let (e, b) = (
            row.energy_j.unwrap_or(f64::NAN),
            row.energy_balance_j.unwrap_or(f64::NAN),
        );
        // E_bal = T + V − W_D with W_D ≤ 0 the work of the D_r: dissipated = −W_D = E_bal − E.
        for x in [e, b - e, row.h_n[0], row.h_n[1], row.h_n[2]] {
            value(x);
        }
    }
}

/// Appends one row of the table, in the columns of [`header`] (with [`EXACT_COLUMNS`] if
/// `exact`), and a newline: numbers only, so no field needs quoting.
pub fn format_row(row: &Row, exact: bool, line: &mut Vec<u8>) {
    let mut buffer = ryu::Buffer::new();
    let mut first = true;
    row_values(row, exact, |x| {
        if !first {
            line.push(b',');
        }
        first = false;
        push_number(x, line, &mut buffer);
    });
    line.push(b'\n');
}

/// The header line of the table (CSV-quoted where a name needs it), with a newline.
pub fn header_line(names: &[String], exact: bool) -> std::result::Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header(names, exact))?;
    w.into_inner().map_err(|e| e.into_error().into())
}

/// The table as CSV text. Writing to memory fails only if the CSV writer does.
pub fn to_csv(rows: &[Row], names: &[String]) -> std::result::Result<Vec<u8>, csv::Error> {
    let exact = has_energy(rows);
    let mut out = header_line(names, exact)?;
    for r in rows {
        format_row(r, exact, &mut out);
    }
    Ok(out)
}

/// `NAME.partial` beside `path` (`OUT.csv` → `OUT.csv.partial`): where an output lives
/// until it is complete. A visible name, so that nothing hidden is ever left behind.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_os_string();
    name.push(".partial");
    PathBuf::from(name)
}

fn write_error(path: &Path, io: std::io::Error) -> SamError {
    SamError::Write {
        path: path.to_path_buf(),
        io,
    }
}

/// Writes `bytes` to `path` atomically: to `path.partial` first, renamed onto `path` when
/// complete (the partial file is removed if writing fails). The partial file is taken as
/// a streamed table's is ([`crate::table_file::claim`]): created fresh, never through a
/// symbolic link, and refused while another sam writes it.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let partial = partial_path(path);
    let (mut file, _) = crate::table_file::claim(&partial, true)?;
    let written = file.write_all(bytes).and_then(|()| file.flush());
    if let Err(io) = written {
        let _ = std::fs::remove_file(&partial);
        return Err(write_error(&partial, io));
    }
    std::fs::rename(&partial, path).map_err(|io| {
        let _ = std::fs::remove_file(&partial);
        write_error(path, io)
    })
}

/// A picture of `size` pixels drawn by `draw` into an RGB buffer, as PNG bytes.
pub fn png_bytes(
    size: (u32, u32),
    draw: impl FnOnce(&mut [u8]) -> Result<()>,
) -> std::result::Result<Vec<u8>, PngError> {
    let mut rgb = vec![0_u8; size.0 as usize * size.1 as usize * 3];
    draw(&mut rgb).map_err(PngError::Draw)?;
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, size.0, size.1);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(PngError::Encode)?;
        writer.write_image_data(&rgb).map_err(PngError::Encode)?;
    }
    Ok(bytes)
}

/// Why a PNG could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    /// Drawing failed.
    #[error("{0}")]
    Draw(SamError),
    /// Encoding failed.
    #[error("encoding the PNG: {0}")]
    Encode(png::EncodingError),
}

impl PngError {
    /// As a [`SamError`] naming `path`.
    pub fn at(self, path: &Path) -> SamError {
        match self {
            PngError::Draw(e) => e,
            PngError::Encode(e) => write_error(path, std::io::Error::other(e.to_string())),
        }
    }
}

/// Writes the table of `rows` to `path` atomically.
pub fn write_table(path: &Path, rows: &[Row], names: &[String]) -> Result<()> {
    let csv = to_csv(rows, names).map_err(|e| write_error(path, std::io::Error::other(e)))?;
    write_atomic(path, &csv)
}

/// A table read back from a CSV file that sam wrote.
#[derive(Debug, Clone)]
pub struct Table {
    /// Coordinate names, from the `NAME, NAME_dot` column pairs.
    pub coordinates: Vec<String>,
    /// The rows. A linear model's table holds |H| only, so there `h_n` is (|H|, 0, 0) and
    /// the energy fields are empty; an exact model's table fills them from its
    /// [`EXACT_COLUMNS`].
    pub rows: Vec<Row>,
    /// Whether the table has the [`EXACT_COLUMNS`].
    pub exact: bool,
}

/// Reads a table written by `sam run` or `sam compare` whole, through
/// [`crate::table_read::TableReader`] (whose errors name the file, the line and what is
/// wrong). A figure of a table of any length streams it instead ([`crate::plot::plot_tables`]).
pub fn read_table(path: &Path) -> Result<Table> {
    let mut reader = crate::table_read::TableReader::open(path)?;
    let mut rows = Vec::new();
    let mut row = reader.blank_row();
    while reader.next_into(&mut row)? {
        rows.push(row.clone());
    }
    Ok(Table {
        coordinates: reader.coordinates().to_vec(),
        rows,
        exact: reader.exact(),
    })
}
