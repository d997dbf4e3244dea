//! Output targets checked before any work: a run that cannot write its result, or would
//! destroy something by writing it, is refused before integrating, naming the option and
//! the path.
//!
//! A target file must have a folder that exists and can be written to, and must itself be
//! absent or a regular file: never a directory, a device (`/dev/null`, `/dev/full`) or a
//! pipe, and never one of the run's input files. A target folder (`sam compare -o DIR`,
//! `sam report -o DIR`) is created if needed, so what must exist is its nearest existing
//! ancestor, which must be a folder that can be written to; the files the command writes
//! inside it are checked as target files.
//!
//! Writability is proven, not guessed from permission bits: a probe file, visibly named
//! `sam-write-test-PID-K.delete-me`, is created in the folder and removed at once (never a
//! hidden file: one left by a SIGKILL in between says what it is). (Run as root, a folder without write permission can still
//! be written to, and the check says so truthfully by passing.)
//!
//! ```
//! use sam::target::{check_file, Problem};
//! let dir = tempfile::tempdir().unwrap();
//! let input = dir.path().join("system.toml");
//! std::fs::write(&input, "title = \"x\"").unwrap();
//! assert!(check_file("-o", &dir.path().join("out.csv"), &[&input]).is_ok());
//! let err = check_file("-o", &input, &[&input]).unwrap_err();
//! assert!(matches!(err.problem, Problem::IsInput { .. }));
//! let err = check_file("-o", &dir.path().join("missing/out.csv"), &[]).unwrap_err();
//! assert!(matches!(err.problem, Problem::MissingFolder { .. }));
//! ```

use std::path::{Path, PathBuf};

/// What is wrong with an output target.
#[derive(Debug, thiserror::Error)]
pub enum Problem {
    /// The path names no file (empty, or ending in `..`).
    #[error("names no file")]
    NoFileName,
    /// The path is `-`, which many tools read as standard output.
    #[error(
        "sam writes its outputs to files, not to standard output; name a file (for a file \
         called `-`, write ./-)"
    )]
    Dash,
    /// The folder the file would go into does not exist.
    #[error("the folder {} does not exist", folder.display())]
    MissingFolder {
        /// The folder.
        folder: PathBuf,
    },
    /// What should be a folder (the target's folder or one above it) is something else.
    #[error("{} is not a folder", path.display())]
    NotAFolder {
        /// The path that is not a folder.
        path: PathBuf,
    },
    /// The folder cannot be written to.
    #[error(
        "the folder {} cannot be written to: {}",
        folder.display(),
        crate::error::plain_io(io)
    )]
    FolderNotWritable {
        /// The folder.
        folder: PathBuf,
        /// The operating system's reason.
        io: std::io::Error,
    },
    /// The folder exists but refuses to create a file in it as if it were missing: it is
    /// not on a file system of files (a virtual one such as /proc or /sys).
    #[error(
        "the folder {} takes no new files: it is not on a file system that holds files (a \
         virtual one such as /proc or /sys); write into a folder on a disk",
        folder.display()
    )]
    FolderTakesNoFiles {
        /// The folder.
        folder: PathBuf,
    },
    /// A target file is a directory.
    #[error("is a directory; name a file")]
    IsDirectory,
    /// A target file exists and is not a regular file.
    #[error("is not a regular file (a device or a pipe); sam writes to regular files only")]
    NotRegularFile,
    /// A target is one of the run's inputs.
    #[error("is the input file {}; writing there would destroy it", input.display())]
    IsInput {
        /// The input it names.
        input: PathBuf,
    },
    /// The target's name ends in a suffix sam gives its own files: `.partial` (a table
    /// being written, perhaps by a running sam) or `.sweep` (a sweep's record).
    #[error(
        "ends in `{suffix}`, the suffix sam gives {what}; writing there could replace \
         another run's file: choose a name without it"
    )]
    SamSuffix {
        /// `.partial` or `.sweep`.
        suffix: &'static str,
        /// What sam's files of that suffix are.
        what: &'static str,
    },
    /// The target's `NAME.partial` (written first, then renamed) is too long a name for
    /// the file system.
    #[error(
        "the name is too long: sam writes it first as `NAME.partial`, a name of {bytes} \
         bytes, and file systems allow {MAX_NAME_BYTES}; choose a shorter name"
    )]
    NameTooLong {
        /// Bytes of the `.partial` file's name.
        bytes: usize,
    },
    /// Another output of the same command names the same file.
    #[error("is also the path given to {other}; each output needs its own file")]
    SameAsOther {
        /// The other option.
        other: String,
    },
}

/// An output target that must not be written, with the option that named it.
#[derive(Debug, thiserror::Error)]
#[error("{option} {}: {problem}", path.display())]
pub struct TargetError {
    /// The command-line option (or argument) that named the target, e.g. `-o`, `--plot`.
    pub option: String,
    /// The path at fault: the target, or a file the command would write in a target folder.
    pub path: PathBuf,
    /// What is wrong.
    pub problem: Problem,
}

/// The folder `path` would be written into (`.` for a bare file name).
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The probe's name: visible and self-explaining, so that one left behind by a killed sam
/// (SIGKILL in the instant between creating and removing it) says what it is.
fn probe_name(attempt: u32) -> String {
    format!("sam-write-test-{}-{attempt}.delete-me", std::process::id())
}

/// Creates and removes a file in `folder`: the one sure test that it can be written to.
/// A file of the probe's name that already exists (left by an earlier, killed sam of the
/// same process id) is not touched; the next name is tried.
fn probe(folder: &Path) -> Result<(), Problem> {
    let not_writable = |io| Problem::FolderNotWritable {
        folder: folder.to_path_buf(),
        io,
    };
    let mut attempt = 0;
    loop {
        let path = folder.join(probe_name(attempt));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(file) => {
                drop(file);
                return std::fs::remove_file(&path).map_err(not_writable);
            }
            Err(io) if io.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
            }
            // The folder was just seen to exist: "no such file" from creating a file in it
            // is a virtual file system's way of saying it takes none.
            Err(io) if io.kind() == std::io::ErrorKind::NotFound => {
                return Err(Problem::FolderTakesNoFiles {
                    folder: folder.to_path_buf(),
                })
            }
            Err(io) => return Err(not_writable(io)),
        }
    }
}

/// Checks that `folder` exists, is a folder and can be written to.
fn writable_folder(folder: &Path) -> Result<(), Problem> {
    match std::fs::metadata(folder) {
        Ok(m) if m.is_dir() => probe(folder),
        Ok(_) => Err(Problem::NotAFolder {
            path: folder.to_path_buf(),
        }),
        Err(_) => {
            // A path under a regular file (`notes.txt/out.csv`) is "not a folder", not missing.
            match folder.ancestors().skip(1).find(|a| a.exists()) {
                Some(a) if !a.as_os_str().is_empty() && !a.is_dir() => Err(Problem::NotAFolder {
                    path: a.to_path_buf(),
                }),
                _ => Err(Problem::MissingFolder {
                    folder: folder.to_path_buf(),
                }),
            }
        }
    }
}

/// Whether `a` and `b` are the same file on disk (both must exist).
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(a), std::fs::metadata(b)) {
            (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        match (a.canonicalize(), b.canonicalize()) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        }
    }
}

/// The checks of a file in a folder already known to be writable (or to be created).
/// Whether `a` and `b` name the same file, whether or not it exists yet: the same
/// existing file (also through links), or the same name in the same folder.
fn same_target(a: &Path, b: &Path) -> bool {
    if same_file(a, b) {
        return true;
    }
    let resolved = |p: &Path| {
        let folder = folder_of(p).canonicalize().ok()?;
        Some(folder.join(p.file_name()?))
    };
    match (resolved(a), resolved(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// Refuses two outputs of one command that name the same file (`-o f.svg --plot f.svg`:
/// the plot would replace the table). `outputs` are (option, path) pairs; call it after
/// [`check_file`] has checked each.
pub fn check_distinct(outputs: &[(&str, &Path)]) -> Result<(), TargetError> {
    for (k, (option, path)) in outputs.iter().enumerate() {
        if let Some((other, _)) = outputs[..k].iter().find(|(_, p)| same_target(p, path)) {
            return Err(TargetError {
                option: option.to_string(),
                path: path.to_path_buf(),
                problem: Problem::SameAsOther {
                    other: other.to_string(),
                },
            });
        }
    }
    Ok(())
}

fn file_itself(path: &Path, inputs: &[&Path]) -> Result<(), Problem> {
    let Ok(meta) = std::fs::metadata(path) else {
        return Ok(()); // absent: it will be created
    };
    if meta.is_dir() {
        return Err(Problem::IsDirectory);
    }
    if !meta.is_file() {
        return Err(Problem::NotRegularFile);
    }
    match inputs.iter().find(|input| same_file(path, input)) {
        Some(input) => Err(Problem::IsInput {
            input: input.to_path_buf(),
        }),
        None => Ok(()),
    }
}

/// The checks of `path`'s `NAME.partial`, which sam writes first and renames onto `path`:
/// it may be absent, a symbolic link (removed, never followed) or a regular file that is
/// none of `inputs` (a stale one is replaced); never a folder or a device.
fn partial_itself(path: &Path, inputs: &[&Path]) -> Result<(), (PathBuf, Problem)> {
    let partial = crate::output::partial_path(path);
    let problem = match std::fs::symlink_metadata(&partial) {
        Err(_) => return Ok(()),
        Ok(m) if m.file_type().is_symlink() => return Ok(()),
        Ok(m) if m.is_dir() => Problem::IsDirectory,
        Ok(m) if !m.is_file() => Problem::NotRegularFile,
        Ok(_) => match inputs.iter().find(|input| same_file(&partial, input)) {
            Some(input) => Problem::IsInput {
                input: input.to_path_buf(),
            },
            None => return Ok(()),
        },
    };
    Err((partial, problem))
}

/// Longest file name of the file systems sam writes to (Linux's NAME_MAX), bytes.
pub const MAX_NAME_BYTES: usize = 255;

/// The checks of a target's file name: not one of sam's own suffixes ([`Problem::SamSuffix`]),
/// and short enough that its `NAME.partial` can be created ([`Problem::NameTooLong`]).
fn own_name(name: &std::ffi::OsStr) -> Result<(), Problem> {
    let text = name.to_string_lossy();
    for (suffix, what) in [
        (".partial", "a table or figure while it is written"),
        (".sweep", "a sweep's record beside its table"),
    ] {
        if text.ends_with(suffix) {
            return Err(Problem::SamSuffix { suffix, what });
        }
    }
    let bytes = name.len() + ".partial".len();
    if bytes > MAX_NAME_BYTES {
        return Err(Problem::NameTooLong { bytes });
    }
    Ok(())
}

/// Checks, before any work, that the file `path` (named by `option`) can be written and may
/// be replaced: its folder exists and can be written to, and it is absent or a regular file
/// that is none of `inputs` (and so is its `NAME.partial`, [`partial_itself`]).
pub fn check_file(option: &str, path: &Path, inputs: &[&Path]) -> Result<(), TargetError> {
    let error = |problem| TargetError {
        option: option.to_string(),
        path: path.to_path_buf(),
        problem,
    };
    if path.as_os_str() == "-" {
        return Err(error(Problem::Dash));
    }
    let Some(name) = path.file_name() else {
        return Err(error(Problem::NoFileName));
    };
    own_name(name).map_err(error)?;
    writable_folder(folder_of(path)).map_err(error)?;
    file_itself(path, inputs).map_err(error)?;
    partial_itself(path, inputs).map_err(|(partial, problem)| TargetError {
        option: option.to_string(),
        path: partial,
        problem,
    })
}

/// Checks, before any work, the folder `dir` (named by `option`) that a command creates if
/// needed and fills with `files`: `dir` is a writable folder, or absent below a writable
/// folder; each of `files` inside it is absent or a regular file that is none of `inputs`.
pub fn check_folder(
    option: &str,
    dir: &Path,
    files: &[&str],
    inputs: &[&Path],
) -> Result<(), TargetError> {
    let error = |path: &Path, problem| TargetError {
        option: option.to_string(),
        path: path.to_path_buf(),
        problem,
    };
    if dir.as_os_str() == "-" {
        return Err(error(dir, Problem::Dash));
    }
    if dir.is_dir() {
        writable_folder(dir).map_err(|p| error(dir, p))?;
    } else if dir.exists() {
        return Err(error(
            dir,
            Problem::NotAFolder {
                path: dir.to_path_buf(),
            },
        ));
    } else {
        // Created when written: the nearest existing ancestor must be a writable folder.
        let existing = dir
            .ancestors()
            .skip(1)
            .find(|a| a.as_os_str().is_empty() || a.exists())
            .map(|a| {
                if a.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    a
                }
            })
            .unwrap_or(Path::new("."));
        writable_folder(existing).map_err(|p| error(dir, p))?;
        return Ok(());
    }
    for name in files {
        let path = dir.join(name);
        own_name(std::ffi::OsStr::new(name)).map_err(|p| error(&path, p))?;
        file_itself(&path, inputs).map_err(|p| error(&path, p))?;
        partial_itself(&path, inputs).map_err(|(partial, p)| error(&partial, p))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{probe, probe_name};

    #[test]
    fn regress_probe_leaves_nothing_and_spares_a_leftover_of_its_name() {
        let dir = tempfile::tempdir().expect("tempdir");
        let leftover = dir.path().join(probe_name(0));
        std::fs::write(&leftover, "left by a killed sam").expect("write");
        probe(dir.path()).expect("writable");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("dir")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, [leftover.file_name().expect("name").to_owned()]);
        assert_eq!(
            std::fs::read_to_string(&leftover).expect("read"),
            "left by a killed sam"
        );
    }
}
