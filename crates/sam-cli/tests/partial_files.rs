//! The `.partial` files outputs are written through: one sam at a time (a second writing
//! the same output is refused before work, naming the first; the first's table stays
//! whole), created fresh (a symbolic link of that name is never followed, a stale one is
//! replaced), never an input, and cut back to whole rows when a write fails (a full disk;
//! here the file-size limit RLIMIT_FSIZE makes the writes fail, as ENOSPC does, without
//! mounting anything), with a message naming the rows kept. A finished table stays held
//! while sam draws its plot or page from it (a second writer is refused then too).
//! Real child processes.

mod common;

use common::{copy_example, example, file_len, names_in, sam_command, sam_fails, send, text};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Output};
use std::time::Duration;

/// Starts `sam args` in `dir` and waits until `grows` holds more than 10 kB.
fn start_writing(args: &[&str], dir: &Path, grows: &Path) -> Child {
    let child = sam_command(args, dir).spawn().expect("sam starts");
    common::wait_until(
        &format!("{} never grew", grows.display()),
        Duration::from_secs(60),
        Duration::from_millis(20),
        || file_len(grows) > 10_000,
    );
    child
}

/// Stops `child` with SIGINT and checks it ended with 130.
fn interrupt(child: Child) -> Output {
    send(&child, libc::SIGINT);
    let out = child.wait_with_output().expect("sam ends");
    assert_eq!(out.status.code(), Some(130), "{}", text(&out.stderr));
    out
}

/// Checks that `path` is a table of whole rows on the grid t = k·dt: the header, then
/// rows of numbers, as many cells as the header, t increasing by `dt_s` from 0. Returns
/// the number of rows.
fn whole_rows(path: &Path, dt_s: f64) -> usize {
    let bytes = std::fs::read(path).expect("the table exists");
    assert!(
        !bytes.contains(&0),
        "{}: holds NUL bytes (two writers)",
        path.display()
    );
    let text = String::from_utf8(bytes).expect("text");
    assert!(text.ends_with('\n'), "{}: a torn last row", path.display());
    let mut lines = text.lines();
    let cells = lines.next().expect("header").split(',').count();
    let mut rows = 0;
    for (k, line) in lines.enumerate() {
        let row: Vec<f64> = line
            .split(',')
            .map(|c| c.parse().unwrap_or_else(|_| panic!("row {k}: {c:?}")))
            .collect();
        assert_eq!(row.len(), cells, "{}: row {k} is not whole", path.display());
        assert!(
            (row[0] - k as f64 * dt_s).abs() < 1e-6 * (1.0 + row[0].abs()),
            "{}: row {k} has t = {}",
            path.display(),
            row[0]
        );
        rows += 1;
    }
    rows
}

fn nutation_damper() -> String {
    example("nutation_damper.toml").display().to_string()
}

#[test]
fn err_a_second_run_writing_the_same_output_is_refused_before_work() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = nutation_damper();
    let long = ["run", &file, "-q", "-o", "same.csv", "--t-end", "200000"];
    let first = start_writing(&long, dir.path(), &dir.path().join("same.csv.partial"));
    // The reviewer's case: a short run to the same -o, which used to finish first and
    // rename the long run's file under it.
    let second = sam_fails(
        &["run", &file, "-q", "-o", "same.csv", "--t-end", "2000"],
        dir.path(),
    );
    let err = text(&second.stderr);
    assert!(
        err.contains(&format!(
            "same.csv.partial: cannot write: another sam (process {}) is writing it",
            first.id()
        )),
        "{err}"
    );
    assert!(
        !err.contains("integration") && text(&second.stdout).trim().len() < 100,
        "refused before work: {err}"
    );
    assert!(!dir.path().join("same.csv").exists(), "nothing finished");
    interrupt(first);
    assert_eq!(names_in(dir.path()), ["same.csv.partial"]);
    assert!(whole_rows(&dir.path().join("same.csv.partial"), 1.0) > 100);
}

#[test]
fn err_a_second_compare_into_the_same_folder_is_refused_and_the_first_finishes_whole() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = nutation_damper();
    let long = ["compare", &file, "-q", "-o", "c", "--t-end", "30000"];
    let first = start_writing(&long, dir.path(), &dir.path().join("c/exact.csv.partial"));
    for command in ["compare", "report"] {
        let second = sam_fails(&[command, &file, "-q", "-o", "c"], dir.path());
        let err = text(&second.stderr);
        assert!(
            err.contains("c/linear.csv.partial: cannot write: another sam (process")
                && err.contains(&first.id().to_string()),
            "{command}: {err}"
        );
    }
    let out = first.wait_with_output().expect("the first compare ends");
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(names_in(&dir.path().join("c")), ["exact.csv", "linear.csv"]);
    for table in ["linear.csv", "exact.csv"] {
        assert_eq!(whole_rows(&dir.path().join("c").join(table), 1.0), 30_001);
    }
}

/// Starts `sam args` in `dir`, waits until `finished` (a table renamed into place)
/// exists, and freezes sam there with SIGSTOP, before `drawn` (its plot or page) exists:
/// caught between finishing the table and drawing from it. Returns the frozen child.
fn freeze_between(args: &[&str], dir: &Path, finished: &Path, drawn: &Path) -> Child {
    let child = sam_command(args, dir).spawn().expect("sam starts");
    common::wait_until(
        &format!("{} never appeared", finished.display()),
        Duration::from_secs(100),
        Duration::from_millis(1),
        || finished.exists(),
    );
    send(&child, libc::SIGSTOP);
    let stat = format!("/proc/{}/stat", child.id());
    common::wait_until(
        "sam never stopped",
        Duration::from_secs(10),
        Duration::from_millis(1),
        || {
            std::fs::read_to_string(&stat).is_ok_and(|s| {
                s.rsplit(')')
                    .next()
                    .is_some_and(|r| r.trim_start().starts_with('T'))
            })
        },
    );
    assert!(
        !drawn.exists(),
        "{} was drawn before sam could be frozen: give it a longer table",
        drawn.display()
    );
    child
}

/// Lets the frozen `child` go on and checks it ends with 0.
fn thaw(child: Child) {
    send(&child, libc::SIGCONT);
    let out = child.wait_with_output().expect("sam ends");
    assert!(out.status.success(), "{}", text(&out.stderr));
}

/// The race the lead's note left: `run --plot` drew from `OUT.csv` after releasing its
/// lock, so a second run finishing meanwhile replaced the table under the plot. The first
/// run, frozen between renaming its table and drawing the plot, still holds the table: a
/// second run to the same output is refused, naming it, and leaves nothing; the table is
/// the first run's, and so is the plot.
#[test]
fn err_a_run_writing_the_output_another_draws_its_plot_from_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = nutation_damper();
    let first = freeze_between(
        &[
            "run", &file, "-q", "-o", "s.csv", "--plot", "s.png", "--t-end", "2000", "--dt", "0.02",
        ],
        dir.path(),
        &dir.path().join("s.csv"),
        &dir.path().join("s.png"),
    );
    let table = std::fs::read(dir.path().join("s.csv")).expect("the first table");
    let second = sam_fails(
        &[
            "run", &file, "-q", "-o", "s.csv", "--t-end", "1", "--dt", "0.1",
        ],
        dir.path(),
    );
    let err = text(&second.stderr);
    assert!(
        err.contains(&format!(
            "s.csv: cannot write: another sam (process {}) is still drawing its plot or report \
             from it; wait for that run to end (or stop it), or choose another output",
            first.id()
        )),
        "{err}"
    );
    assert_eq!(
        names_in(dir.path()),
        ["s.csv"],
        "the second run left nothing"
    );
    thaw(first);
    assert_eq!(names_in(dir.path()), ["s.csv", "s.png"]);
    assert!(std::fs::read(dir.path().join("s.csv")).expect("table") == table);
    assert_eq!(whole_rows(&dir.path().join("s.csv"), 0.02), 100_001);
}

/// The same for `sam report`: frozen between its finished tables and its page, it holds
/// them; a second report into the folder is refused and the page is the first's.
#[test]
fn err_a_report_into_the_folder_another_draws_its_page_from_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = nutation_damper();
    let rep = dir.path().join("rep");
    let first = freeze_between(
        &[
            "report", &file, "-q", "-o", "rep", "--t-end", "2000", "--dt", "0.02",
        ],
        dir.path(),
        &rep.join("exact.csv"),
        &rep.join("report.html"),
    );
    let second = sam_fails(
        &[
            "report", &file, "-q", "-o", "rep", "--t-end", "1", "--dt", "0.1",
        ],
        dir.path(),
    );
    let err = text(&second.stderr);
    assert!(
        err.contains(&format!(
            "rep/linear.csv: cannot write: another sam (process {}) is still drawing its plot \
             or report from it",
            first.id()
        )),
        "{err}"
    );
    thaw(first);
    assert_eq!(names_in(&rep), ["exact.csv", "linear.csv", "report.html"]);
    for table in ["linear.csv", "exact.csv"] {
        assert_eq!(whole_rows(&rep.join(table), 0.02), 100_001);
    }
}

/// A sweep of `n` long cases of the paper's example, with its system, in `dir`.
fn sweep_file(dir: &Path, n: usize, t_end_s: f64) {
    copy_example("nutation_damper.toml", dir, "nutation_damper.toml");
    std::fs::write(
        dir.join("g.toml"),
        format!(
            "system = \"nutation_damper.toml\"\nmodel = \"linear\"\nt_end = {t_end_s:?}\n\
             dt = 1.0\n[vary]\nsigma = {{ from = 10.0, to = 200.0, n = {n} }}\n"
        ),
    )
    .expect("sweep file");
}

#[test]
fn err_a_second_identical_sweep_to_the_same_output_is_refused_and_the_first_completes() {
    let dir = tempfile::tempdir().expect("tempdir");
    sweep_file(dir.path(), 4, 10000.0);
    let args = ["sweep", "g.toml", "-o", "g.csv", "--threads", "1", "-q"];
    let first = sam_command(&args, dir.path()).spawn().expect("sam starts");
    let partial = dir.path().join("g.csv.partial");
    common::wait_until(
        "the sweep never started its table",
        Duration::from_secs(60),
        Duration::from_millis(10),
        || file_len(&partial) > 0,
    );
    // A resubmitted job beside the running one.
    let second = sam_fails(&args, dir.path());
    let err = text(&second.stderr);
    assert!(
        err.contains(&format!(
            "g.csv: another sam (process {}) is writing it",
            first.id()
        )),
        "{err}"
    );
    // Another sweep file into the same -o: refused as the same, not told to delete the
    // running sweep's files as a table of a different sweep (reviewer's S19).
    std::fs::write(
        dir.path().join("h.toml"),
        std::fs::read_to_string(dir.path().join("g.toml"))
            .expect("sweep")
            .replace("n = 4", "n = 5"),
    )
    .expect("other sweep");
    let other = sam_fails(&["sweep", "h.toml", "-o", "g.csv", "-q"], dir.path());
    let err = text(&other.stderr);
    assert!(
        err.contains(&format!(
            "g.csv: another sam (process {}) is writing it; wait for that run to end",
            first.id()
        )) && !err.contains("delete"),
        "{err}"
    );
    let out = first.wait_with_output().expect("the first sweep ends");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let table = std::fs::read_to_string(dir.path().join("g.csv")).expect("table");
    let cases: Vec<&str> = table
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().expect("case"))
        .collect();
    assert_eq!(cases, ["0", "1", "2", "3"], "{table}");
    assert_eq!(
        names_in(dir.path()),
        [
            "g.csv",
            "g.csv.sweep",
            "g.toml",
            "h.toml",
            "nutation_damper.toml"
        ]
    );
}

#[test]
fn regress_a_symlink_named_like_the_partial_is_removed_not_followed() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("precious.txt"), "precious\n").expect("write");
    std::os::unix::fs::symlink("precious.txt", dir.path().join("s.csv.partial")).expect("link");
    let file = nutation_damper();
    let mut run = sam_command(
        &["run", &file, "-q", "-o", "s.csv", "--t-end", "10"],
        dir.path(),
    );
    let out = run.output().expect("sam runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let meta = std::fs::symlink_metadata(dir.path().join("s.csv")).expect("s.csv");
    assert!(meta.is_file(), "s.csv is a file of its own, not a link");
    assert_eq!(whole_rows(&dir.path().join("s.csv"), 1.0), 11);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("precious.txt")).expect("read"),
        "precious\n"
    );
    assert!(!dir.path().join("s.csv.partial").exists());
}

#[test]
fn regress_a_stale_partial_left_by_a_killed_run_is_replaced() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("s.csv.partial"), "t,alpha_deg\n0,1\n1,2").expect("write");
    let file = nutation_damper();
    let out = sam_command(
        &["run", &file, "-q", "-o", "s.csv", "--t-end", "10"],
        dir.path(),
    )
    .output()
    .expect("sam runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(names_in(dir.path()), ["s.csv"]);
    assert_eq!(whole_rows(&dir.path().join("s.csv"), 1.0), 11);
}

#[test]
fn regress_the_partial_of_a_sigkilled_run_does_not_block_the_next() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = nutation_damper();
    let long = ["run", &file, "-q", "-o", "k.csv", "--t-end", "200000"];
    let partial = dir.path().join("k.csv.partial");
    let first = start_writing(&long, dir.path(), &partial);
    send(&first, libc::SIGKILL);
    let out = first.wait_with_output().expect("killed");
    assert_eq!(
        std::os::unix::process::ExitStatusExt::signal(&out.status),
        Some(libc::SIGKILL)
    );
    assert!(partial.exists());
    // Its lock died with it: the next run to k.csv replaces the partial and completes.
    let out = sam_command(
        &["run", &file, "-q", "-o", "k.csv", "--t-end", "10"],
        dir.path(),
    )
    .output()
    .expect("sam runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(names_in(dir.path()), ["k.csv"]);
    assert_eq!(whole_rows(&dir.path().join("k.csv"), 1.0), 11);
}

#[test]
fn err_a_partial_that_is_the_input_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    copy_example("nutation_damper.toml", dir.path(), "t.csv.partial");
    std::fs::create_dir(dir.path().join("c")).expect("mkdir");
    copy_example(
        "nutation_damper.toml",
        &dir.path().join("c"),
        "linear.csv.partial",
    );
    let input = std::fs::read(example("nutation_damper.toml")).expect("example");
    for (args, partial) in [
        (vec!["run", "t.csv.partial", "-o", "t.csv"], "t.csv.partial"),
        (
            vec!["compare", "c/linear.csv.partial", "-o", "c"],
            "c/linear.csv.partial",
        ),
        (
            vec!["report", "c/linear.csv.partial", "-o", "c"],
            "c/linear.csv.partial",
        ),
    ] {
        let out = sam_fails(&args, dir.path());
        let err = text(&out.stderr);
        assert!(
            err.contains(&format!("-o {partial}: is the input file {partial}")),
            "{args:?}: {err}"
        );
        assert_eq!(
            std::fs::read(dir.path().join(partial)).expect("kept"),
            input
        );
    }
    assert_eq!(names_in(dir.path()), ["c", "t.csv.partial"]);
    assert_eq!(names_in(&dir.path().join("c")), ["linear.csv.partial"]);
}

/// `sam args` in `dir` with its files limited to `bytes` (RLIMIT_FSIZE; SIGXFSZ ignored,
/// so a write past the limit fails with EFBIG as one on a full disk fails with ENOSPC).
fn sam_with_file_limit(args: &[&str], dir: &Path, bytes: u64) -> Output {
    let mut command = sam_command(args, dir);
    // SAFETY: setrlimit and signal are async-signal-safe; nothing else runs in the child
    // between fork and exec.
    unsafe {
        command.pre_exec(move || {
            let limit = libc::rlimit {
                rlim_cur: bytes,
                rlim_max: bytes,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            Ok(())
        });
    }
    command.output().expect("sam runs")
}

#[test]
fn err_a_full_disk_keeps_whole_rows_and_says_how_many() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = nutation_damper();
    let out = sam_with_file_limit(
        &["run", &file, "-q", "-o", "a.csv", "--t-end", "20000"],
        dir.path(),
        100_000,
    );
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    let partial = dir.path().join("a.csv.partial");
    let rows = whole_rows(&partial, 1.0);
    assert!(rows > 100, "{rows} rows");
    assert!(file_len(&partial) <= 100_000);
    assert!(
        err.starts_with("error: a.csv.partial: cannot write: file too large.\n")
            && err.contains(&format!(
                "The {rows} rows computed are kept in a.csv.partial"
            )),
        "{err}"
    );
    assert_eq!(names_in(dir.path()), ["a.csv.partial"]);
}

#[test]
fn err_a_full_disk_keeps_both_models_tables_to_the_same_rows() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = nutation_damper();
    let out = sam_with_file_limit(
        &["compare", &file, "-q", "-o", "c", "--t-end", "20000"],
        dir.path(),
        100_000,
    );
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    let linear = whole_rows(&dir.path().join("c/linear.csv.partial"), 1.0);
    let exact = whole_rows(&dir.path().join("c/exact.csv.partial"), 1.0);
    assert_eq!(linear, exact, "both tables end at the same row");
    assert!(
        err.contains(&format!(
            "The {linear} rows computed of each model are kept in c/linear.csv.partial and \
             c/exact.csv.partial"
        )),
        "{err}"
    );
    assert_eq!(
        names_in(&dir.path().join("c")),
        ["exact.csv.partial", "linear.csv.partial"]
    );
}

#[test]
fn err_a_full_disk_during_a_sweep_keeps_whole_cases_for_the_rerun() {
    let dir = tempfile::tempdir().expect("tempdir");
    sweep_file(dir.path(), 40, 10.0);
    let args = ["sweep", "g.toml", "-o", "g.csv", "--threads", "1", "-q"];
    let out = sam_with_file_limit(&args, dir.path(), 1500);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    let table = std::fs::read_to_string(dir.path().join("g.csv.partial")).expect("kept");
    assert!(table.ends_with('\n'), "a torn last case: {table}");
    let cases = table.lines().count() - 1;
    assert!(cases > 0 && cases < 40, "{cases} cases");
    assert!(
        err.contains(&format!(
            "The {cases} cases finished are kept in g.csv.partial, for a rerun to resume"
        )),
        "{err}"
    );
    // Without the limit the rerun resumes them and completes the table.
    let out = sam_command(&args, dir.path()).output().expect("sam runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let table = std::fs::read_to_string(dir.path().join("g.csv")).expect("table");
    assert_eq!(table.lines().count(), 41, "{table}");
}
