//! Tables rendered as Markdown, CSV and JSON.

use std::fmt::Write as _;

use crate::error::ReportError;

/// One table cell.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Cell {
    /// A real number. Markdown and HTML show it with the table's significant digits;
    /// CSV and JSON carry the shortest text that reads back to the same `f64`.
    Number(f64),
    /// An integer (a count, an index), always written exactly.
    Integer(i64),
    /// Text.
    Text(String),
}

impl Cell {
    /// Whether the cell holds a number of either kind.
    pub fn is_numeric(&self) -> bool {
        matches!(self, Self::Number(_) | Self::Integer(_))
    }
}

impl From<f64> for Cell {
    fn from(v: f64) -> Self {
        Self::Number(v)
    }
}

impl From<i64> for Cell {
    fn from(v: i64) -> Self {
        Self::Integer(v)
    }
}

impl From<i32> for Cell {
    fn from(v: i32) -> Self {
        Self::Integer(i64::from(v))
    }
}

impl From<usize> for Cell {
    fn from(v: usize) -> Self {
        match i64::try_from(v) {
            Ok(i) => Self::Integer(i),
            // Only reachable above 2^63; a float is the best we can do.
            #[allow(clippy::cast_precision_loss)]
            Err(_) => Self::Number(v as f64),
        }
    }
}

impl From<&str> for Cell {
    fn from(v: &str) -> Self {
        Self::Text(v.to_string())
    }
}

impl From<String> for Cell {
    fn from(v: String) -> Self {
        Self::Text(v)
    }
}

/// Default number of significant digits shown in Markdown and HTML.
pub const DEFAULT_DIGITS: usize = 6;

/// A titled table with named columns; every row has one cell per column.
///
/// # Examples
///
/// ```
/// use agon_reports::{Cell, Table};
///
/// let mut t = Table::new("Gains", ["joint", "kp"])?;
/// t.push_row(vec![Cell::from("q1"), Cell::from(12.5)])?;
/// assert_eq!(t.to_csv(), "joint,kp\r\nq1,12.5\r\n");
/// assert_eq!(t.to_json(), "[\n  {\"joint\": \"q1\", \"kp\": 12.5}\n]\n");
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    title: String,
    columns: Vec<String>,
    rows: Vec<Vec<Cell>>,
    digits: usize,
}

impl Table {
    /// An empty table.
    ///
    /// # Errors
    ///
    /// [`ReportError::InvalidInput`] if there are no columns or two share a name (JSON
    /// objects are keyed by column name).
    pub fn new<I, S>(title: impl Into<String>, columns: I) -> Result<Self, ReportError>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let columns: Vec<String> = columns.into_iter().map(Into::into).collect();
        if columns.is_empty() {
            return Err(ReportError::invalid(
                "table columns",
                "expected at least one",
            ));
        }
        for (i, c) in columns.iter().enumerate() {
            if columns[..i].contains(c) {
                return Err(ReportError::invalid(
                    "table columns",
                    format!("column name {c:?} appears twice"),
                ));
            }
        }
        Ok(Self {
            title: title.into(),
            columns,
            rows: Vec::new(),
            digits: DEFAULT_DIGITS,
        })
    }

    /// A table with the given rows.
    ///
    /// # Errors
    ///
    /// As [`Table::new`] and [`Table::push_row`].
    pub fn from_rows<I, S>(
        title: impl Into<String>,
        columns: I,
        rows: Vec<Vec<Cell>>,
    ) -> Result<Self, ReportError>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let mut t = Self::new(title, columns)?;
        for row in rows {
            t.push_row(row)?;
        }
        Ok(t)
    }

    /// Appends a row.
    ///
    /// # Errors
    ///
    /// [`ReportError::DimensionMismatch`] if the row does not have one cell per column.
    pub fn push_row(&mut self, row: Vec<Cell>) -> Result<(), ReportError> {
        if row.len() != self.columns.len() {
            return Err(ReportError::DimensionMismatch {
                what: format!("row {} of table '{}'", self.rows.len(), self.title),
                expected: self.columns.len(),
                got: row.len(),
            });
        }
        self.rows.push(row);
        Ok(())
    }

    /// Sets the significant digits of numbers in Markdown and HTML (at least 1).
    #[must_use]
    pub fn with_digits(mut self, digits: usize) -> Self {
        self.digits = digits.max(1);
        self
    }

    /// The title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The rows.
    pub fn rows(&self) -> &[Vec<Cell>] {
        &self.rows
    }

    /// The significant digits used for display.
    pub fn digits(&self) -> usize {
        self.digits
    }

    /// Whether every cell of column `j` is numeric (and there is at least one row);
    /// such columns are right-aligned.
    pub(crate) fn numeric_column(&self, j: usize) -> bool {
        !self.rows.is_empty() && self.rows.iter().all(|r| r[j].is_numeric())
    }

    /// A cell as displayed in Markdown and HTML.
    pub(crate) fn display_cell(&self, cell: &Cell) -> String {
        match cell {
            Cell::Number(v) => format_significant(*v, self.digits),
            Cell::Integer(i) => i.to_string(),
            Cell::Text(s) => s.clone(),
        }
    }

    /// A GitHub-flavoured Markdown table, preceded by the title in bold if there is
    /// one. Numeric columns are right-aligned; `|` in text is escaped and line breaks
    /// become `<br>`.
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        if !self.title.is_empty() {
            let _ = writeln!(out, "**{}**\n", md_escape(&self.title));
        }
        let header: Vec<String> = self.columns.iter().map(|c| md_escape(c)).collect();
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let rule: Vec<&str> = (0..self.columns.len())
            .map(|j| {
                if self.numeric_column(j) {
                    "---:"
                } else {
                    "---"
                }
            })
            .collect();
        let _ = writeln!(out, "| {} |", rule.join(" | "));
        for row in &self.rows {
            let cells: Vec<String> = row
                .iter()
                .map(|c| md_escape(&self.display_cell(c)))
                .collect();
            let _ = writeln!(out, "| {} |", cells.join(" | "));
        }
        out
    }

    /// CSV per RFC 4180: a header line of column names, one line per row, CRLF line
    /// ends; fields containing a comma, a double quote, CR, LF or leading/trailing
    /// spaces are quoted, with quotes doubled. Numbers are written in full precision
    /// (shortest round-trip form); NaN and infinities as `NaN`, `inf`, `-inf`. The
    /// title is not part of the CSV.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let header: Vec<String> = self.columns.iter().map(|c| csv_field(c)).collect();
        out.push_str(&header.join(","));
        out.push_str("\r\n");
        for row in &self.rows {
            let fields: Vec<String> = row
                .iter()
                .map(|c| match c {
                    Cell::Number(v) => format_round_trip(*v),
                    Cell::Integer(i) => i.to_string(),
                    Cell::Text(s) => csv_field(s),
                })
                .collect();
            out.push_str(&fields.join(","));
            out.push_str("\r\n");
        }
        out
    }

    /// JSON: an array with one object per row, keyed by column name in column order,
    /// one object per line. Numbers are JSON numbers (shortest round-trip form),
    /// non-finite numbers `null`, text JSON strings.
    pub fn to_json(&self) -> String {
        let keys: Vec<String> = self.columns.iter().map(|c| json_string(c)).collect();
        let mut out = String::from("[");
        for (i, row) in self.rows.iter().enumerate() {
            out.push_str(if i == 0 { "\n  {" } else { ",\n  {" });
            for (j, (k, c)) in keys.iter().zip(row).enumerate() {
                if j > 0 {
                    out.push_str(", ");
                }
                out.push_str(k);
                out.push_str(": ");
                match c {
                    Cell::Number(v) if v.is_finite() => out.push_str(&format_round_trip(*v)),
                    Cell::Number(_) => out.push_str("null"),
                    Cell::Integer(v) => out.push_str(&v.to_string()),
                    Cell::Text(s) => out.push_str(&json_string(s)),
                }
            }
            out.push('}');
        }
        out.push_str(if self.rows.is_empty() { "]\n" } else { "\n]\n" });
        out
    }
}

fn md_escape(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('|', "\\|")
        .replace("\r\n", "<br>")
        .replace(['\n', '\r'], "<br>")
}

fn csv_field(s: &str) -> String {
    let needs_quotes = s.contains([',', '"', '\r', '\n']) || s.starts_with(' ') || s.ends_with(' ');
    if needs_quotes {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn json_string(s: &str) -> String {
    // Serializing a &str cannot fail; fall back to an escaped-by-hand form anyway.
    serde_json::to_string(s).unwrap_or_else(|_| format!("\"{}\"", s.escape_default()))
}

/// `v` with `digits` significant digits, in the style of C's `%g`: fixed notation for
/// decimal exponents from -4 to `digits - 1`, scientific otherwise, trailing zeros
/// removed. NaN is `NaN`, infinities `inf` and `-inf`.
///
/// # Examples
///
/// ```
/// use agon_reports::format_significant;
/// assert_eq!(format_significant(3.14159265, 3), "3.14");
/// assert_eq!(format_significant(1.5e-7, 6), "1.5e-7");
/// assert_eq!(format_significant(1234567.0, 3), "1.23e6");
/// assert_eq!(format_significant(-0.0, 3), "0");
/// ```
pub fn format_significant(v: f64, digits: usize) -> String {
    if v.is_nan() {
        return "NaN".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let digits = digits.max(1);
    let sci = format!("{:.*e}", digits - 1, v);
    let (mantissa, exp) = sci.split_once('e').unwrap_or((sci.as_str(), "0"));
    let exp: i64 = exp.parse().unwrap_or(0);
    let max_fixed = i64::try_from(digits).unwrap_or(i64::MAX);
    if (-4..max_fixed).contains(&exp) {
        let decimals = usize::try_from(max_fixed - 1 - exp).unwrap_or(0);
        trim_zeros(&format!("{v:.decimals$}")).to_string()
    } else {
        format!("{}e{exp}", trim_zeros(mantissa))
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// The shortest text that parses back to exactly `v`: plain decimal for magnitudes in
/// `[1e-5, 1e16)` (and zero), scientific otherwise. NaN is `NaN`, infinities `inf` and
/// `-inf`.
pub(crate) fn format_round_trip(v: f64) -> String {
    if v.is_nan() {
        return "NaN".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let a = v.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
