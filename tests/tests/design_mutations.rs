//! Issue 7: mutate the shipped design files (deleted keys, wrong types, extreme
//! numbers) and run `agon report` on each. Whatever the mutation, agon must not panic,
//! must exit with a code of the README's contract (0, 1, 2, or 3 for a failed report
//! stage), must print bad input as one `agon: error:` line, and must never exit 0 with
//! a non-finite number in what it printed or in the report's summary.

use proptest::prelude::*;

use agon_tests::cli::{run_in, scratch};

/// Values that replace a key's value: wrong types and extreme numbers.
const BAD_VALUES: &[&str] = &[
    "\"text\"",
    "[1.0, 2.0, 3.0]",
    "[]",
    "true",
    "{}",
    "0",
    "-0.0",
    "-1",
    "1e300",
    "-1e300",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "[nan, 0.0]",
    "[1e300, -1e300]",
    "[[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]",
];

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Replace(usize, usize),
}

/// The shipped designs, each with a short simulation so that a run costs little.
fn designs() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../designs");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "toml"))
        .map(|e| {
            let text = std::fs::read_to_string(e.path()).unwrap();
            let short: String = text
                .lines()
                .map(|l| {
                    if l.trim_start().starts_with("duration") {
                        "duration = 0.02".to_string()
                    } else if l.trim_start().starts_with("grid") {
                        "grid = 11".to_string()
                    } else {
                        l.to_string()
                    }
                })
                .collect::<Vec<_>>()
                .join("\n");
            (e.file_name().to_string_lossy().into_owned(), short)
        })
        .collect();
    v.sort();
    v
}

/// Lines that set a key: `key = value` outside comments and table headers.
fn key_lines(text: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            let t = l.trim_start();
            !t.starts_with('#') && !t.starts_with('[') && t.contains(" = ")
        })
        .map(|(i, _)| i)
        .collect()
}

fn apply(text: &str, muts: &[Mutation]) -> String {
    let keys = key_lines(text);
    let mut lines: Vec<Option<String>> = text.lines().map(|l| Some(l.to_string())).collect();
    for m in muts {
        match *m {
            Mutation::Delete(k) => lines[keys[k % keys.len()]] = None,
            Mutation::Replace(k, v) => {
                let i = keys[k % keys.len()];
                if let Some(l) = &lines[i] {
                    let key = l.split(" = ").next().unwrap_or("").to_string();
                    lines[i] = Some(format!("{key} = {}", BAD_VALUES[v % BAD_VALUES.len()]));
                }
            }
        }
    }
    lines.into_iter().flatten().collect::<Vec<_>>().join("\n") + "\n"
}

/// A non-finite number as agon would print it: `NaN`, `inf`, `-inf`, `Infinity`.
fn has_non_finite(text: &str) -> bool {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
        .any(|w| matches!(w, "NaN" | "nan" | "inf" | "-inf" | "Infinity" | "-Infinity"))
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Delete),
        (any::<usize>(), any::<usize>()).prop_map(|(k, v)| Mutation::Replace(k, v)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_designs_never_panic_and_never_pass_with_non_finite_output(
        which in any::<usize>(),
        muts in prop::collection::vec(mutation(), 1..=3),
    ) {
        let all = designs();
        let (name, text) = &all[which % all.len()];
        let mutated = apply(text, &muts);
        let dir = scratch("mutate", name);
        std::fs::write(dir.join("d.toml"), &mutated).unwrap();
        let args: Vec<String> = ["report", "--design", "d.toml", "--out", "r"]
            .iter().map(|s| s.to_string()).collect();
        let out = run_in(&dir, &args, None);
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        let code = out.status.code();
        prop_assert!(!stderr.contains("panicked"), "panic on\n{mutated}\n{stderr}");
        // README: 0 ok, 1 a checked property fails, 2 bad input, and for `agon report`
        // 3 when one of its stages failed (each said on its own `agon: stage` line).
        prop_assert!(matches!(code, Some(0..=3)), "exit {code:?} on\n{mutated}\n{stderr}");
        if code == Some(3) {
            prop_assert!(stderr.lines().any(|l| l.starts_with("agon: stage ")), "{}", stderr);
        }
        if code == Some(2) {
            prop_assert_eq!(stderr.lines().count(), 1, "{}", stderr);
            prop_assert!(stderr.starts_with("agon: error: "), "{}", stderr);
            prop_assert!(!dir.join("r").exists(), "partial output on bad input");
        }
        if code == Some(0) {
            let summary = std::fs::read_to_string(dir.join("r/summary.md")).unwrap_or_default();
            prop_assert!(!has_non_finite(&stdout), "exit 0 with a non-finite number:\n{mutated}\n{stdout}");
            prop_assert!(!has_non_finite(&summary), "exit 0 with a non-finite number in summary.md:\n{mutated}\n{summary}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
