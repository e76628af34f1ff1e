//! Every table of a report also as files: `tables/<slug>.csv` and `tables/<slug>.json`.

use crate::error::ReportError;
use crate::index::Section;
use crate::output::ReportDir;

/// Longest slug (bytes) before it is cut at a word boundary.
const MAX_SLUG: usize = 40;

/// The file-name slug of a table title: lower-case ASCII letters and digits, every
/// other run of characters one `-`, none at either end, cut after at most 40
/// characters at a `-`; `table` for an empty one.
///
/// # Examples
///
/// ```
/// assert_eq!(agon_reports::table_slug("Paper vs ours"), "paper-vs-ours");
/// assert_eq!(agon_reports::table_slug("Summary: step"), "summary-step");
/// assert_eq!(agon_reports::table_slug("Checked properties (worst sample)"), "checked-properties");
/// assert_eq!(agon_reports::table_slug("  "), "table");
/// ```
pub fn table_slug(title: &str) -> String {
    // A parenthesized explanation is not part of the name.
    let name = title.split('(').next().unwrap_or(title);
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('-') {
            out.push('-');
        }
    }
    // Long titles (a table's explanation in parentheses) keep their first words.
    if out.len() > MAX_SLUG {
        let cut = out[..MAX_SLUG].rfind('-').unwrap_or(MAX_SLUG);
        out.truncate(cut);
    }
    while out.ends_with('-') {
        out.pop();
    }
    if out.is_empty() {
        out.push_str("table");
    }
    out
}

/// Writes every table of `sections` as `tables/<slug>.csv` ([`Table::to_csv`](crate::Table::to_csv))
/// and `tables/<slug>.json` ([`Table::to_json`](crate::Table::to_json)), the slug from its
/// title ([`table_slug`]; a repeated slug gets `-2`, `-3`, ... in the order of the
/// sections), and adds to each section with tables a paragraph naming its files.
/// Returns the file names written (CSV and JSON of each table, in order).
///
/// # Errors
/// [`ReportError::Io`] if a file cannot be written.
pub fn write_section_tables(
    dir: &ReportDir,
    sections: &mut [Section],
) -> Result<Vec<String>, ReportError> {
    let mut used: Vec<String> = Vec::new();
    let mut written = Vec::new();
    for s in sections.iter_mut() {
        let mut names = Vec::new();
        for t in &s.tables {
            let base = table_slug(t.title());
            let mut slug = base.clone();
            let mut k = 2;
            while used.contains(&slug) {
                slug = format!("{base}-{k}");
                k += 1;
            }
            used.push(slug.clone());
            let (csv, json) = (format!("tables/{slug}.csv"), format!("tables/{slug}.json"));
            dir.write(&csv, t.to_csv().as_bytes())?;
            dir.write(&json, t.to_json().as_bytes())?;
            names.push(format!("\"{}\": {csv}, {json}", t.title()));
            written.push(csv);
            written.push(json);
        }
        if !names.is_empty() {
            s.paragraphs.push(format!(
                "Tables as CSV and JSON files: {}.",
                names.join("; ")
            ));
        }
    }
    Ok(written)
}
