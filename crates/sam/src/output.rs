//! Tables: the paper's output list as CSV that loads straight into pandas or Excel.
//!
//! Columns, in order: `t, alpha_deg, H_mag, omega1, omega2, omega3, eps1, eps2, eps3, eps4,
//! eps_sq`, then `NAME, NAME_dot` for each internal coordinate. Files are written to a
//! temporary file beside the target and renamed into place, so a failed run never leaves
//! a half-written table.

use crate::engine::Row;
use crate::error::{Result, SamError};
use std::io::Write;
use std::path::Path;

/// The header of the table for coordinates `names`.
pub fn header(names: &[String]) -> Vec<String> {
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
    h
}

/// The table as CSV text.
pub fn to_csv(rows: &[Row], names: &[String]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| SamError::Write {
        path: "table".into(),
        io: std::io::Error::other(e.to_string()),
    };
    w.write_record(header(names)).map_err(io)?;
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
        w.write_record(&rec).map_err(io)?;
    }
    w.into_inner().map_err(|e| SamError::Write {
        path: "table".into(),
        io: std::io::Error::other(e.to_string()),
    })
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let err = |io| SamError::Write {
        path: path.to_path_buf(),
        io,
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(err)?;
    tmp.write_all(bytes).map_err(err)?;
    tmp.flush().map_err(err)?;
    tmp.persist(path).map_err(|e| err(e.error))?;
    Ok(())
}

/// Writes the table of `rows` to `path` atomically.
pub fn write_table(path: &Path, rows: &[Row], names: &[String]) -> Result<()> {
    write_atomic(path, &to_csv(rows, names)?)
}
