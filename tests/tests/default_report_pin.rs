//! Pins the tables of the default `agon report` (the built-in thesis rig): a refactor
//! that is meant to change no behaviour (issue 8) must leave them byte-identical.
//!
//! `summary.json` and `summary.md` are kept whole under `tests/fixtures/default-report/`
//! (a change shows as a readable diff); the large CSV tables are pinned by their
//! 64-bit FNV-1a digest and length. When a change is *meant* to alter the report, run
//! `AGON_UPDATE_PINS=1 cargo test -p agon-tests --test default_report_pin`, which
//! rewrites the fixtures and prints the new digests to paste below, and say why in the
//! commit message.

use std::path::{Path, PathBuf};

use agon_tests::cli::{run_in, scratch};

/// FNV-1a, 64 bit (Fowler, Noll, Vo; the offset basis and prime of the published
/// parameters): a digest for pinning, not for security.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// (file, FNV-1a digest, length in bytes) of the default report's CSV tables.
const PINNED_CSV: &[(&str, u64, usize)] = &[
    ("samples.csv", 0x9c88_d202_4423_0a52, 541_635),
    ("step-start-samples.csv", 0x7563_2b28_5d8a_dc29, 541_427),
    ("workspace.csv", 0x236e_a408_10d7_aa23, 302_986),
];

/// Tables kept whole as fixtures.
const FIXTURES: &[&str] = &["summary.json", "summary.md"];

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/default-report")
}

#[test]
fn the_default_report_tables_are_pinned() {
    // The real command, as the README gives it: `agon report` on the built-in design.
    let cwd = scratch("pin", "default-report");
    let out = cwd.join("agon-report");
    let run = run_in(&cwd, &["report".into()], None);
    assert_eq!(
        run.status.code(),
        Some(0),
        "agon report: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let update = std::env::var_os("AGON_UPDATE_PINS").is_some();
    let mut broken = Vec::new();
    for name in FIXTURES {
        let got = std::fs::read(out.join(name)).unwrap();
        let path = fixtures().join(name);
        if update {
            std::fs::write(&path, &got).unwrap();
            continue;
        }
        let want = std::fs::read(&path).unwrap_or_default();
        if got != want {
            broken.push(format!(
                "{name} differs from {} (diff it against {})",
                path.display(),
                out.join(name).display()
            ));
        }
    }
    for &(name, digest, len) in PINNED_CSV {
        let got = std::fs::read(out.join(name)).unwrap();
        let (d, l) = (fnv1a(&got), got.len());
        if update {
            println!("    (\"{name}\", 0x{d:016x}, {l}),");
        } else if (d, l) != (digest, len) {
            broken.push(format!(
                "{name}: digest 0x{d:016x}, {l} bytes; pinned 0x{digest:016x}, {len} bytes (see {})",
                out.join(name).display()
            ));
        }
    }
    assert!(broken.is_empty(), "{}", broken.join("\n"));
    let _ = std::fs::remove_dir_all(&cwd);
}

#[test]
fn fnv1a_matches_the_published_test_vectors() {
    // FNV test vectors (Noll's fnv_test.c): "" and "a" for FNV-1a 64.
    assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
}
