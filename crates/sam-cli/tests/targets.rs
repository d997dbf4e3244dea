//! Output targets checked before any work, on every command that writes: a missing folder,
//! a path under a regular file, a read-only folder, a device, a directory and the input
//! file itself are each refused, naming the option and the path, with nothing written.

mod common;
use common::{copy_example, sam, sam_fails, text};
use std::path::Path;

/// A folder with the paper's example (`sys.toml`), a sweep over it (`sweep.toml`), a
/// table to plot (`t.csv`), a regular file (`note.txt`) and a folder (`d`).
fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    copy_example("nutation_damper.toml", p, "sys.toml");
    std::fs::write(
        p.join("sweep.toml"),
        "system = \"sys.toml\"\nt_end = 2.0\n[vary]\nmu = [50.0, 100.0]\n",
    )
    .unwrap();
    std::fs::write(p.join("note.txt"), "a note\n").unwrap();
    std::fs::create_dir(p.join("d")).unwrap();
    let out = sam(&["run", "sys.toml", "-q", "--t-end", "2", "-o", "t.csv"], p);
    assert!(out.status.success(), "{}", text(&out.stderr));
    dir
}

/// Every file below `dir` with its contents, to prove that a refused command wrote nothing.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let path = e.unwrap().path();
            if path.is_dir() {
                stack.push(path.clone());
            }
            let bytes = if path.is_file() {
                std::fs::read(&path).unwrap()
            } else {
                vec![]
            };
            files.push((path.display().to_string(), bytes));
        }
    }
    files.sort();
    files
}

/// Runs each command in `dir`, expecting exit 1, `expected` in the message, no summary
/// (refused before integrating) and nothing changed in `dir`.
fn refused_everywhere(dir: &Path, cases: &[(Vec<&str>, String)]) {
    for (args, expected) in cases {
        let before = snapshot(dir);
        let out = sam_fails(args, dir);
        let err = text(&out.stderr);
        assert!(err.contains(expected.as_str()), "{args:?}: {err}");
        let stdout = text(&out.stdout);
        assert!(
            !stdout.contains("max |"),
            "{args:?} integrated first: {stdout}"
        );
        assert_eq!(snapshot(dir), before, "{args:?} changed the folder");
    }
}

/// The six commands that write, each aimed (by -o or --plot) at `file_target` (a file)
/// or `dir_target` (an output folder).
fn commands<'a>(file_target: &'a str, dir_target: &'a str) -> Vec<Vec<&'a str>> {
    vec![
        vec!["run", "sys.toml", "-q", "-o", file_target],
        vec![
            "run",
            "sys.toml",
            "-q",
            "-o",
            "ok.csv",
            "--plot",
            file_target,
        ],
        vec!["compare", "sys.toml", "-q", "-o", dir_target],
        vec!["report", "sys.toml", "-q", "-o", dir_target],
        vec!["plot", "t.csv", "-o", file_target],
        vec!["sweep", "sweep.toml", "-q", "-o", file_target],
        vec!["sweep", "sweep.toml", "-q", "--tables", dir_target],
        vec![
            "stability",
            "sys.toml",
            "--vary",
            "mu=50..100:3",
            "-o",
            file_target,
        ],
    ]
}

/// The option a command line names its target with.
fn option_of<'a>(args: &[&'a str], target: &str) -> &'a str {
    let k = args.iter().position(|a| *a == target).unwrap();
    args[k - 1]
}

fn expect_all(dir: &Path, file_target: &str, dir_target: &str, reason: impl Fn(&str) -> String) {
    let cases: Vec<(Vec<&str>, String)> = commands(file_target, dir_target)
        .into_iter()
        .map(|args| {
            let target = args
                .iter()
                .copied()
                .find(|a| *a == file_target || *a == dir_target)
                .unwrap();
            let expected = format!("{} {target}: {}", option_of(&args, target), reason(target));
            (args, expected)
        })
        .collect();
    refused_everywhere(dir, &cases);
}

/// The commands of [`commands`] that name `target` as a file.
fn file_cases<'a>(target: &'a str, reason: &str) -> Vec<(Vec<&'a str>, String)> {
    commands(target, "unused")
        .into_iter()
        .filter(|a| a.contains(&target))
        .map(|a| {
            let o = option_of(&a, target);
            (a, format!("{o} {target}: {reason}"))
        })
        .collect()
}

/// The five commands that take a file target, each refused for `target` with `reason`.
fn refused_as_file_target(dir: &Path, target: &str, reason: &str) {
    let cases = file_cases(target, reason);
    assert_eq!(cases.len(), 5);
    refused_everywhere(dir, &cases);
}

#[test]
fn err_a_missing_folder_is_refused_before_work() {
    // (A folder target of compare or report is created, missing parents too.)
    let dir = setup();
    refused_as_file_target(
        dir.path(),
        "missing/out.png",
        "the folder missing does not exist",
    );
}

#[test]
fn err_a_path_under_a_regular_file_is_refused_before_work() {
    // Whoever runs the tests (root too) cannot write below a regular file.
    let dir = setup();
    expect_all(dir.path(), "note.txt/out.png", "note.txt/sub", |_| {
        "note.txt is not a folder".to_string()
    });
    assert_eq!(
        std::fs::read_to_string(dir.path().join("note.txt")).unwrap(),
        "a note\n"
    );
}

#[test]
fn err_a_device_is_refused_and_stays_a_device() {
    let dir = setup();
    for device in ["/dev/null", "/dev/full"] {
        // (A plot is refused for its missing extension first.)
        let cases: Vec<(Vec<&str>, String)> = commands(device, device)
            .into_iter()
            .filter(|a| a[0] != "plot" && !a.contains(&"--plot"))
            .map(|a| {
                let o = option_of(&a, device);
                let reason = if matches!(a[0], "compare" | "report") || a.contains(&"--tables") {
                    format!("{device} is not a folder")
                } else {
                    "is not a regular file (a device or a pipe)".to_string()
                };
                (a, format!("{o} {device}: {reason}"))
            })
            .collect();
        refused_everywhere(dir.path(), &cases);
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            let kind = std::fs::metadata(device).unwrap().file_type();
            assert!(kind.is_char_device(), "{device} is no longer a device");
        }
    }
}

#[test]
fn err_a_directory_is_refused_as_a_file_target() {
    let dir = setup();
    std::fs::create_dir(dir.path().join("out.png")).unwrap();
    refused_as_file_target(dir.path(), "out.png", "is a directory; name a file");
}

#[test]
fn err_the_input_file_is_never_overwritten() {
    let dir = setup();
    let original = std::fs::read(dir.path().join("sys.toml")).unwrap();
    let mut cases: Vec<(Vec<&str>, String)> = vec![
        (
            vec!["run", "sys.toml", "-q", "-o", "sys.toml"],
            "-o sys.toml: is the input file sys.toml".into(),
        ),
        (
            // The same file by another spelling.
            vec!["run", "sys.toml", "-q", "-o", "d/../sys.toml"],
            "-o d/../sys.toml: is the input file sys.toml".into(),
        ),
        (
            vec![
                "run", "sys.toml", "-q", "-o", "ok.csv", "--plot", "sys.toml",
            ],
            "--plot sys.toml: a plot file must end in .png or .svg".into(),
        ),
        (
            vec!["plot", "t.csv", "-o", "t.csv"],
            "-o t.csv: a plot file must end in .png or .svg".into(),
        ),
        (
            vec!["run", "sys.toml", "-q", "-o", "ok.csv", "--plot", "./f.csv"],
            "--plot ./f.csv: a plot file must end in .png or .svg".into(),
        ),
        (
            vec!["sweep", "sweep.toml", "-q", "-o", "sweep.toml"],
            "-o sweep.toml: is the input file sweep.toml".into(),
        ),
        (
            vec!["sweep", "sweep.toml", "-q", "-o", "sys.toml"],
            "-o sys.toml: is the input file".into(),
        ),
        (
            vec![
                "stability",
                "sys.toml",
                "--vary",
                "mu=50..100:3",
                "-o",
                "sys.toml",
            ],
            "-o sys.toml: is the input file sys.toml".into(),
        ),
    ];
    // A folder target holding a link to the input under a name the command writes.
    std::fs::create_dir(dir.path().join("linked")).unwrap();
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink("../sys.toml", dir.path().join("linked/exact.csv")).unwrap();
        for cmd in ["compare", "report"] {
            cases.push((
                vec![cmd, "sys.toml", "-q", "-o", "linked"],
                "-o linked/exact.csv: is the input file sys.toml".into(),
            ));
        }
    }
    refused_everywhere(dir.path(), &cases);
    assert_eq!(
        std::fs::read(dir.path().join("sys.toml")).unwrap(),
        original
    );
}

#[test]
fn val_a_read_only_folder_is_refused_exactly_when_it_cannot_be_written() {
    let dir = setup();
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    }
    // Root ignores permission bits: what sam must say depends on what the system allows,
    // which this process (the same user as sam) finds out by trying.
    let writable = std::fs::write(ro.join("probe"), "x").is_ok();
    let _ = std::fs::remove_file(ro.join("probe"));
    let out = sam(
        &["run", "sys.toml", "-q", "--t-end", "2", "-o", "ro/t.csv"],
        dir.path(),
    );
    let err = text(&out.stderr);
    if writable {
        assert!(out.status.success(), "a writable folder refused: {err}");
        assert!(ro.join("t.csv").is_file());
    } else {
        assert_eq!(out.status.code(), Some(1));
        assert!(
            err.contains("-o ro/t.csv: the folder ro cannot be written to: permission denied"),
            "{err}"
        );
        assert!(!err.contains("os error"), "{err}");
        assert_eq!(std::fs::read_dir(&ro).unwrap().count(), 0);
    }
}

#[test]
fn err_a_folder_even_root_cannot_write_is_refused_in_plain_words() {
    // sysfs refuses new files to root too: the system's reason in words, no error number.
    if !Path::new("/sys/kernel").is_dir() {
        return; // no sysfs here
    }
    let dir = setup();
    let out = sam(&["run", "sys.toml", "-q", "-o", "/sys/t.csv"], dir.path());
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("-o /sys/t.csv: the folder /sys cannot be written to: permission denied"),
        "{err}"
    );
    assert!(
        !err.contains("os error") && !err.contains("Permission"),
        "{err}"
    );
}

#[test]
fn val_good_targets_are_written_and_output_folders_created() {
    let dir = setup();
    let p = dir.path();
    for args in [
        vec![
            "run", "sys.toml", "-q", "--t-end", "2", "-o", "d/a.csv", "--plot", "d/a.svg",
        ],
        vec![
            "compare",
            "sys.toml",
            "-q",
            "--t-end",
            "2",
            "-o",
            "new/deeper",
        ],
        vec!["report", "sys.toml", "-q", "--t-end", "2", "-o", "d/rep"],
        vec!["plot", "t.csv", "-o", "d/t.svg"],
    ] {
        let out = sam(&args, p);
        assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    }
    for f in [
        "d/a.csv",
        "d/a.svg",
        "new/deeper/exact.csv",
        "d/rep/report.html",
        "d/t.svg",
    ] {
        assert!(p.join(f).is_file(), "{f} missing");
    }
    // No probe file (`sam-write-test-PID-K.delete-me`) nor anything hidden is left behind.
    let left: Vec<String> = snapshot(p)
        .into_iter()
        .map(|(name, _)| name)
        .filter(|name| {
            name.contains("sam-write-test")
                || Path::new(name)
                    .file_name()
                    .is_some_and(|f| f.to_string_lossy().starts_with('.'))
        })
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn err_two_outputs_naming_one_file_are_refused_before_work() {
    let dir = setup();
    let p = dir.path();
    let same = "is also the path given to -o; each output needs its own file";
    let cases: Vec<(Vec<&str>, String)> = vec![
        (
            vec!["run", "sys.toml", "-q", "-o", "f.svg", "--plot", "f.svg"],
            format!("--plot f.svg: {same}"),
        ),
        (
            vec![
                "run",
                "sys.toml",
                "-q",
                "-o",
                "d/f.png",
                "--plot",
                "d/../d/f.png",
            ],
            format!("--plot d/../d/f.png: {same}"),
        ),
        (
            vec!["sweep", "sweep.toml", "-o", "s.svg", "--plot", "./s.svg"],
            format!("--plot ./s.svg: {same}"),
        ),
        (
            vec![
                "stability",
                "sys.toml",
                "--vary",
                "mu=10..100:3",
                "-o",
                "c.png",
            ]
            .into_iter()
            .chain(["--plot", "c.png"])
            .collect(),
            format!("--plot c.png: {same}"),
        ),
    ];
    refused_everywhere(p, &cases);
}

#[test]
fn err_dash_is_refused_not_written_as_a_file_named_dash() {
    // `-o -` wrote a file named `-`, where many tools write to standard output.
    let dir = setup();
    let reason = "sam writes its outputs to files, not to standard output; name a file (for \
                  a file called `-`, write ./-)";
    let cases: Vec<(Vec<&str>, String)> = commands("-", "-")
        .into_iter()
        .filter(|args| args[0] != "plot" && !args.contains(&"--plot"))
        .map(|args| {
            let expected = format!("{} -: {reason}", option_of(&args, "-"));
            (args, expected)
        })
        .collect();
    assert_eq!(cases.len(), 6);
    refused_everywhere(dir.path(), &cases);
}

#[test]
fn err_a_virtual_file_system_is_named_not_called_missing() {
    // `-o /proc/x.csv` said "no such file or folder" of a folder that exists.
    let dir = setup();
    let reason = "the folder /proc takes no new files: it is not on a file system that holds \
                  files (a virtual one such as /proc or /sys); write into a folder on a disk";
    let cases = vec![
        (
            vec!["run", "sys.toml", "-q", "-o", "/proc/x.csv"],
            format!("-o /proc/x.csv: {reason}"),
        ),
        (
            vec!["compare", "sys.toml", "-q", "-o", "/proc/cmp"],
            format!("-o /proc/cmp: {reason}"),
        ),
    ];
    refused_everywhere(dir.path(), &cases);
}

/// A target named with sam's own suffixes: `-o cl.csv.partial` beside a running
/// `-o cl.csv` replaced that run's table (its final rename took the running run's
/// partial), and `-o vs.csv.sweep` a running sweep's record. Both are refused before work
/// on every command, as is a name whose `NAME.partial` the file system cannot hold (it
/// passed, and `--plot` failed after the work).
#[test]
fn err_sam_suffixes_and_names_too_long_for_their_partial_are_refused_before_work() {
    let dir = setup();
    let p = dir.path();
    // (A plot's name must end in .png or .svg, which is checked first.)
    let not_plots = |target, reason| -> Vec<(Vec<&str>, String)> {
        let cases: Vec<_> = file_cases(target, reason)
            .into_iter()
            .filter(|(a, _)| !a.contains(&"--plot") && a[0] != "plot")
            .collect();
        assert_eq!(cases.len(), 3);
        cases
    };
    refused_everywhere(
        p,
        &not_plots(
            "cl.csv.partial",
            "ends in `.partial`, the suffix sam gives a table or figure while it is written",
        ),
    );
    refused_everywhere(
        p,
        &not_plots(
            "vs.csv.sweep",
            "ends in `.sweep`, the suffix sam gives a sweep's record",
        ),
    );
    let long = format!("{}.svg", "p".repeat(249));
    refused_as_file_target(
        p,
        &long,
        "the name is too long: sam writes it first as `NAME.partial`, a name of 261 bytes",
    );
}

/// `sam sweep -o DIR/case_0.csv --tables DIR`: the table and case 0's motion table are one
/// file; the sweep waited on its own lock mid-run and blamed "another sam".
#[test]
fn err_sweep_output_that_is_a_case_table_is_refused_before_work() {
    let dir = setup();
    let p = dir.path();
    let cases = vec![(
        vec![
            "sweep",
            "sweep.toml",
            "-q",
            "-o",
            "d/case_0.csv",
            "--tables",
            "d",
        ],
        "--tables d/case_0.csv: is also the path given to -o".to_string(),
    )];
    refused_everywhere(p, &cases);
}
