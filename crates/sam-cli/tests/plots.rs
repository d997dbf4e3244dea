//! Plots and the report as a user gets them: valid PNG/SVG/HTML for every shipped example,
//! text drawn with the bundled font, and a report page that a headless browser renders.

mod common;
use common::sam;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn example(name: &str) -> String {
    common::example(name).to_string_lossy().to_string()
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Decodes a PNG: (width, height, RGB(A) bytes, bytes per pixel).
fn decode(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "not a PNG: {}",
        path.display()
    );
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf, info.color_type.samples())
}

/// Fraction of pixels in rows y0..y1 that are far from white.
fn ink(img: &(u32, u32, Vec<u8>, usize), y0: u32, y1: u32) -> f64 {
    let (w, _, data, k) = img;
    let mut dark = 0usize;
    let mut all = 0usize;
    for y in y0..y1 {
        for x in 0..*w {
            let i = ((y * w + x) as usize) * k;
            let sum: u32 = data[i..i + 3].iter().map(|&c| c as u32).sum();
            all += 1;
            dark += usize::from(sum < 600);
        }
    }
    dark as f64 / all as f64
}

/// Pixels of the palette's first colour (the first curve), anywhere.
fn has_blue_curve(img: &(u32, u32, Vec<u8>, usize)) -> bool {
    let (_, _, data, k) = img;
    data.chunks(*k)
        .filter(|p| p[0] < 60 && (100..140).contains(&p[1]) && p[2] > 160)
        .count()
        > 500
}

const ALL: [&str; 5] = [
    "nutation_damper.toml",
    "nutation_damper_constants.toml",
    "hinged_panel.toml",
    "two_dampers_and_panel.toml",
    "spinning_booms_modal.toml",
];

#[test]
fn val_run_plot_png_and_svg_for_every_example() {
    let dir = tempfile::tempdir().unwrap();
    for name in ALL {
        let f = example(name);
        ok(&sam(
            &[
                "run", &f, "-q", "-o", "t.csv", "--t-end", "60", "--plot", "fig.png",
            ],
            dir.path(),
        ));
        let img = decode(&dir.path().join("fig.png"));
        assert_eq!((img.0, img.1), (1400, 1000), "{name}");
        // The title band holds text drawn with the bundled font (no system fonts needed).
        assert!(ink(&img, 0, 40) > 0.01, "{name}: no title text");
        assert!(has_blue_curve(&img), "{name}: no curve");
        ok(&sam(
            &[
                "run", &f, "-q", "-o", "t.csv", "--t-end", "60", "--plot", "fig.svg",
            ],
            dir.path(),
        ));
        let svg = std::fs::read_to_string(dir.path().join("fig.svg")).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        assert!(svg.contains("width=\"1400\"") && svg.contains("height=\"1000\""));
        for text in [
            "with internal motion (linear model)",
            "rigid body (coordinates locked)",
            "alpha (deg)",
            "t (s)",
            "omega1",
        ] {
            assert!(svg.contains(text), "{name}: SVG lacks `{text}`");
        }
        assert!(
            svg.matches("<polyline").count() >= 6,
            "{name}: too few series"
        );
    }
}

#[test]
fn val_compare_plot_overlays_both_models() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    ok(&sam(
        &[
            "compare", &f, "-q", "-o", "cmp", "--t-end", "100", "--plot", "cmp.svg",
        ],
        dir.path(),
    ));
    let svg = std::fs::read_to_string(dir.path().join("cmp.svg")).unwrap();
    for text in [
        "linear model (SAM)",
        "exact equations",
        "alpha_linear - alpha_exact",
        "delta alpha (deg)",
        "linear x (m)",
        "exact x (m)",
        "q_r (m)",
        // The threshold the panel names is drawn, with its legend entry.
        "threshold ±0.2 deg",
        // The drift panel is on a log scale of |drift|, with decade ticks: the linear
        // model's H drift (about 6e-5) and the exact model's (about 1e-12, ω from H).
        "|drift| (log scale)",
        "1e-5",
        "1e-10",
    ] {
        assert!(svg.contains(text), "SVG lacks `{text}`");
    }
    // Legends sit in a column right of each panel's axes, beyond every curve of the panel.
    let legend = [
        "linear model (SAM)",
        "alpha_linear - alpha_exact",
        "threshold ±0.2 deg",
        "exact x (m)",
        "exact eps norm - 1",
    ];
    for label in legend {
        let x = text_x(&svg, label);
        let panel_left = if x >= 700.0 { 700.0 } else { 0.0 };
        let rightmost = curves_right_edge(&svg, panel_left, panel_left + 700.0);
        assert!(
            rightmost > panel_left + 300.0,
            "no curves found left of `{label}`"
        );
        assert!(
            x > rightmost,
            "legend `{label}` at x = {x}, a curve reaches {rightmost}"
        );
    }
    assert!(!svg.contains("m or rad"));
    // Overlay tables with `sam plot`.
    ok(&sam(
        &["plot", "cmp/linear.csv", "cmp/exact.csv", "-o", "both.png"],
        dir.path(),
    ));
    let img = decode(&dir.path().join("both.png"));
    assert_eq!((img.0, img.1), (1400, 1000));
    ok(&sam(
        &[
            "plot",
            "cmp/linear.csv",
            "cmp/exact.csv",
            "-o",
            "both.svg",
            "--title",
            "Damper",
        ],
        dir.path(),
    ));
    let svg = std::fs::read_to_string(dir.path().join("both.svg")).unwrap();
    assert!(
        svg.contains("Damper") && svg.contains("linear: alpha") && svg.contains("exact: alpha")
    );
}

/// The x of the SVG text element whose content is `label`.
fn text_x(svg: &str, label: &str) -> f64 {
    let end = svg
        .find(&format!(">\n{label}\n</text>"))
        .or_else(|| svg.find(&format!(">{label}</text>")))
        .unwrap_or_else(|| panic!("no text `{label}`"));
    let start = svg[..end].rfind("<text").unwrap();
    attr(&svg[start..end], "x")
}

fn attr(element: &str, name: &str) -> f64 {
    let key = format!(" {name}=\"");
    let i = element.find(&key).unwrap() + key.len();
    let j = element[i..].find('"').unwrap();
    element[i..i + j].parse().unwrap()
}

/// The largest x of the points of polylines with more than 20 points (curves, not legend
/// samples or grid lines) whose points lie in left..right.
fn curves_right_edge(svg: &str, left: f64, right: f64) -> f64 {
    let mut edge = f64::NEG_INFINITY;
    for chunk in svg.split("<polyline").skip(1) {
        let Some(i) = chunk.find("points=\"") else {
            continue;
        };
        let points = &chunk[i + 8..chunk[i + 8..].find('"').unwrap() + i + 8];
        let xs: Vec<f64> = points
            .split_whitespace()
            .filter_map(|p| p.split(',').next()?.parse().ok())
            .collect();
        if xs.len() > 20 && xs.iter().all(|x| (left..right).contains(x)) {
            edge = xs.iter().copied().fold(edge, f64::max);
        }
    }
    edge
}

#[test]
fn regress_plot_warns_about_tables_of_unrelated_systems() {
    let dir = tempfile::tempdir().unwrap();
    for (name, out) in [
        ("nutation_damper.toml", "a.csv"),
        ("hinged_panel.toml", "b.csv"),
    ] {
        ok(&sam(
            &["run", &example(name), "-q", "-o", out, "--t-end", "20"],
            dir.path(),
        ));
    }
    let out = sam(&["plot", "a.csv", "b.csv", "-o", "ab.png"], dir.path());
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: b and a are tables of different systems (coordinates theta vs x)"),
        "{err}"
    );
    assert!(
        dir.path().join("ab.png").exists(),
        "the overlay is still drawn"
    );
    // Same coordinates, different motion: the constants form of the damper started faster.
    let text = std::fs::read_to_string(common::example("nutation_damper_constants.toml"))
        .unwrap()
        .replace("omega = [1.0, 0.1, 0.0]", "omega = [1.2, 0.1, 0.0]");
    std::fs::write(dir.path().join("fast.toml"), text).unwrap();
    ok(&sam(
        &["run", "fast.toml", "-q", "-o", "c.csv", "--t-end", "20"],
        dir.path(),
    ));
    let out = sam(&["plot", "a.csv", "c.csv", "-o", "ac.svg"], dir.path());
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("start from different motions"), "{err}");
    // The two models of one system overlay without a word, paired by colour, even when the
    // system starts deformed (the panel: the linear model's omega(0) differs at second order).
    ok(&sam(
        &[
            "compare",
            &example("two_dampers_and_panel.toml"),
            "-q",
            "-o",
            "cmp",
            "--t-end",
            "20",
        ],
        dir.path(),
    ));
    let out = sam(
        &["plot", "cmp/linear.csv", "cmp/exact.csv", "-o", "lx.svg"],
        dir.path(),
    );
    ok(&out);
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn regress_plot_axes_name_each_coordinates_unit() {
    let dir = tempfile::tempdir().unwrap();
    for (name, label) in [
        ("nutation_damper.toml", "q_r (m)"),
        ("hinged_panel.toml", "q_r (rad)"),
        ("two_dampers_and_panel.toml", "q_r (m, rad)"),
    ] {
        ok(&sam(
            &[
                "run",
                &example(name),
                "-q",
                "-o",
                "t.csv",
                "--t-end",
                "20",
                "--plot",
                "f.svg",
            ],
            dir.path(),
        ));
        let svg = std::fs::read_to_string(dir.path().join("f.svg")).unwrap();
        assert!(svg.contains(label), "{name}: no `{label}`");
        assert!(!svg.contains("m or rad"), "{name}");
        // `sam plot` of the table: units only if told the system.
        ok(&sam(&["plot", "t.csv", "-o", "p.svg"], dir.path()));
        let svg = std::fs::read_to_string(dir.path().join("p.svg")).unwrap();
        assert!(svg.contains("q_r (SI: m or rad, by coordinate)"), "{name}");
        ok(&sam(
            &["plot", "t.csv", "-o", "p.svg", "--system", &example(name)],
            dir.path(),
        ));
        let svg = std::fs::read_to_string(dir.path().join("p.svg")).unwrap();
        assert!(svg.contains(label) && !svg.contains("m or rad"), "{name}");
    }
}

#[test]
fn err_plot_errors_are_clean() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.csv"), "a,b\n1,2\n").unwrap();
    let out = sam(&["plot", "bad.csv", "-o", "x.png"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.csv") && err.contains("not a sam table"),
        "{err}"
    );
    assert!(!dir.path().join("x.png").exists());
    let f = example("nutation_damper.toml");
    let out = sam(
        &["run", &f, "-q", "-o", "t.csv", "--plot", "fig.jpg"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains(".png or .svg"));
    assert!(
        !dir.path().join("t.csv").exists(),
        "ran although the plot could not be written"
    );
    // The same refusal from `compare` (before integrating) and from `plot` (before reading).
    let out = sam(
        &["compare", &f, "-q", "-o", "cmp", "--plot", "fig"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("fig") && err.contains(".png or .svg"), "{err}");
    assert!(!dir.path().join("cmp").exists());
    let out = sam(&["plot", "missing.csv", "-o", "fig.pdf"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("fig.pdf") && err.contains(".png or .svg"),
        "{err}"
    );
    assert!(!dir.path().join("fig.pdf").exists());
}

fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
}

#[test]
fn val_report_for_every_example_and_it_renders_offline() {
    let dir = tempfile::tempdir().unwrap();
    for name in ALL {
        let f = example(name);
        ok(&sam(
            &["report", &f, "-q", "-o", "rep", "--t-end", "60"],
            dir.path(),
        ));
        let html = std::fs::read_to_string(dir.path().join("rep/report.html")).unwrap();
        assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
        for part in [
            "<h1>",
            "Derived quantities at q = 0",
            "Summary: linear model",
            "<svg",
            "rigid body (coordinates locked)",
        ] {
            assert!(html.contains(part), "{name}: report lacks `{part}`");
        }
        // Self-contained: nothing is fetched (the SVG namespace is a name, not a fetch).
        assert!(
            !html.contains("src=") && !html.contains("href=") && !html.contains("<script"),
            "{name}"
        );
        let functions = name != "nutation_damper_constants.toml";
        assert_eq!(
            html.contains("verdict: the linearized model"),
            functions,
            "{name}"
        );
        assert_eq!(html.contains("exact equations"), functions, "{name}");
        // Provenance: sam's version, the date, the command line; the input file embedded.
        for part in [
            format!("sam              {}\n", env!("CARGO_PKG_VERSION")),
            "date             20".into(),
            format!("command          sam report {f} -q -o rep --t-end 60\n"),
            "<h2>Input file: ".into(),
        ] {
            assert!(html.contains(&part), "{name}: report lacks `{part}`");
        }
        let input = std::fs::read_to_string(&f).unwrap();
        let escaped = input
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        assert!(
            html.contains(&escaped),
            "{name}: the input file is not embedded whole"
        );
        // Every heading says what is under it: none twice.
        let headings: Vec<&str> = html
            .split("<h2>")
            .skip(1)
            .map(|h| h.split("</h2>").next().unwrap())
            .collect();
        let mut unique = headings.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), headings.len(), "{name}: {headings:?}");
    }
    // `report -q` prints where the page went and the verdict.
    let f = example("two_dampers_and_panel.toml");
    let out = sam(
        &["report", &f, "-q", "-o", "rep", "--t-end", "200"],
        dir.path(),
    );
    ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.starts_with("report           rep/report.html\n"),
        "{stdout}"
    );
    assert!(
        stdout.contains("\nverdict: the linearized model is NOT trustworthy beyond t = 1"),
        "{stdout}"
    );
    let f = example("nutation_damper_constants.toml");
    let out = sam(&["report", &f, "-q", "-o", "rep"], dir.path());
    ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("verdict: not available"), "{stdout}");
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must install chromium (see .ci/run)"
        );
        eprintln!("chromium not installed: skipping the browser check (CI runs it)");
        return;
    };
    let f = example("nutation_damper.toml");
    ok(&sam(
        &["report", &f, "-q", "-o", "rep", "--t-end", "300"],
        dir.path(),
    ));
    let page = dir.path().join("rep/report.html");
    let shot = dir.path().join("shot.png");
    let profile = tempfile::tempdir().unwrap();
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            &format!("--user-data-dir={}", profile.path().display()),
            "--window-size=1400,2600",
            &format!("--screenshot={}", shot.display()),
            &format!("file://{}", page.display()),
        ])
        .output()
        .expect("chromium runs");
    assert!(
        shot.exists(),
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = decode(&shot);
    assert_eq!((img.0, img.1), (1400, 2600));
    // Text near the top, and the figures' curves further down: the page really rendered.
    assert!(ink(&img, 0, 300) > 0.005, "the top of the page is blank");
    assert!(
        has_blue_curve(&img),
        "no plotted curve in the rendered page"
    );
}

#[test]
fn regress_plot_of_columns_near_the_largest_double_finishes() {
    // Values near ±1.8e308: the axis range and its padding used to overflow to infinity and
    // the tick search never ended. The plot must be drawn (edges at ±f64::MAX / 4) quickly.
    let dir = tempfile::tempdir().unwrap();
    let out = sam(
        &[
            "run",
            &example("nutation_damper.toml"),
            "-q",
            "-o",
            "a.csv",
            "--t-end",
            "20",
        ],
        dir.path(),
    );
    assert!(out.status.success());
    let text = std::fs::read_to_string(dir.path().join("a.csv")).unwrap();
    let mut lines = text.lines();
    let mut table = format!("{}\n", lines.next().unwrap());
    for (i, line) in lines.enumerate() {
        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        cells[2] = (1.79e308 * (i % 2) as f64 + 1.0).to_string(); // H_mag: drift panel (log)
        cells[3] = (sign * f64::MAX).to_string(); // omega1
        cells[11] = (-sign * 1.7e308).to_string(); // x
        table.push_str(&cells.join(","));
        table.push('\n');
    }
    std::fs::write(dir.path().join("huge.csv"), table).unwrap();
    for image in ["huge.png", "huge.svg"] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sam"))
            .args(["plot", "huge.csv", "-o", image])
            .current_dir(dir.path())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let start = std::time::Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if start.elapsed() > std::time::Duration::from_secs(60) {
                child.kill().unwrap();
                panic!("sam plot {image} hangs");
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        assert!(status.success());
        assert!(dir.path().join(image).metadata().unwrap().len() > 1000);
    }
}
