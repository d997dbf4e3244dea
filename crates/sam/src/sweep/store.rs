//! The sweep table on disk: rows appended whole while cases run, resumed after an
//! interruption, sorted into place at the end, and shards merged.
//!
//! Beside `OUT.csv` sam keeps two files:
//!
//! - `OUT.csv.sweep`, written first: the sweep's hash (of the sweep file and the system
//!   file), the shard and the number of cases. A rerun whose files hash differently is
//!   refused instead of mixing cases of two sweeps.
//! - `OUT.csv.partial` while cases run: the header, then one line per finished case in the
//!   order they finish, each written with a single `write`, so a kill (even SIGKILL) leaves
//!   whole lines only; a torn last line (a crash of the machine) is dropped on resume.
//!
//! When every case of the shard is done, the lines are sorted by case index into the
//! partial file, which is renamed to `OUT.csv`.
//!
//! The partial file is held under an exclusive lock ([`claim`]) from the start of the
//! sweep to its end, so a second sweep writing the same `-o` (a resubmitted job beside a
//! still-running one) is refused before it runs a case, naming the first's process; a
//! partial file left by a stopped or killed sweep, whose lock died with it, is resumed.

use super::cases::Shard;
use super::table::assemble;
use super::SweepError;
use crate::table_file::{claim, Found};
use crate::SamError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// What `OUT.csv.sweep` records.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sidecar {
    /// The sweep file, as named on the command line.
    pub sweep: String,
    /// Hash of the sweep file and its system file.
    pub hash: String,
    /// `K/N`.
    pub shard: String,
    /// Cases in the whole sweep (all shards).
    pub total_cases: usize,
    /// Hash of the sweep file and its system file alone (without the options), so that a
    /// refused resume can say which changed; absent in sidecars of older sams and merges.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub files: Option<String>,
    /// The integrator options the cases ran with (`rtol = …, atol = …, method = …`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub options: Option<String>,
    /// The `--tables DIR` the cases ran with, as given; absent: none (or an older sam).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tables: Option<String>,
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut s = path.as_os_str().to_os_string();
    s.push(suffix);
    PathBuf::from(s)
}

/// `OUT.csv.sweep`.
pub fn sidecar_path(out: &Path) -> PathBuf {
    with_suffix(out, ".sweep")
}

/// `OUT.csv.partial`.
pub fn partial_path(out: &Path) -> PathBuf {
    with_suffix(out, ".partial")
}

fn write_err(path: &Path, io: std::io::Error) -> SweepError {
    SweepError::Sam(SamError::Write {
        path: path.to_path_buf(),
        io,
    })
}

fn read_err(path: &Path, io: std::io::Error) -> SweepError {
    SweepError::Sam(SamError::read(&path.display().to_string(), io))
}

/// Reads the sidecar `path` of a table being written or resumed (`OUT.csv.sweep`); one that
/// is not a record sam wrote is refused as "not a sam sweep record (why); remove it or
/// choose another -o" ([`read_record`]).
pub fn read_sidecar(path: &Path) -> Result<Sidecar, SweepError> {
    read_record(path, "remove it or choose another -o")
}

/// Reads the sidecar `path` of a finished shard table given to [`merge`]; one that is not
/// a record sam wrote is refused, advising to rerun that shard.
pub fn read_part_sidecar(path: &Path) -> Result<Sidecar, SweepError> {
    read_record(path, "rerun that shard to write its table and record again")
}

/// Longest sidecar read, bytes: sam writes a few hundred.
const MAX_RECORD_BYTES: u64 = 64 * 1024;

/// The fields a sidecar has.
const RECORD_FIELDS: [&str; 7] = [
    "sweep",
    "hash",
    "shard",
    "total_cases",
    "files",
    "options",
    "tables",
];

/// Reads a sidecar. A file that cannot be read is a read error; one that is not a record
/// sam wrote (another program's JSON or TOML, a record cut short, random bytes) is
/// refused as "`path`: not a sam sweep record (why); `advice`", in the record's words
/// (never the TOML reader's or Rust's).
pub fn read_record(path: &Path, advice: &str) -> Result<Sidecar, SweepError> {
    let file = path.display().to_string();
    let opened = std::fs::File::open(path).map_err(|io| read_err(path, io))?;
    let mut bytes = Vec::new();
    opened
        .take(MAX_RECORD_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|io| read_err(path, io))?;
    parse_record(&bytes).map_err(|why| SweepError::Resume {
        file,
        reason: format!("not a sam sweep record ({why}); {advice}"),
    })
}

/// A sidecar's bytes as a [`Sidecar`], or why they are none, in a few words.
fn parse_record(bytes: &[u8]) -> Result<Sidecar, String> {
    use crate::error::escape_controls;
    if bytes.len() as u64 > MAX_RECORD_BYTES {
        return Err(format!(
            "it is longer than {}, and a record is a few lines",
            crate::units::count(MAX_RECORD_BYTES, "byte", "bytes")
        ));
    }
    let text = std::str::from_utf8(bytes).map_err(|_| "it is not text".to_string())?;
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let at = e.span().map_or(0, |s| s.start).min(text.len());
        let line = text[..at].matches('\n').count() + 1;
        // Whole lines that read, and a last line without its end that does not: cut.
        let whole = &text[..whole_len(text.as_bytes())];
        let cut =
            whole.len() < text.len() && whole.parse::<toml::Table>().is_ok_and(|t| !t.is_empty());
        if cut {
            let last = whole.matches('\n').count() + 1;
            format!("its last line, line {last}, is cut short")
        } else {
            format!("line {line} is not TOML")
        }
    })?;
    if table.is_empty() {
        return Err("it is empty".into());
    }
    if let Some(k) = table.keys().find(|k| !RECORD_FIELDS.contains(&k.as_str())) {
        return Err(format!(
            "it has a field `{}`, which a record has not",
            escape_controls(k)
        ));
    }
    let text_of = |key: &str| -> Result<Option<String>, String> {
        match table.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(_) => Err(format!("its `{key}` is not text")),
        }
    };
    let needed = |key: &str| -> Result<String, String> {
        text_of(key)?.ok_or_else(|| format!("it has no `{key}`"))
    };
    let (sweep, hash, shard) = (needed("sweep")?, needed("hash")?, needed("shard")?);
    if Shard::parse(&shard).is_err() {
        return Err(format!(
            "its `shard` is \"{}\", not K/N",
            escape_controls(&shard)
        ));
    }
    let total_cases = match table.get("total_cases") {
        None => return Err("it has no `total_cases`".into()),
        Some(toml::Value::Integer(n)) if *n >= 1 => usize::try_from(*n)
            .map_err(|_| "its `total_cases` is more cases than a sweep has".to_string())?,
        Some(_) => return Err("its `total_cases` is not a count of cases".into()),
    };
    Ok(Sidecar {
        sweep,
        hash,
        shard,
        total_cases,
        files: text_of("files")?,
        options: text_of("options")?,
        tables: text_of("tables")?,
    })
}

fn write_sidecar(path: &Path, s: &Sidecar) -> Result<(), SweepError> {
    let body = toml::to_string(s).map_err(|e| write_err(path, std::io::Error::other(e)))?;
    let text = format!("# Written by `sam sweep`: the sweep this table belongs to.\n{body}");
    crate::output::write_atomic(path, text.as_bytes()).map_err(SweepError::Sam)
}

/// A table split into lines: the header, the (index, line) rows, and the length of the
/// whole lines (a torn last line beyond it is left out).
type Lines = (Vec<u8>, Vec<(usize, Vec<u8>)>, usize);

/// Splits table text into its header line and (index, line) pairs; a last line without
/// its `\n` is torn and left out.
fn split_lines(bytes: &[u8], file: &Path) -> Result<Lines, SweepError> {
    let whole = whole_len(bytes);
    let mut lines = bytes[..whole].split_inclusive(|&b| b == b'\n');
    let header = lines.next().unwrap_or_default().to_vec();
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        let index = line
            .split(|&b| b == b',')
            .next()
            .and_then(|f| std::str::from_utf8(f).ok())
            .and_then(|f| f.parse::<usize>().ok())
            .ok_or_else(|| SweepError::Resume {
                file: file.display().to_string(),
                reason: format!("line {} is not a row of a sweep table", k + 2),
            })?;
        rows.push((index, line.to_vec()));
    }
    Ok((header, rows, whole))
}

/// The table being written for one shard of a sweep.
pub struct Output {
    out: PathBuf,
    header_line: Vec<u8>,
    done: BTreeMap<usize, Vec<u8>>,
    /// `OUT.csv.partial`, held under this process's lock ([`claim`]) until the sweep ends.
    file: std::fs::File,
    /// Bytes of whole lines in it (where a failed write is cut back to).
    len: u64,
    /// Whether this open created the partial file ([`Found::Fresh`]).
    fresh: bool,
    /// Whether this open wrote `OUT.csv.sweep` where there was none.
    wrote_side: bool,
    /// The file the finished cases were read from.
    from: PathBuf,
}

/// The length of the whole lines of `bytes` (a torn last line beyond it is left out).
fn whole_len(bytes: &[u8]) -> usize {
    bytes.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1)
}

impl Output {
    /// Opens `out` for the cases `range` of a sweep (hash and total from `sidecar`):
    /// resumes a partial table of the same sweep, refuses one of another, and refuses
    /// before any case runs when another sam is writing the same table (the partial
    /// file is held under a lock while the sweep runs, [`claim`]).
    pub fn open(out: &Path, header_line: Vec<u8>, sidecar: &Sidecar) -> Result<Output, SweepError> {
        let side = sidecar_path(out);
        let partial = partial_path(out);
        let refuse = |reason: String| SweepError::Resume {
            file: out.display().to_string(),
            reason,
        };
        let had_side = side.exists();
        let old = if had_side {
            Some(read_sidecar(&side)?)
        } else {
            None
        };
        // Only the files that are there are named for deletion.
        let there: Vec<String> = [out, partial.as_path(), side.as_path()]
            .iter()
            .filter(|p| p.exists())
            .map(|p| p.display().to_string())
            .collect();
        // Taken first: a table another sam is writing is refused as that, before its
        // record is compared (a second sweep of another file was told to delete the
        // running one's files).
        let (mut file, found) = claim(&partial, false).map_err(|e| another_writer(e, out))?;
        // Leaves nothing behind when refusing: a partial file created just now is removed.
        let abandon = |e: SweepError| {
            if found == Found::Fresh {
                let _ = std::fs::remove_file(&partial);
            }
            e
        };
        if let Some(old) = &old {
            if old.hash != sidecar.hash {
                let delete = format!("To start over, delete {}", there.join(" and "));
                return Err(abandon(refuse(format!(
                    "{}. {delete}; or write to another -o",
                    unmatched(old, sidecar, &side)
                ))));
            }
            if old.shard != sidecar.shard || old.total_cases != sidecar.total_cases {
                return Err(abandon(refuse(format!(
                    "holds shard {} of this sweep, not {}; write each shard to its own -o",
                    old.shard, sidecar.shard
                ))));
            }
        }
        // A partial file nobody holds: the cases a stopped or killed run finished.
        let mut stale = Vec::new();
        if found == Found::Stale {
            file.read_to_end(&mut stale)
                .map_err(|io| read_err(&partial, io))?;
        }
        let resumed = !stale.is_empty();
        if !had_side && (out.exists() || resumed) {
            return Err(abandon(refuse(format!(
                "exists but {} does not, so sam cannot tell which sweep wrote it; remove it or \
                 choose another -o",
                side.display()
            ))));
        }
        let mut o = Output {
            out: out.to_path_buf(),
            header_line,
            done: BTreeMap::new(),
            file,
            len: 0,
            fresh: found == Found::Fresh,
            wrote_side: false,
            from: if resumed || !out.exists() {
                partial.clone()
            } else {
                out.to_path_buf()
            },
        };
        if resumed {
            let (header, rows, whole) = split_lines(&stale, &partial)?;
            if header != o.header_line {
                return Err(refuse(format!(
                    "{}: its header differs from this sweep's columns; delete it to start over",
                    partial.display()
                )));
            }
            for (i, line) in rows {
                o.done.entry(i).or_insert(line);
            }
            if let Some(why) = old.as_ref().and_then(|old| other_tables(old, sidecar, &o)) {
                return Err(refuse(why));
            }
            // Drop a torn last line; the rows that follow go after the whole ones.
            o.len = whole as u64;
            o.file
                .set_len(o.len)
                .and_then(|()| o.file.seek(SeekFrom::Start(o.len)))
                .map_err(|io| write_err(&partial, io))?;
            return Ok(o);
        }
        if out.exists() {
            let bytes = std::fs::read(out).map_err(|io| abandon(read_err(out, io)))?;
            let (header, rows, _) = split_lines(&bytes, out).map_err(abandon)?;
            if header != o.header_line {
                return Err(abandon(refuse(
                    "its header differs from this sweep's columns".into(),
                )));
            }
            o.done.extend(rows);
            if let Some(why) = old.as_ref().and_then(|old| other_tables(old, sidecar, &o)) {
                return Err(abandon(refuse(why)));
            }
        } else {
            write_sidecar(&side, sidecar).map_err(abandon)?;
            o.wrote_side = !had_side;
        }
        // A new partial table: the header and the cases of a complete OUT.csv (if any),
        // so that what a stop keeps is a resumable table of everything done.
        let mut start = o.header_line.clone();
        o.done.values().for_each(|l| start.extend_from_slice(l));
        let written = o
            .file
            .set_len(0)
            .and_then(|()| o.file.seek(SeekFrom::Start(0)))
            .and_then(|_| o.file.write_all(&start));
        if let Err(io) = written {
            // Neither the partial table nor a record written for it is left behind.
            o.discard();
            return Err(write_err(&partial, io));
        }
        o.len = start.len() as u64;
        Ok(o)
    }

    /// Gives up the table before any case ran (a later check failed): removes the partial
    /// file and the record if this [`Output::open`] created them, so that nothing is left
    /// behind; a resumed partial table, a complete `OUT.csv` and a record that was there
    /// before are kept.
    pub fn discard(self) {
        if self.fresh {
            let _ = std::fs::remove_file(partial_path(&self.out));
        }
        if self.wrote_side {
            let _ = std::fs::remove_file(sidecar_path(&self.out));
        }
    }

    /// Whether case `index` is already in the table.
    pub fn is_done(&self, index: usize) -> bool {
        self.done.contains_key(&index)
    }

    /// The file the finished cases were read from: `OUT.csv.partial` (also when there
    /// were none), or `OUT.csv` when it was complete.
    pub fn resumed_from(&self) -> &Path {
        &self.from
    }

    /// The sweep stopped before every case was done: the rows appended so far stay in
    /// `OUT.csv.partial` (each written whole), for a rerun to resume.
    pub fn keep_partial(self) -> Result<(), SweepError> {
        self.file
            .sync_data()
            .map_err(|io| write_err(&partial_path(&self.out), io))
    }

    /// Number of cases already in the table.
    pub fn done_count(&self) -> usize {
        self.done.len()
    }

    /// Appends one finished row (`line` ends in `\n`), in one write. A failed write (a
    /// full disk) is cut back to the cases written before, and the error says they are
    /// kept.
    pub fn append(&mut self, index: usize, line: Vec<u8>) -> Result<(), SweepError> {
        if let Err(io) = self.file.write_all(&line) {
            let _ = self.file.set_len(self.len);
            let _ = self.file.seek(SeekFrom::Start(self.len));
            return Err(self.cut(io));
        }
        self.len += line.len() as u64;
        self.done.insert(index, line);
        Ok(())
    }

    /// The error of a failed write, saying which cases the partial table keeps.
    fn cut(&self, io: std::io::Error) -> SweepError {
        let partial = partial_path(&self.out);
        let n = self.done.len() as u64;
        let kept = format!(
            "The {} finished {} kept in {}, for a rerun to resume",
            crate::units::count(n, "case", "cases"),
            crate::units::is_are(n),
            partial.display()
        );
        SweepError::Sam(
            SamError::Write {
                path: partial.clone(),
                io,
            }
            .with_advice(&kept),
        )
    }

    /// Writes the sorted table into `OUT.csv.partial` (still held) and renames it to
    /// `OUT.csv`; returns the table's bytes. If the write fails, the partial file is cut
    /// to its last whole line: still a table of finished cases (sorted), which a rerun
    /// resumes.
    pub fn finish(mut self) -> Result<Vec<u8>, SweepError> {
        let lines = std::mem::take(&mut self.done).into_iter().collect();
        let bytes = assemble(&self.header_line, lines);
        let partial = partial_path(&self.out);
        let written = self
            .file
            .set_len(0)
            .and_then(|()| self.file.seek(SeekFrom::Start(0)))
            .and_then(|_| self.file.write_all(&bytes));
        if let Err(io) = written {
            let reached = self.file.metadata().map_or(0, |m| m.len()) as usize;
            let whole = whole_len(&bytes[..reached.min(bytes.len())]);
            let _ = self.file.set_len(whole as u64);
            return Err(write_err(&partial, io));
        }
        std::fs::rename(&partial, &self.out).map_err(|io| write_err(&self.out, io))?;
        Ok(bytes)
    }
}

/// A claim of `OUT.csv.partial` refused because another sam holds it, said of the table
/// the user named (`OUT.csv: another sam (process N) is writing it; ...`), not of the
/// partial file with "cannot write"; other failures as they are.
fn another_writer(e: SamError, out: &Path) -> SweepError {
    match e {
        SamError::Write { path, io }
            if io.kind() == std::io::ErrorKind::WouldBlock && path == partial_path(out) =>
        {
            SweepError::Resume {
                file: out.display().to_string(),
                reason: io.to_string(),
            }
        }
        other => SweepError::Sam(other),
    }
}

/// Why the finished cases of `o` (run with the `--tables` of the record `old`) are not
/// resumed with the `--tables` of `now`, if they differ (another folder, or none for
/// one): a folder would lack the tables of some cases, those finished before or those
/// still to run. The same folder given as another path (`t`, `./t`) is the same.
fn other_tables(old: &Sidecar, now: &Sidecar, o: &Output) -> Option<String> {
    let same = match (&old.tables, &now.tables) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            a == b
                || matches!(
                    (std::fs::canonicalize(a), std::fs::canonicalize(b)),
                    (Ok(x), Ok(y)) if x == y
                )
        }
        _ => false,
    };
    if same || o.done.is_empty() {
        return None;
    }
    let n = o.done.len() as u64;
    let cases = crate::units::count(n, "case", "cases");
    let with = |t: &Option<String>| match t {
        Some(dir) => format!("with --tables {dir}"),
        None => "without --tables".to_string(),
    };
    let lacking = match (&old.tables, &now.tables) {
        (_, Some(b)) => format!("{b} would lack the tables of the {cases} finished before"),
        (Some(a), None) => format!("{a} would lack the tables of the cases still to run"),
        (None, None) => String::new(),
    };
    let partial = partial_path(&o.out);
    let side = sidecar_path(&o.out);
    let there: Vec<String> = [o.out.as_path(), partial.as_path(), side.as_path()]
        .iter()
        .filter(|p| p.exists() && (**p != partial.as_path() || o.from == partial))
        .map(|p| p.display().to_string())
        .collect();
    Some(format!(
        "its {n} finished {} run {}, and this run is {}: {lacking}. To resume, rerun {}; \
         to start over {}, delete {}",
        if n == 1 { "case was" } else { "cases were" },
        with(&old.tables),
        with(&now.tables),
        with(&old.tables),
        with(&now.tables),
        there.join(" and ")
    ))
}

/// Why the table whose sidecar `old` (at `side`) records another hash than this sweep's
/// (`now`) is not resumed, as precisely as `old` allows: the options alone, the files
/// alone, or both, when it records the files' own hash; when it does not (a sidecar of a
/// sam before 2026-12-22, or one that never held it), that either may have changed.
fn unmatched(old: &Sidecar, now: &Sidecar, side: &Path) -> String {
    let files = if old.sweep == now.sweep {
        format!(
            "{} or its system file changed since it was started",
            old.sweep
        )
    } else {
        format!(
            "it was started by {}, and {} or its system file differs from it",
            old.sweep, now.sweep
        )
    };
    let options = match (&old.options, &now.options) {
        (Some(then), Some(now)) => Some((then, now, then != now)),
        _ => None,
    };
    match (&old.files, &now.files, options) {
        (Some(a), Some(b), Some((then, now, true))) if a == b => format!(
            "was started with other integrator options (--rtol, --atol, --method): {then} \
             then, {now} now (the files are unchanged). Rerun with the options it was started \
             with to resume"
        ),
        (Some(a), Some(b), Some((then, now, true))) if a != b => format!(
            "was started by a different sweep: {files}, and its integrator options were \
             other: {then} then, {now} now"
        ),
        (Some(a), Some(b), _) if a != b => format!(
            "was started by a different sweep: {files} (hash of the files {a} then, {b} now)"
        ),
        (None, _, _) => format!(
            "cannot be matched with this sweep: {} records one hash of the files and the \
             integrator options together ({} then, {} now; an older sam wrote it), so either \
             {files}, or it ran under other --rtol, --atol or --method. Rerun with the files \
             and options it was started with to resume",
            side.display(),
            old.hash,
            now.hash
        ),
        _ => format!(
            "was started by a different sweep (hash {} then, {} now)",
            old.hash, now.hash
        ),
    }
}

/// Starts the sidecar of a table.
pub fn sidecar_for(sweep: &str, hash: &str, shard: Shard, total_cases: usize) -> Sidecar {
    Sidecar {
        sweep: sweep.to_string(),
        hash: hash.to_string(),
        shard: shard.to_string(),
        total_cases,
        files: None,
        options: None,
        tables: None,
    }
}

/// Longest line of a sweep table's row, bytes: far above what [`row_line`] writes (the
/// case's numbers and a one-line error), it bounds what [`merge`] reads of a part.
///
/// [`row_line`]: super::table::row_line
const MAX_ROW_BYTES: u64 = 64 * 1024;

/// The bytes of the finished shard table `part` of `cases` cases, refused without being
/// read if it is longer than its header and rows can be ([`MAX_ROW_BYTES`] each): a part
/// with gigabytes of garbage after its rows was read whole.
fn read_part(part: &Path, cases: usize) -> Result<Vec<u8>, SweepError> {
    let most = MAX_ROW_BYTES.saturating_mul(cases as u64 + 1);
    let len = std::fs::metadata(part)
        .map_err(|io| read_err(part, io))?
        .len();
    if len > most {
        return Err(SweepError::Merge {
            file: part.display().to_string(),
            reason: format!(
                "is {} long, more than a table of {} can be ({}): it is damaged; rerun \
                 that shard",
                crate::units::count(len, "byte", "bytes"),
                crate::units::count(cases as u64, "case", "cases"),
                crate::units::count(most, "byte", "bytes"),
            ),
        });
    }
    std::fs::read(part).map_err(|io| read_err(part, io))
}

/// Joins the shard tables `parts` into `out`, byte for byte what one run of the whole
/// sweep writes; returns the number of cases. Every shard 1..N must be given once, each
/// complete, all of the same sweep.
pub fn merge(parts: &[PathBuf], out: &Path) -> Result<usize, SweepError> {
    let bad = |file: &Path, reason: String| SweepError::Merge {
        file: file.display().to_string(),
        reason,
    };
    let mut first: Option<(Sidecar, Vec<u8>)> = None;
    let mut seen: BTreeMap<usize, PathBuf> = BTreeMap::new();
    let mut lines = Vec::new();
    for part in parts {
        if part == out {
            return Err(bad(
                part,
                "is also the output (-o); merge into a new file".into(),
            ));
        }
        let side = sidecar_path(part);
        if !side.exists() {
            return Err(bad(
                part,
                format!(
                    "{} is missing: is this a table of `sam sweep --shard`?",
                    side.display()
                ),
            ));
        }
        if partial_path(part).exists() {
            return Err(bad(
                part,
                "is incomplete (its .partial file exists): rerun that shard to finish it".into(),
            ));
        }
        let s = read_part_sidecar(&side)?;
        let shard = Shard::parse(&s.shard).map_err(|r| bad(&side, format!("shard: {r}")))?;
        let range = shard.range(s.total_cases);
        let bytes = read_part(part, range.len())?;
        let (header, rows, whole) = split_lines(&bytes, part)?;
        if whole < bytes.len() {
            return Err(bad(
                part,
                format!(
                    "has {} after its last whole row: it is damaged; rerun that shard",
                    crate::units::count((bytes.len() - whole) as u64, "byte", "bytes")
                ),
            ));
        }
        match &first {
            None => first = Some((s.clone(), header.clone())),
            Some((s0, h0)) => {
                if s.hash != s0.hash || s.total_cases != s0.total_cases {
                    return Err(bad(
                        part,
                        format!(
                            "is from another sweep than {} (hash differs)",
                            parts[0].display()
                        ),
                    ));
                }
                if Shard::parse(&s0.shard).map(|x| x.n) != Ok(shard.n) {
                    return Err(bad(
                        part,
                        format!(
                            "is shard {} but {} is shard {}",
                            s.shard,
                            parts[0].display(),
                            s0.shard
                        ),
                    ));
                }
                if &header != h0 {
                    return Err(bad(part, "has other columns than the first part".into()));
                }
            }
        }
        if let Some(other) = seen.insert(shard.k, part.clone()) {
            return Err(bad(
                part,
                format!("is shard {} again (so is {})", s.shard, other.display()),
            ));
        }
        if rows.len() != range.len() || rows.iter().any(|(i, _)| !range.contains(i)) {
            return Err(bad(
                part,
                format!(
                    "should hold cases {}..{} of shard {}",
                    range.start, range.end, s.shard
                ),
            ));
        }
        lines.extend(rows);
    }
    let Some((s0, header)) = first else {
        return Err(bad(out, "no parts to merge".into()));
    };
    let n = Shard::parse(&s0.shard).map(|x| x.n).unwrap_or(0);
    if let Some(k) = (1..=n).find(|k| !seen.contains_key(k)) {
        return Err(bad(out, format!("shard {k}/{n} is missing from the parts")));
    }
    let total = lines.len();
    let bytes = assemble(&header, lines);
    let side = sidecar_path(out);
    write_sidecar(
        &side,
        &Sidecar {
            shard: Shard::ALL.to_string(),
            ..s0.clone()
        },
    )?;
    crate::output::write_atomic(out, &bytes)?;
    Ok(total)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &[u8] = b"case,x\n";

    fn row(i: usize) -> Vec<u8> {
        format!("{i},{}\n", i * 10).into_bytes()
    }

    /// Opens the store of `out`, appends cases `cases` and stops as an interrupted sweep
    /// does (the partial table kept).
    fn run_and_interrupt(out: &Path, sidecar: &Sidecar, cases: std::ops::Range<usize>) {
        let mut o = Output::open(out, HEADER.to_vec(), sidecar).expect("open");
        for i in cases {
            assert!(!o.is_done(i), "case {i} done twice");
            o.append(i, row(i)).expect("append");
        }
        o.keep_partial().expect("keep");
    }

    #[test]
    fn regress_a_resumed_sweep_interrupted_again_keeps_every_case_and_its_header() {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("out.csv");
        let sidecar = sidecar_for("sweep.toml", "sha256:0", Shard::ALL, 9);
        run_and_interrupt(&out, &sidecar, 0..3);
        // A torn last line, as a crash of the machine leaves it.
        let partial = partial_path(&out);
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&partial)
            .expect("partial");
        f.write_all(b"3,3").expect("torn line");
        drop(f);
        run_and_interrupt(&out, &sidecar, 3..6);
        run_and_interrupt(&out, &sidecar, 6..8);
        let text = std::fs::read(&partial).expect("partial kept");
        let mut expected = HEADER.to_vec();
        (0..8).for_each(|i| expected.extend(row(i)));
        assert_eq!(
            String::from_utf8_lossy(&text),
            String::from_utf8_lossy(&expected)
        );
        let mut o = Output::open(&out, HEADER.to_vec(), &sidecar).expect("resume");
        assert_eq!(o.done_count(), 8);
        o.append(8, row(8)).expect("append");
        let mut whole = HEADER.to_vec();
        (0..9).for_each(|i| whole.extend(row(i)));
        assert_eq!(o.finish().expect("finish"), whole);
        assert_eq!(std::fs::read(&out).expect("table"), whole);
        assert!(!partial.exists());
    }
}
