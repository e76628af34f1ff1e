//! Running the `agon` binary as users' scripts do, and checking the README's contract:
//! exit 0 ok, 1 a checked property fails or no solution, 2 bad input with exactly one
//! line on stderr, `agon: error: ...`, naming the file, key and line.
//!
//! The binary is the one `cargo test --workspace` builds beside this test executable
//! (`target/<profile>/agon`); if it is missing (e.g. `cargo test -p agon-tests` alone),
//! it is built once with `cargo build -p agon`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

/// Path of the `agon` executable under test.
///
/// # Panics
///
/// If the binary cannot be found or built (a test-setup failure).
pub fn agon_bin() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let exe = std::env::current_exe().expect("current test executable");
        // target/<profile>/deps/<test>-<hash> -> target/<profile>/agon
        let profile_dir = exe
            .parent()
            .and_then(Path::parent)
            .expect("test executable lives in target/<profile>/deps");
        let bin = profile_dir.join(format!("agon{}", std::env::consts::EXE_SUFFIX));
        if !bin.exists() {
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let mut cmd = Command::new(cargo);
            cmd.args(["build", "-p", "agon"]);
            if profile_dir.file_name().is_some_and(|n| n == "release") {
                cmd.arg("--release");
            }
            let status = cmd.status().expect("run cargo build -p agon");
            assert!(status.success(), "cargo build -p agon failed");
        }
        assert!(bin.exists(), "agon binary not found at {}", bin.display());
        bin
    })
}

/// A fresh, empty scratch folder for one case: `$TMPDIR/agon-<tag>-<pid>-<name>`.
///
/// # Panics
///
/// If the folder cannot be created.
pub fn scratch(tag: &str, name: &str) -> PathBuf {
    let safe: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let dir = std::env::temp_dir().join(format!("agon-{tag}-{}-{safe}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch folder");
    dir
}

/// Runs `agon args...` in `cwd` with `stdin` (empty if `None`).
///
/// # Panics
///
/// If the process cannot be started.
pub fn run_in(cwd: &Path, args: &[String], stdin: Option<&[u8]>) -> Output {
    use std::io::Write;
    let mut child = Command::new(agon_bin())
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .env_remove("RUST_BACKTRACE")
        .spawn()
        .expect("start agon");
    if let Some(mut sin) = child.stdin.take() {
        let _ = sin.write_all(stdin.unwrap_or_default());
    }
    child.wait_with_output().expect("wait for agon")
}

/// One row of a bad-input table.
#[derive(Debug, Clone)]
pub struct Case {
    /// A short unique name (also the scratch folder's name).
    pub name: &'static str,
    /// The arguments after `agon`; the token `{dir}` is replaced by the scratch folder.
    pub args: Vec<String>,
    /// Files written into the scratch folder before the run: (relative path, content).
    pub files: Vec<(String, Vec<u8>)>,
    /// The exit code the README's contract requires.
    pub code: i32,
    /// Substrings that must all appear: in the one stderr line when `code == 2`,
    /// otherwise in stdout + stderr.
    pub needles: Vec<String>,
    /// Substrings that must not appear in stdout + stderr.
    pub forbidden: Vec<String>,
    /// On exit 2, paths (relative to the scratch folder) that must not exist after
    /// the run: no partial output.
    pub absent: Vec<String>,
    /// Paths that must exist after the run.
    pub present: Vec<String>,
}

impl Case {
    /// A case that runs `args` (whitespace-separated; use [`Case::arg`] for arguments
    /// with spaces) and expects `code`.
    pub fn new(name: &'static str, args: &str, code: i32) -> Self {
        Self {
            name,
            args: args.split_whitespace().map(str::to_owned).collect(),
            files: Vec::new(),
            code,
            needles: Vec::new(),
            forbidden: Vec::new(),
            absent: Vec::new(),
            present: Vec::new(),
        }
    }

    /// Appends one argument verbatim.
    #[must_use]
    pub fn arg(mut self, a: &str) -> Self {
        self.args.push(a.to_owned());
        self
    }

    /// Writes `content` to `path` in the scratch folder before the run.
    #[must_use]
    pub fn file(mut self, path: &str, content: impl AsRef<[u8]>) -> Self {
        self.files
            .push((path.to_owned(), content.as_ref().to_vec()));
        self
    }

    /// Requires `needle` in the message (see [`Case::needles`]).
    #[must_use]
    pub fn says(mut self, needle: &str) -> Self {
        self.needles.push(needle.to_owned());
        self
    }

    /// Requires that `text` does not appear in the output.
    #[must_use]
    pub fn never(mut self, text: &str) -> Self {
        self.forbidden.push(text.to_owned());
        self
    }

    /// Requires that `path` does not exist after the run.
    #[must_use]
    pub fn leaves_no(mut self, path: &str) -> Self {
        self.absent.push(path.to_owned());
        self
    }

    /// Requires that `path` exists after the run.
    #[must_use]
    pub fn leaves(mut self, path: &str) -> Self {
        self.present.push(path.to_owned());
        self
    }

    /// Runs the case; returns a description of every broken expectation (empty: ok).
    ///
    /// # Panics
    ///
    /// If the scratch files cannot be written.
    pub fn check(&self, tag: &str) -> Vec<String> {
        let dir = scratch(tag, self.name);
        for (p, content) in &self.files {
            let path = dir.join(p);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).expect("create case folder");
            }
            std::fs::write(&path, content).expect("write case file");
        }
        let d = dir.to_string_lossy().into_owned();
        let args: Vec<String> = self.args.iter().map(|a| a.replace("{dir}", &d)).collect();
        let out = run_in(&dir, &args, None);
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        let mut broken = Vec::new();
        let code = out.status.code().unwrap_or(-1);
        if code != self.code {
            broken.push(format!("exit {code}, expected {}", self.code));
        }
        let all = format!("{stdout}{stderr}");
        if all.contains("panicked") || all.contains("RUST_BACKTRACE") {
            broken.push("panicked".into());
        }
        if self.code == 2 {
            let lines: Vec<&str> = stderr.lines().collect();
            if lines.len() != 1 {
                broken.push(format!("stderr has {} lines, expected 1", lines.len()));
            }
            if !stderr.starts_with("agon: error: ") {
                broken.push("stderr does not start with `agon: error: `".into());
            }
        }
        let haystack = if self.code == 2 { &stderr } else { &all };
        for n in &self.needles {
            if !haystack.contains(n.as_str()) {
                broken.push(format!("missing {n:?}"));
            }
        }
        for f in &self.forbidden {
            if all.contains(f.as_str()) {
                broken.push(format!("contains {f:?}"));
            }
        }
        for a in &self.absent {
            if dir.join(a).exists() {
                broken.push(format!("left {a}"));
            }
        }
        for p in &self.present {
            if !dir.join(p).exists() {
                broken.push(format!("did not leave {p}"));
            }
        }
        if code == 2 {
            // Bad input changes nothing: every file the case wrote is as it was.
            for (p, content) in &self.files {
                if std::fs::read(dir.join(p)).ok().as_ref() != Some(content) {
                    broken.push(format!("input file {p} was changed or removed"));
                }
            }
        }
        if !broken.is_empty() {
            broken.insert(
                0,
                format!(
                    "case {}: agon {}\n  stdout: {}\n  stderr: {}",
                    self.name,
                    args.join(" "),
                    stdout.trim_end(),
                    stderr.trim_end()
                ),
            );
        } else {
            let _ = std::fs::remove_dir_all(&dir);
        }
        broken
    }
}

/// Runs every case (in parallel over the available cores) and panics with one report
/// of all that broke.
///
/// # Panics
///
/// If any case breaks its expectations.
pub fn check_all(tag: &str, cases: &[Case]) {
    let mut names = std::collections::HashSet::new();
    for c in cases {
        assert!(names.insert(c.name), "duplicate case name {}", c.name);
    }
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let chunk = cases.len().div_ceil(threads.max(1)).max(1);
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = cases
            .chunks(chunk)
            .map(|part| s.spawn(move || part.iter().flat_map(|c| c.check(tag)).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("case thread"))
            .collect()
    });
    assert!(
        failures.is_empty(),
        "{} of {} cases broke the contract:\n{}",
        failures.iter().filter(|f| f.starts_with("case ")).count(),
        cases.len(),
        failures.join("\n")
    );
}

/// The text of a shipped design file, `designs/<name>`.
///
/// # Panics
///
/// If the file cannot be read.
pub fn shipped_design(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../designs")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()))
}

/// `S` of the bad-input tables: the thesis rig with `duration = 0.1` (a quick run).
pub fn short_rig() -> String {
    shipped_design("thesis-rig.toml").replace("duration = 1.26", "duration = 0.1")
}
