//! Tables: exact Markdown, CSV and JSON text.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use agon_reports::{format_significant, Cell, ReportError, Table};

fn small() -> Table {
    Table::from_rows(
        "Closed-loop poles",
        ["mode", "real", "count"],
        vec![
            vec![
                Cell::from("slow"),
                Cell::from(-0.123_456_789),
                Cell::from(2_i64),
            ],
            vec![Cell::from("fast"), Cell::from(-1.5e7), Cell::from(1_i64)],
            vec![Cell::from("bad"), Cell::from(f64::NAN), Cell::from(0_i64)],
        ],
    )
    .unwrap()
}

#[test]
fn markdown_exact() {
    let md = small().with_digits(3).to_markdown();
    assert_eq!(
        md,
        "**Closed-loop poles**\n\n\
         | mode | real | count |\n\
         | --- | ---: | ---: |\n\
         | slow | -0.123 | 2 |\n\
         | fast | -1.5e7 | 1 |\n\
         | bad | NaN | 0 |\n"
    );
}

#[test]
fn csv_exact_full_precision() {
    assert_eq!(
        small().to_csv(),
        "mode,real,count\r\nslow,-0.123456789,2\r\nfast,-15000000,1\r\nbad,NaN,0\r\n"
    );
}

#[test]
fn json_exact_with_null_for_nan() {
    assert_eq!(
        small().to_json(),
        "[\n  {\"mode\": \"slow\", \"real\": -0.123456789, \"count\": 2},\n  \
         {\"mode\": \"fast\", \"real\": -15000000, \"count\": 1},\n  \
         {\"mode\": \"bad\", \"real\": null, \"count\": 0}\n]\n"
    );
    let inf = Table::from_rows(
        "",
        ["v"],
        vec![
            vec![Cell::from(f64::NEG_INFINITY)],
            vec![Cell::from(1e-300)],
        ],
    )
    .unwrap();
    assert_eq!(inf.to_json(), "[\n  {\"v\": null},\n  {\"v\": 1e-300}\n]\n");
    let v: serde_json::Value = serde_json::from_str(&small().to_json()).unwrap();
    assert_eq!(v[1]["real"].as_f64(), Some(-1.5e7));
    assert!(v[2]["real"].is_null());
}

#[test]
fn csv_quotes_commas_quotes_and_newlines() {
    let t = Table::from_rows(
        "",
        ["name, unit", "note"],
        vec![
            vec![Cell::from("say \"hi\""), Cell::from("line1\nline2")],
            vec![Cell::from(" pad"), Cell::from("plain")],
        ],
    )
    .unwrap();
    assert_eq!(
        t.to_csv(),
        "\"name, unit\",note\r\n\"say \"\"hi\"\"\",\"line1\nline2\"\r\n\" pad\",plain\r\n"
    );
}

#[test]
fn markdown_escapes_pipes_and_newlines_and_json_escapes_strings() {
    let t = Table::from_rows("", ["a|b"], vec![vec![Cell::from("x|y\nz")]]).unwrap();
    assert_eq!(t.to_markdown(), "| a\\|b |\n| --- |\n| x\\|y<br>z |\n");
    let t = Table::from_rows("", ["k"], vec![vec![Cell::from("q\"\\\n")]]).unwrap();
    assert_eq!(t.to_json(), "[\n  {\"k\": \"q\\\"\\\\\\n\"}\n]\n");
}

#[test]
fn round_trip_numbers_in_csv() {
    for v in [0.1, 1.0 / 3.0, 6.02214076e23, -2.5e-9, 123456.789, 0.0] {
        let t = Table::from_rows("", ["v"], vec![vec![Cell::from(v)]]).unwrap();
        let csv = t.to_csv();
        let field = csv.lines().nth(1).unwrap();
        assert_eq!(field.parse::<f64>().unwrap(), v, "{field}");
    }
}

#[test]
fn empty_table() {
    let t = Table::new("", ["a", "b"]).unwrap();
    assert_eq!(t.to_markdown(), "| a | b |\n| --- | --- |\n");
    assert_eq!(t.to_csv(), "a,b\r\n");
    assert_eq!(t.to_json(), "[]\n");
}

#[test]
fn bad_tables() {
    let mut t = Table::new("t", ["a", "b"]).unwrap();
    let err = t.push_row(vec![Cell::from(1.0)]).unwrap_err();
    assert!(
        matches!(
            err,
            ReportError::DimensionMismatch {
                expected: 2,
                got: 1,
                ..
            }
        ),
        "{err:?}"
    );
    let err = Table::new("t", ["a", "a"]).unwrap_err();
    assert!(matches!(err, ReportError::InvalidInput { .. }), "{err:?}");
    let err = Table::new("t", Vec::<String>::new()).unwrap_err();
    assert!(matches!(err, ReportError::InvalidInput { .. }), "{err:?}");
}

#[test]
fn significant_digits() {
    assert_eq!(format_significant(0.000_123_456, 3), "0.000123");
    assert_eq!(format_significant(0.000_012_345, 3), "1.23e-5");
    assert_eq!(format_significant(999.96, 4), "1000");
    assert_eq!(format_significant(99_999.6, 5), "1e5");
    assert_eq!(format_significant(-42.0, 6), "-42");
    assert_eq!(format_significant(f64::INFINITY, 3), "inf");
    assert_eq!(format_significant(1.0, 0), "1");
}
