//! The default report in a real browser (issue 12's acceptance): headless Chromium
//! opens `index.html` from `file://` (no server), and the test checks that every
//! image loaded and that the rendered page is not blank.
//!
//! How it knows: the page's own inline script marks `<body data-images-ok="N/M"
//! data-broken="...">` after `load` (`reports/src/index.rs`); `--dump-dom` prints the
//! DOM after the script ran. A second run on a copy of the report with one figure
//! corrupted must report it broken, so the check cannot pass on a page that hides a
//! broken image. The screenshot (`--screenshot`, 1280 x 2000) must not be blank by the
//! same luma-variance and ink thresholds as the figures (`report_check::Png::blank_reason`).
//!
//! Chromium is `/usr/bin/chromium` (Debian's package `chromium`), else `chromium` on
//! `PATH`. Without it the test prints `skipped: <why>` and passes; `.ci/run` installs
//! the package first when it can (root, `apt-get`, `CI` set). With Chromium present,
//! any failure to run it fails the test.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use agon_tests::cli::{run_in, scratch};
use agon_tests::report_check::{copy_dir, img_tags, percent_decode, tag_attr, Png};

/// Chromium's executable, or why there is none.
fn chromium() -> Result<PathBuf, String> {
    let debian = Path::new("/usr/bin/chromium");
    if debian.is_file() {
        return Ok(debian.to_path_buf());
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .map(|d| d.join("chromium"))
        .find(|p| p.is_file())
        .ok_or_else(|| {
            "no Chromium: /usr/bin/chromium is missing and there is no `chromium` on PATH \
             (install Debian's package `chromium`; .ci/run does when it runs as root with CI set)"
                .to_string()
        })
}

/// A wall-clock guard against a hung browser (not an assertion on speed): Chromium
/// renders this page in 2 to 4 s here.
const BROWSER_TIMEOUT: Duration = Duration::from_secs(120);

/// Runs headless Chromium on `page` with `extra` flags (the flags this machine needs:
/// no sandbox as root, no GPU, no network chatter, a fresh profile).
fn run_chromium(bin: &Path, profile: &Path, page: &Path, extra: &[String]) -> Output {
    let url = format!("file://{}", page.display());
    let mut child = Command::new(bin)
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
            "--virtual-time-budget=5000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(&url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{} is there but does not start: {e}", bin.display()));
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(_)) => break,
            Ok(None) if start.elapsed() > BROWSER_TIMEOUT => {
                let _ = child.kill();
                let out = child.wait_with_output().unwrap();
                panic!(
                    "chromium on {url} did not finish in {} s; stderr:\n{}",
                    BROWSER_TIMEOUT.as_secs(),
                    String::from_utf8_lossy(&out.stderr)
                );
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => panic!("waiting for chromium: {e}"),
        }
    }
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "chromium on {url}: {}; stderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The `<body>` marks of the page's image check, from Chromium's DOM dump.
fn image_marks(bin: &Path, work: &Path, page: &Path, tag: &str) -> (String, String) {
    let profile = work.join(format!("profile-{tag}"));
    let out = run_chromium(bin, &profile, page, &["--dump-dom".into()]);
    let dom = String::from_utf8_lossy(&out.stdout);
    let ok = tag_attr(&dom, "body", "data-images-ok").unwrap_or_else(|| {
        panic!(
            "the page's image check did not run on {} (no data-images-ok on <body>); DOM starts:\n{}",
            page.display(),
            dom.chars().take(2000).collect::<String>()
        )
    });
    let broken = tag_attr(&dom, "body", "data-broken").unwrap_or_default();
    (ok, broken)
}

/// Writes a line to the process's standard error directly: the test harness captures
/// `println!`/`eprintln!` of passing tests, and a skip must show in `cargo test`.
fn say(line: &str) {
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr(), "report_browser: {line}");
}

#[test]
fn the_default_report_renders_in_chromium_with_every_image() {
    let bin = match chromium() {
        Ok(b) => b,
        Err(why) => {
            say(&format!("skipped: {why}"));
            return;
        }
    };
    let work = scratch("report-browser", "default");
    let run = run_in(
        &work,
        &["report".into(), "--out".into(), "out".into()],
        None,
    );
    assert_eq!(
        run.status.code(),
        Some(0),
        "agon report: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let dir = work.join("out");
    let page = dir.join("index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    let srcs: Vec<String> = img_tags(&html)
        .unwrap()
        .into_iter()
        .map(|t| t.src)
        .collect();
    let m = srcs.len();
    assert!(m > 0, "index.html has no images");

    // Every image loaded.
    let (ok, broken) = image_marks(&bin, &work, &page, "report");
    assert_eq!(ok, format!("{m}/{m}"), "images loaded; broken: {broken}");
    assert_eq!(broken, "");

    // The page is not blank.
    let shot = work.join("screenshot.png");
    run_chromium(
        &bin,
        &work.join("profile-shot"),
        &page,
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1280,2000".into(),
        ],
    );
    let png = Png::read(&shot).unwrap();
    say(&format!(
        "chromium {}: {ok} images loaded; screenshot {} x {}, luma variance {:.0}, ink {:.1} %",
        bin.display(),
        png.width,
        png.height,
        png.variance(),
        100.0 * png.ink_fraction()
    ));
    if let Some(why) = png.blank_reason() {
        panic!("the rendered page {}: {why}", shot.display());
    }

    // The check sees broken figures: the same report with its first figure missing
    // and its last one not an image must say so, naming both. (A *truncated* PNG is
    // not broken to a browser: Chromium draws what it decoded and reports its size,
    // so `report_files` decodes every figure in full instead.)
    let copy = work.join("broken");
    copy_dir(&dir, &copy);
    let (first, last) = (&srcs[0], &srcs[m - 1]);
    assert_ne!(first, last, "needs two different figures");
    std::fs::remove_file(copy.join(percent_decode(first))).unwrap();
    std::fs::write(copy.join(percent_decode(last)), b"not an image\n").unwrap();
    let (ok, broken) = image_marks(&bin, &work, &copy.join("index.html"), "broken");
    assert_eq!(
        ok,
        format!("{}/{m}", m - 2),
        "broken figures must count as broken"
    );
    assert_eq!(broken, format!("{first} {last}"));
    // Kept for inspection when a check fails.
    let _ = std::fs::remove_dir_all(&work);
}
