//! The sweep library as other drivers (Python, Dask) use it: a deterministic case list,
//! shards that partition it, and chunks run anywhere that assemble into `sam::sweep::run`'s
//! table byte for byte.

use sam::problems::NUTATION_DAMPER;
use sam::sweep::{run, run_chunk, table, RunOptions, Shard, SweepPlan};

fn plan(sweep: &str) -> SweepPlan {
    SweepPlan::from_parts(sweep, "s.toml", NUTATION_DAMPER, "nutation_damper.toml").unwrap()
}

const MIXED: &str = r#"
system = "nutation_damper.toml"
t_end = 30.0
cases = 3
seed = 5
[vary]
sigma = [40.0, 60.0]
omega2 = { normal = [0.1, 0.01] }
mu = { from = 10.0, to = 1000.0, n = 3, log = true }
"#;

#[test]
fn regress_grid_order_and_log_spacing() {
    let p = plan(MIXED);
    assert_eq!(p.len(), 2 * 3 * 3);
    assert_eq!(p.grid_shape(), vec![2, 3]);
    // Case i: grid point i / 3 (sigma slowest, mu fastest), draw i % 3.
    let v = |i: usize| p.case(i).values;
    assert_eq!((v(0)[0], v(0)[2]), (40.0, 10.0));
    assert_eq!(v(3)[0], 40.0);
    assert!((v(3)[2] - 100.0).abs() < 1e-12);
    assert_eq!((v(8)[0], v(8)[2]), (40.0, 1000.0));
    assert_eq!((v(9)[0], v(9)[2]), (60.0, 10.0));
    // Every case draws afresh, from (seed, index) alone.
    let draws: Vec<f64> = (0..p.len()).map(|i| v(i)[1]).collect();
    let mut distinct = draws.clone();
    distinct.dedup();
    assert_eq!(distinct.len(), draws.len());
    assert_eq!(plan(MIXED).case(7), p.case(7));
    let other_seed = plan(&MIXED.replace("seed = 5", "seed = 6"));
    assert_ne!(other_seed.case(7).values[1], draws[7]);
}

#[test]
fn regress_shards_partition_the_cases() {
    for total in [0usize, 1, 7, 13, 1000] {
        for n in [1usize, 2, 3, 16, 2000] {
            let mut next = 0;
            for k in 1..=n {
                let r = Shard { k, n }.range(total);
                assert_eq!(r.start, next);
                next = r.end;
            }
            assert_eq!(next, total);
        }
    }
    assert_eq!(Shard::parse("3/8"), Ok(Shard { k: 3, n: 8 }));
    for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
        assert!(Shard::parse(bad).is_err(), "{bad}");
    }
}

#[test]
fn regress_chunks_on_rebuilt_plans_assemble_into_the_table() {
    let p = plan(MIXED);
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out: dir.path().join("out.csv"),
        shard: Shard::ALL,
        threads: Some(2),
        tables: None,
        force: false,
    };
    let report = run(&p, &options, &|| false, &|_, _| {}).unwrap();
    assert_eq!(report.table, std::fs::read(&options.out).unwrap());
    // Two "workers", each rebuilding the plan from the texts it was sent.
    let worker = |range| {
        let q = SweepPlan::from_parts(&p.text, &p.file, &p.system_text, &p.system_file).unwrap();
        run_chunk(&q, range)
    };
    let mut lines = worker(11..18);
    lines.extend(worker(0..11));
    assert_eq!(
        table::assemble(&table::header_line(&p), lines),
        report.table
    );
}

#[test]
fn val_percentiles_match_numpy_linear_interpolation() {
    // numpy.percentile([1, 2, 3, 4, 10], [0, 50, 90, 99, 100]) = 1, 3, 7.6, 9.76, 10
    let v = [4.0, 1.0, 10.0, 3.0, 2.0, f64::NAN];
    let p = |q| table::percentile(&v, q).unwrap();
    assert_eq!(p(0.0), 1.0);
    assert_eq!(p(50.0), 3.0);
    assert!((p(90.0) - 7.6).abs() < 1e-12);
    assert!((p(99.0) - 9.76).abs() < 1e-12);
    assert_eq!(p(100.0), 10.0);
    assert_eq!(table::percentile(&[f64::NAN], 50.0), None);
}

#[test]
fn val_stability_columns_equal_the_analysis_of_the_edited_file() {
    let sweep = r#"
system = "nutation_damper.toml"
t_end = 10.0
stability = true
[vary]
omega1 = [1.0, 0.01]
omega3 = [0.0, 1.0]
"#;
    let p = plan(sweep);
    let h = table::header(&p);
    assert_eq!(&h[h.len() - 3..], &["stability", "e_fold_s", "error"]);
    for index in 0..p.len() {
        let row = sam::sweep::run_case(&p, index);
        let m = row.outcome.clone().unwrap();
        // The independent reference: the file with omega(0) typed in, analysed directly.
        let omega = format!("omega = [{:?}, 0.1, {:?}]", row.values[0], row.values[1]);
        let text = NUTATION_DAMPER.replace("omega = [1.0, 0.1, 0.0]", &omega);
        assert!(text.contains(&omega));
        let system = sam::model::System::from_toml_str(&text, "edited.toml").unwrap();
        let options = sam::stability::Options {
            axis: Some(sam::stability::nearest_axis(&system)),
            spin_rad_s: None,
        };
        let report = sam::stability::analyse(&system, &options).unwrap();
        let spectrum = report.axes[0].spectrum().unwrap();
        assert_eq!(
            m.stability,
            Some((spectrum.verdict.token(), spectrum.efold_s()))
        );
    }
    // The paper's spin about the minor axis b1 with the damper: unstable (energy sink).
    let (verdict, e_fold_s) = sam::sweep::run_case(&p, 0)
        .outcome
        .unwrap()
        .stability
        .unwrap();
    assert_eq!(verdict, "unstable");
    assert!(e_fold_s.unwrap() > 0.0);
    let line = String::from_utf8(table::row_line(&p, &sam::sweep::run_case(&p, 0))).unwrap();
    assert!(line.contains(",unstable,"), "{line}");
}

/// A sweep whose outputs cannot be made before its first case (here `--tables` under a
/// regular file) left its record `OUT.csv.sweep` and an empty `OUT.csv.partial` behind
/// (reviewer's S19): nothing of it is left now.
#[test]
fn err_a_sweep_that_cannot_start_leaves_no_record_behind() {
    let p = plan(MIXED);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("file"), "not a folder").unwrap();
    let options = RunOptions {
        out: dir.path().join("out.csv"),
        shard: Shard::ALL,
        threads: Some(1),
        tables: Some(dir.path().join("file").join("tables")),
        force: false,
    };
    let err = run(&p, &options, &|| false, &|_, _| {}).unwrap_err();
    assert!(err.to_string().contains("file/tables"), "{err}");
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["file"]);
}
