//! The report's front page: `index.md` and a self-contained `index.html`.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::ReportError;
use crate::output::{write_atomic, ReportDir};
use crate::table::Table;

/// A figure of a section: an image file inside the report, and its caption.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Figure {
    /// Path of the image relative to the report directory, with `/` separators.
    pub file: String,
    /// Caption shown below the image.
    pub caption: String,
}

impl Figure {
    /// A figure.
    pub fn new(file: impl Into<String>, caption: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            caption: caption.into(),
        }
    }
}

/// One section of the index: a heading, paragraphs, figures and tables, in that order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// The section heading.
    pub heading: String,
    /// Plain-text paragraphs.
    pub paragraphs: Vec<String>,
    /// Figures.
    pub figures: Vec<Figure>,
    /// Tables.
    pub tables: Vec<Table>,
}

impl Section {
    /// An empty section.
    pub fn new(heading: impl Into<String>) -> Self {
        Self {
            heading: heading.into(),
            ..Self::default()
        }
    }

    /// Adds a paragraph.
    #[must_use]
    pub fn paragraph(mut self, text: impl Into<String>) -> Self {
        self.paragraphs.push(text.into());
        self
    }

    /// Adds a figure.
    #[must_use]
    pub fn figure(mut self, file: impl Into<String>, caption: impl Into<String>) -> Self {
        self.figures.push(Figure::new(file, caption));
        self
    }

    /// Adds a table.
    #[must_use]
    pub fn table(mut self, table: Table) -> Self {
        self.tables.push(table);
        self
    }
}

/// The index page of a report.
///
/// # Examples
///
/// ```
/// use agon_reports::{Cell, Index, Section, Table};
///
/// let gains = Table::from_rows("Gains", ["joint", "kp"], vec![vec![Cell::from("q1"), Cell::from(12.5)]])?;
/// let index = Index::new("Design report <draft>").section(
///     Section::new("Step response")
///         .paragraph("Overshoot stays below 5 %.")
///         .figure("step.png", "Joint angles")
///         .table(gains),
/// );
/// let html = index.to_html();
/// assert!(html.contains("<title>Design report &lt;draft&gt;</title>"));
/// assert!(html.contains("<img src=\"step.png\" alt=\"Joint angles\">"));
/// assert!(index.to_markdown().contains("![Joint angles](step.png)"));
/// # Ok::<(), agon_reports::ReportError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Index {
    /// The page title.
    pub title: String,
    /// The sections, in order.
    pub sections: Vec<Section>,
}

const CSS: &str = "body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;\
color:#222;line-height:1.45}\
h1{border-bottom:2px solid #ccc;padding-bottom:.2em}\
h2{border-bottom:1px solid #ddd;padding-bottom:.1em;margin-top:2em}\
figure{margin:1.5em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}\
figcaption{color:#555;font-size:.95em}\
table{border-collapse:collapse;margin:1em 0}\
caption{font-weight:bold;text-align:left;padding-bottom:.3em}\
th,td{border:1px solid #ccc;padding:.25em .6em}th{background:#f3f3f3}\
td.num{text-align:right;font-variant-numeric:tabular-nums}";

impl Index {
    /// An index with no sections.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            sections: Vec::new(),
        }
    }

    /// Adds a section.
    #[must_use]
    pub fn section(mut self, section: Section) -> Self {
        self.sections.push(section);
        self
    }

    /// The Markdown page: `# title`, one `## heading` per section, paragraphs as
    /// they are, figures as images with the caption in italics, tables as
    /// [`Table::to_markdown`].
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "# {}", one_line(&self.title));
        for s in &self.sections {
            let _ = writeln!(out, "\n## {}", one_line(&s.heading));
            for p in &s.paragraphs {
                let _ = writeln!(out, "\n{p}");
            }
            for f in &s.figures {
                let caption = md_inline(&f.caption);
                let _ = writeln!(out, "\n![{caption}]({})", url_path(&f.file));
                if !caption.is_empty() {
                    let _ = writeln!(out, "\n*{caption}*");
                }
            }
            for t in &s.tables {
                let _ = write!(out, "\n{}", t.to_markdown());
            }
        }
        out
    }

    /// The HTML page: self-contained (inline CSS, no scripts or external resources),
    /// images referenced by their relative paths, every text HTML-escaped.
    pub fn to_html(&self) -> String {
        let mut out = String::new();
        let title = html_escape(&self.title);
        let _ = write!(
            out,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{title}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{title}</h1>\n"
        );
        for s in &self.sections {
            let _ = writeln!(out, "<section>\n<h2>{}</h2>", html_escape(&s.heading));
            for p in &s.paragraphs {
                let _ = writeln!(out, "<p>{}</p>", html_escape(p));
            }
            for f in &s.figures {
                let caption = html_escape(&f.caption);
                let _ = writeln!(
                    out,
                    "<figure>\n<img src=\"{}\" alt=\"{caption}\">\n<figcaption>{caption}</figcaption>\n</figure>",
                    html_escape(&url_path(&f.file))
                );
            }
            for t in &s.tables {
                table_html(&mut out, t);
            }
            out.push_str("</section>\n");
        }
        out.push_str("</body>\n</html>\n");
        out
    }

    /// Writes `index.md` and `index.html` into a report being staged.
    ///
    /// # Errors
    ///
    /// [`ReportError::Io`] if writing fails.
    pub fn write_to(&self, dir: &ReportDir) -> Result<(), ReportError> {
        dir.write("index.md", self.to_markdown().as_bytes())?;
        dir.write("index.html", self.to_html().as_bytes())?;
        Ok(())
    }

    /// Writes `index.md` and `index.html` into an existing directory, each atomically.
    ///
    /// # Errors
    ///
    /// [`ReportError::Io`] if writing fails.
    pub fn write_into(&self, dir: impl AsRef<Path>) -> Result<(), ReportError> {
        let dir = dir.as_ref();
        write_atomic(dir.join("index.md"), self.to_markdown().as_bytes())?;
        write_atomic(dir.join("index.html"), self.to_html().as_bytes())
    }
}

fn table_html(out: &mut String, t: &Table) {
    out.push_str("<table>\n");
    if !t.title().is_empty() {
        let _ = writeln!(out, "<caption>{}</caption>", html_escape(t.title()));
    }
    out.push_str("<thead><tr>");
    for c in t.columns() {
        let _ = write!(out, "<th>{}</th>", html_escape(c));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in t.rows() {
        out.push_str("<tr>");
        for c in row {
            let class = if c.is_numeric() { " class=\"num\"" } else { "" };
            let _ = write!(out, "<td{class}>{}</td>", html_escape(&t.display_cell(c)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
}

/// Escapes `&`, `<`, `>`, `"` and `'` for use in HTML text and attribute values.
pub fn html_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A relative file path as a URL path: unreserved characters and `/` kept, the rest
/// percent-encoded (so spaces and parentheses survive Markdown and HTML).
fn url_path(file: &str) -> String {
    let mut out = String::with_capacity(file.len());
    for b in file.bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.' | b'~' | b'/') {
            out.push(char::from(b));
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

fn one_line(s: &str) -> String {
    s.replace(['\r', '\n'], " ")
}

/// Text safe inside Markdown image brackets and emphasis.
fn md_inline(s: &str) -> String {
    one_line(s)
        .replace('\\', "\\\\")
        .replace('[', "\\[")
        .replace(']', "\\]")
        .replace('*', "\\*")
}
