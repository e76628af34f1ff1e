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
td.num{text-align:right;font-variant-numeric:tabular-nums}\
p.broken{color:#a00;font-weight:bold}";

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

    /// The HTML page: self-contained (inline CSS and one inline script, no external
    /// resources), images referenced by their relative paths with `alt` = caption,
    /// every text HTML-escaped. Without the image files at hand the `<img>` tags carry
    /// no `width`/`height`; [`Index::to_html_in`] (used by [`Index::write_to`] and
    /// [`Index::write_into`]) adds them from the PNGs.
    pub fn to_html(&self) -> String {
        self.html(&[])
    }

    /// As [`Index::to_html`], with every `<img>` given `width` and `height` equal to
    /// the pixel size of its PNG under `dir`, read from the file's IHDR chunk (the
    /// file is the one source of truth for its size; PNG 1.2 spec, sec. 11.2.2: the
    /// 8-byte signature, then IHDR's length, type, width and height as big-endian
    /// u32s).
    ///
    /// # Errors
    ///
    /// [`ReportError::Io`] if a figure's file cannot be read;
    /// [`ReportError::InvalidInput`] if it is not a PNG (an index must not reference
    /// an image that is not there).
    pub fn to_html_in(&self, dir: impl AsRef<Path>) -> Result<String, ReportError> {
        let dir = dir.as_ref();
        let mut sizes = Vec::new();
        for f in self.sections.iter().flat_map(|s| &s.figures) {
            sizes.push(png_size(&dir.join(&f.file))?);
        }
        Ok(self.html(&sizes))
    }

    /// The page; `sizes[k]` is the pixel size of the k-th figure (all sections, in
    /// order), none when `sizes` is shorter.
    fn html(&self, sizes: &[(u32, u32)]) -> String {
        let mut out = String::new();
        let title = html_escape(&self.title);
        let mut k = 0;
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
                let dims = sizes
                    .get(k)
                    .map(|(w, h)| format!(" width=\"{w}\" height=\"{h}\""))
                    .unwrap_or_default();
                let _ = writeln!(
                    out,
                    "<figure>\n<img src=\"{}\"{dims} alt=\"{caption}\">\n<figcaption>{caption}</figcaption>\n</figure>",
                    html_escape(&url_path(&f.file))
                );
                k += 1;
            }
            for t in &s.tables {
                table_html(&mut out, t);
            }
            out.push_str("</section>\n");
        }
        let _ = writeln!(out, "<script>{IMAGE_CHECK}</script>");
        out.push_str("</body>\n</html>\n");
        out
    }

    /// Writes `index.md` and `index.html` into a report being staged, after its
    /// figures (their sizes go into the HTML, see [`Index::to_html_in`]).
    ///
    /// # Errors
    ///
    /// [`ReportError::Io`] if writing fails or a figure cannot be read;
    /// [`ReportError::InvalidInput`] if a figure is not a PNG.
    pub fn write_to(&self, dir: &ReportDir) -> Result<(), ReportError> {
        // Through `write_png_with`, whose errors name the user's path, not the staging one.
        dir.write_png_with("index.html", |path| {
            let html = self.to_html_in(path.parent().unwrap_or(Path::new(".")))?;
            std::fs::write(path, html).map_err(|e| ReportError::io(path, e))
        })?;
        dir.write("index.md", self.to_markdown().as_bytes())?;
        Ok(())
    }

    /// Writes `index.md` and `index.html` into an existing directory that holds the
    /// figures, each atomically.
    ///
    /// # Errors
    ///
    /// As [`Index::write_to`].
    pub fn write_into(&self, dir: impl AsRef<Path>) -> Result<(), ReportError> {
        let dir = dir.as_ref();
        let html = self.to_html_in(dir)?;
        write_atomic(dir.join("index.md"), self.to_markdown().as_bytes())?;
        write_atomic(dir.join("index.html"), html.as_bytes())
    }
}

/// The page's one script. After `load` it marks `<body>` with `data-images-ok="N/M"`
/// (N of the M images decoded: `complete && naturalWidth > 0`, the HTML standard's
/// "completely available" state) and `data-broken` (the broken ones' `src`, space
/// separated: the paths are percent-encoded, so they hold no space), and names them
/// in a paragraph at the top. It fetches nothing; without JavaScript the page is the
/// same but for these marks.
const IMAGE_CHECK: &str = "addEventListener(\"load\",function(){\
var im=document.images,bad=[],ok=0,i;\
for(i=0;i<im.length;i++){if(im[i].complete&&im[i].naturalWidth>0){ok++}else{bad.push(im[i].getAttribute(\"src\"))}}\
var b=document.body;b.setAttribute(\"data-images-ok\",ok+\"/\"+im.length);\
b.setAttribute(\"data-broken\",bad.join(\" \"));\
if(bad.length){var p=document.createElement(\"p\");p.className=\"broken\";\
p.textContent=bad.length+\" of \"+im.length+\" figures did not load: \"+bad.join(\", \");\
b.insertBefore(p,b.firstChild)}});";

/// The width and height of the PNG at `path`, from its IHDR chunk.
fn png_size(path: &Path) -> Result<(u32, u32), ReportError> {
    use std::io::Read as _;
    const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];
    let mut head = [0u8; 24];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::UnexpectedEof => ReportError::invalid(
                "figure",
                format!("{} is too short to be a PNG", path.display()),
            ),
            _ => ReportError::io(path, e),
        })?;
    let be = |i: usize| u32::from_be_bytes([head[i], head[i + 1], head[i + 2], head[i + 3]]);
    if head[..8] != SIGNATURE || &head[12..16] != b"IHDR" || be(8) != 13 {
        return Err(ReportError::invalid(
            "figure",
            format!(
                "{} is not a PNG (no PNG signature and IHDR chunk)",
                path.display()
            ),
        ));
    }
    let (w, h) = (be(16), be(20));
    if w == 0 || h == 0 {
        return Err(ReportError::invalid(
            "figure",
            format!("{} has a zero size ({w} x {h})", path.display()),
        ));
    }
    Ok((w, h))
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
