//! Tables: the paper's output list as CSV that loads straight into pandas or Excel.
//!
//! Columns, in order: `t, alpha_deg, H_mag, omega1, omega2, omega3, eps1, eps2, eps3, eps4,
//! eps_sq`, then `NAME, NAME_dot` for each internal coordinate; the exact model's table
//! appends [`EXACT_COLUMNS`] (T + V, the dissipated work, H in N). Units are in
//! `docs/output.md`. Files are written to a temporary file beside the target and renamed
//! into place, so a failed run never leaves a half-written table.

use crate::engine::Row;
use crate::error::{Reason, Result, SamError};
use crate::jet::Vec3;
use std::io::Write;
use std::path::Path;

/// Columns the exact model's table appends after the coordinates: T + V (J), the work
/// dissipated by the D_r since t = 0 (J, positive), and the N-components of H (N m s).
pub const EXACT_COLUMNS: [&str; 5] = ["T_plus_V", "W_dissipated", "H_N1", "H_N2", "H_N3"];

/// Whether a table of `rows` carries [`EXACT_COLUMNS`]: rows of the exact model do.
pub fn has_energy(rows: &[Row]) -> bool {
    rows.first()
        .is_some_and(|r| r.energy_j.is_some() && r.energy_balance_j.is_some())
}

/// The header of the table for coordinates `names`, with [`EXACT_COLUMNS`] if `exact`.
pub fn header(names: &[String], exact: bool) -> Vec<String> {
    let mut h: Vec<String> = [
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
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for n in names {
        h.push(n.clone());
        h.push(format!("{n}_dot"));
    }
    if exact {
        h.extend(EXACT_COLUMNS.iter().map(|s| s.to_string()));
    }
    h
}

/// The table as CSV text. Writing to memory fails only if the CSV writer does.
pub fn to_csv(rows: &[Row], names: &[String]) -> std::result::Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let exact = has_energy(rows);
    w.write_record(header(names, exact))?;
    let mut rec: Vec<String> = Vec::new();
    for r in rows {
        rec.clear();
        rec.push(r.t_s.to_string());
        rec.push(r.alpha_deg.to_string());
        rec.push(r.h_mag.to_string());
        rec.extend(r.omega.iter().map(|x| x.to_string()));
        rec.extend(r.eps.iter().map(|x| x.to_string()));
        rec.push(r.eps_sq().to_string());
        for k in 0..r.q.len() {
            rec.push(r.q[k].to_string());
            rec.push(r.q_dot[k].to_string());
        }
        if exact {
            let (e, b) = (
                r.energy_j.unwrap_or(f64::NAN),
                r.energy_balance_j.unwrap_or(f64::NAN),
            );
            rec.push(e.to_string());
            // E_bal = T + V − W_D with W_D ≤ 0 the work of the D_r: dissipated = −W_D = E_bal − E.
            rec.push((b - e).to_string());
            rec.extend(r.h_n.iter().map(|x| x.to_string()));
        }
        w.write_record(&rec)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// A temporary file in the folder of `path`, ending in `suffix`: write it, then
/// [`persist`] it onto `path`, so that `path` is never seen half-written.
pub fn temp_beside(path: &Path, suffix: &str) -> Result<tempfile::NamedTempFile> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    tempfile::Builder::new()
        .suffix(suffix)
        .tempfile_in(dir)
        .map_err(|io| write_error(path, io))
}

/// Renames a finished temporary file onto `path`, readable by all like any output
/// (a temporary file is created private).
pub fn persist(tmp: tempfile::NamedTempFile, path: &Path) -> Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644))
            .map_err(|io| write_error(path, io))?;
    }
    tmp.persist(path).map_err(|e| write_error(path, e.error))?;
    Ok(())
}

fn write_error(path: &Path, io: std::io::Error) -> SamError {
    SamError::Write {
        path: path.to_path_buf(),
        io,
    }
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut tmp = temp_beside(path, ".tmp")?;
    tmp.write_all(bytes).map_err(|io| write_error(path, io))?;
    tmp.flush().map_err(|io| write_error(path, io))?;
    persist(tmp, path)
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

/// Reads a table written by `sam run` or `sam compare`; errors name the file, the line and
/// the column.
pub fn read_table(path: &Path) -> Result<Table> {
    let file = path.display().to_string();
    let bad = |field: String, reason: Reason| SamError::Input {
        file: file.clone(),
        field,
        reason,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| match e.into_kind() {
        csv::ErrorKind::Io(io) => SamError::Read {
            file: file.clone(),
            io,
        },
        other => bad(
            "header".into(),
            Reason::Csv {
                message: format!("{other:?}"),
            },
        ),
    })?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| {
            bad(
                "header".into(),
                Reason::Csv {
                    message: e.to_string(),
                },
            )
        })?
        .iter()
        .map(str::to_string)
        .collect();
    let fixed = header_of_fixed_columns();
    if header.len() < fixed.len() || header[..fixed.len()] != fixed[..] {
        return Err(bad(
            "header".into(),
            Reason::NotASamTable {
                expected: fixed.join(","),
            },
        ));
    }
    let exact = header.len() >= fixed.len() + EXACT_COLUMNS.len()
        && header[header.len() - EXACT_COLUMNS.len()..] == EXACT_COLUMNS[..];
    let extra = &header[fixed.len()..header.len() - if exact { EXACT_COLUMNS.len() } else { 0 }];
    if !extra.len().is_multiple_of(2) || extra.chunks(2).any(|p| p[1] != format!("{}_dot", p[0])) {
        return Err(bad("header".into(), Reason::ColumnsNotPaired));
    }
    let coordinates: Vec<String> = extra.chunks(2).map(|p| p[0].clone()).collect();
    let n = coordinates.len();
    let mut rows = Vec::new();
    for (line, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| {
            bad(
                format!("line {}", line + 2),
                Reason::Csv {
                    message: e.to_string(),
                },
            )
        })?;
        let mut v = Vec::with_capacity(rec.len());
        for (k, cell) in rec.iter().enumerate() {
            let x: f64 = cell.trim().parse().map_err(|_| {
                bad(
                    format!(
                        "line {}, column {}",
                        line + 2,
                        header.get(k).map_or("?", |s| s)
                    ),
                    Reason::NotANumber {
                        cell: cell.to_string(),
                    },
                )
            })?;
            v.push(x);
        }
        if v.len() != header.len() {
            return Err(bad(format!("line {}", line + 2), Reason::WrongColumnCount));
        }
        let e = 11 + 2 * n; // first of the exact columns, if any
        rows.push(Row {
            t_s: v[0],
            alpha_deg: v[1],
            h_mag: v[2],
            h_n: if exact {
                Vec3::new(v[e + 2], v[e + 3], v[e + 4])
            } else {
                Vec3::new(v[2], 0.0, 0.0)
            },
            omega: Vec3::new(v[3], v[4], v[5]),
            eps: [v[6], v[7], v[8], v[9]],
            q: (0..n).map(|r| v[11 + 2 * r]).collect(),
            q_dot: (0..n).map(|r| v[12 + 2 * r]).collect(),
            energy_balance_j: exact.then(|| v[e] + v[e + 1]),
            energy_j: exact.then(|| v[e]),
        });
    }
    if rows.is_empty() {
        return Err(bad("rows".into(), Reason::NoRows));
    }
    Ok(Table {
        coordinates,
        rows,
        exact,
    })
}

fn header_of_fixed_columns() -> Vec<String> {
    header(&[], false)
}
