//! Checking a written report folder as a reviewer receives it: every figure that
//! `index.html` references exists, decodes as a PNG of the size its `<img>` states and
//! is not blank; every table file (CSV, JSON) parses; and helpers to read the tables
//! back as numbers, so a test can compare them with what the library computes.
//!
//! Every check collects all its problems instead of stopping at the first, so one run
//! of a test names every broken figure and table.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The smallest luma variance (8-bit luma, squared) of a figure that is not blank.
///
/// Calibration (the unit test `threshold_separates_blank_and_one_line_from_a_plot`
/// checks the synthetic cases): a white image has variance 0; a white image of height
/// `H` crossed by one black 1-pixel line has `255^2 (1/H)(1 - 1/H)`: 162 at
/// `H = 400`, 81 at `H = 800`. The default report's sparsest figure, `path.png`
/// (900 x 800: a circle and a diamond on a light grid), measures 457, its others 727
/// to 4 473, and the decentralized report's 665 to 1 147 (measured 2026-12-20 with
/// `tests/tests/report_files.rs`, which prints them). 200 rejects a lone line on any
/// image at least 330 pixels high and passes the sparsest real figure by a factor 2.3.
pub const BLANK_VARIANCE: f64 = 200.0;

/// The smallest fraction of "ink" pixels (luma more than [`INK_CONTRAST`] from the
/// image's most common luma, its background) of a figure that is not blank.
///
/// Better separated than the variance: a lone 1-pixel line is `1/H` (0.25 % at
/// `H = 400`), the default report's sparsest figure 2.6 % and its others 3.9 % to
/// 60 % (same measurement as [`BLANK_VARIANCE`]). 1 % sits a factor 2.5 or more from
/// both.
pub const MIN_INK_FRACTION: f64 = 0.01;

/// How far (8-bit luma) from the background a pixel must be to count as ink: the
/// report's light grid lines (luma about 235 on 255) do not, axis text and curves do.
pub const INK_CONTRAST: f64 = 32.0;

/// An `<img>` tag of a page.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImgTag {
    /// `src`, HTML entities decoded, not percent-decoded.
    pub src: String,
    /// `alt`, HTML entities decoded.
    pub alt: Option<String>,
    /// `width` in pixels, if given as a plain integer.
    pub width: Option<u32>,
    /// `height` in pixels, if given as a plain integer.
    pub height: Option<u32>,
    /// All attributes, entities decoded.
    pub attrs: BTreeMap<String, String>,
}

/// Decodes the five entities [`agon_reports`]' `html_escape` writes and numeric ones.
pub fn html_unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(i) = rest.find('&') {
        out.push_str(&rest[..i]);
        rest = &rest[i..];
        let end = rest.find(';').filter(|&e| e <= 10);
        let decoded = end.and_then(|e| {
            let name = &rest[1..e];
            let c = match name {
                "amp" => Some('&'),
                "lt" => Some('<'),
                "gt" => Some('>'),
                "quot" => Some('"'),
                "apos" => Some('\''),
                _ => name
                    .strip_prefix("#x")
                    .or_else(|| name.strip_prefix("#X"))
                    .and_then(|h| u32::from_str_radix(h, 16).ok())
                    .or_else(|| name.strip_prefix('#').and_then(|d| d.parse().ok()))
                    .and_then(char::from_u32),
            };
            c.map(|c| (c, e))
        });
        match decoded {
            Some((c, e)) => {
                out.push(c);
                rest = &rest[e + 1..];
            }
            None => {
                out.push('&');
                rest = &rest[1..];
            }
        }
    }
    out.push_str(rest);
    out
}

/// Percent-decodes a relative URL path (`%20` to a space); invalid escapes stay.
pub fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| char::from(c).to_digit(16);
        if b[i] == b'%' && i + 2 < b.len() {
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push(u8::try_from(h * 16 + l).unwrap_or(b'?'));
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The attributes of one tag's inside (`img src="a" alt='b' hidden`), names
/// lower-cased, values entity-decoded; `None` if a quoted value is not closed.
fn parse_attrs(inside: &str) -> Option<BTreeMap<String, String>> {
    let mut attrs = BTreeMap::new();
    let mut rest = inside.trim_start();
    while !rest.is_empty() {
        let name_end = rest
            .find(|c: char| c.is_whitespace() || c == '=' || c == '/')
            .unwrap_or(rest.len());
        let name = rest[..name_end].to_ascii_lowercase();
        rest = rest[name_end..].trim_start();
        let mut value = String::new();
        if let Some(after) = rest.strip_prefix('=') {
            let after = after.trim_start();
            if let Some(q) = after.chars().next().filter(|&c| c == '"' || c == '\'') {
                let body = &after[1..];
                let close = body.find(q)?;
                value = html_unescape(&body[..close]);
                rest = &body[close + 1..];
            } else {
                let end = after.find(char::is_whitespace).unwrap_or(after.len());
                value = html_unescape(&after[..end]);
                rest = &after[end..];
            }
        } else if rest.starts_with('/') {
            rest = &rest[1..];
        }
        if !name.is_empty() {
            attrs.insert(name, value);
        }
        rest = rest.trim_start();
    }
    Some(attrs)
}

/// Every `<img ...>` tag of `html`, in order (case-insensitive; inside comments too,
/// which the report does not write). An unterminated tag is an error.
///
/// # Errors
///
/// A message naming the byte offset of a tag that does not close.
pub fn img_tags(html: &str) -> Result<Vec<ImgTag>, String> {
    let lower = html.to_ascii_lowercase();
    let mut tags = Vec::new();
    let mut from = 0;
    while let Some(i) = lower[from..].find("<img") {
        let start = from + i;
        let after = start + 4;
        // `<imgx` is another element.
        if !lower[after..].starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/') {
            from = after;
            continue;
        }
        let end = html[after..]
            .find('>')
            .map(|e| after + e)
            .ok_or_else(|| format!("<img> at byte {start} is not closed"))?;
        let attrs = parse_attrs(&html[after..end])
            .ok_or_else(|| format!("<img> at byte {start} has an unclosed quote"))?;
        let px = |k: &str| attrs.get(k).and_then(|v| v.parse::<u32>().ok());
        tags.push(ImgTag {
            src: attrs.get("src").cloned().unwrap_or_default(),
            alt: attrs.get("alt").cloned(),
            width: px("width"),
            height: px("height"),
            attrs,
        });
        from = end + 1;
    }
    Ok(tags)
}

/// The targets of the Markdown images `![caption](target)` of `md`, in order.
pub fn md_images(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = md;
    while let Some(i) = rest.find("![") {
        rest = &rest[i + 2..];
        // The caption may hold escaped brackets (`\]`).
        let mut close = None;
        let mut prev = ' ';
        for (k, c) in rest.char_indices() {
            if c == ']' && prev != '\\' {
                close = Some(k);
                break;
            }
            prev = c;
        }
        let Some(k) = close else { break };
        rest = &rest[k + 1..];
        if let Some(target) = rest.strip_prefix('(') {
            if let Some(e) = target.find(')') {
                out.push(target[..e].to_owned());
                rest = &target[e + 1..];
            }
        }
    }
    out
}

/// The value of attribute `name` of the first `<tag ...>` in `html` (e.g. `body`).
pub fn tag_attr(html: &str, tag: &str, name: &str) -> Option<String> {
    let lower = html.to_ascii_lowercase();
    let open = format!("<{}", tag.to_ascii_lowercase());
    let mut from = 0;
    while let Some(i) = lower[from..].find(&open) {
        let after = from + i + open.len();
        if lower[after..].starts_with(|c: char| c.is_whitespace() || c == '>') {
            let end = after + html[after..].find('>')?;
            return parse_attrs(&html[after..end])?.get(name).cloned();
        }
        from = after;
    }
    None
}

/// A decoded PNG, as 8-bit luma composited over white.
#[derive(Debug, Clone, PartialEq)]
pub struct Png {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major luma, `0.299 R + 0.587 G + 0.114 B` (ITU-R BT.601), alpha
    /// composited over white.
    pub luma: Vec<f64>,
}

impl Png {
    /// Decodes a PNG file (any bit depth and colour type: palettes expanded, 16-bit
    /// stripped to 8).
    ///
    /// # Errors
    ///
    /// The file cannot be read or is not a valid PNG (the decoder's message).
    pub fn read(path: &Path) -> Result<Self, String> {
        let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::decode(std::io::BufReader::new(file)).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Decodes PNG bytes from `r`.
    ///
    /// # Errors
    ///
    /// The decoder's message.
    pub fn decode<R: std::io::Read>(r: R) -> Result<Self, String> {
        let mut decoder = png::Decoder::new(r);
        decoder.set_transformations(png::Transformations::normalize_to_color8());
        let mut reader = decoder
            .read_info()
            .map_err(|e| format!("not a valid PNG: {e}"))?;
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| format!("not a valid PNG: {e}"))?;
        let bytes = &buf[..info.buffer_size()];
        let channels = match info.color_type {
            png::ColorType::Grayscale => 1,
            png::ColorType::GrayscaleAlpha => 2,
            png::ColorType::Rgb => 3,
            png::ColorType::Rgba => 4,
            png::ColorType::Indexed => return Err("palette not expanded".into()),
        };
        let luma = bytes
            .chunks_exact(channels)
            .map(|p| {
                let f = |i: usize| f64::from(p[i]);
                let (y, a) = match channels {
                    1 => (f(0), 255.0),
                    2 => (f(0), f(1)),
                    3 => (0.299 * f(0) + 0.587 * f(1) + 0.114 * f(2), 255.0),
                    _ => (0.299 * f(0) + 0.587 * f(1) + 0.114 * f(2), f(3)),
                };
                (y * a + 255.0 * (255.0 - a)) / 255.0
            })
            .collect::<Vec<f64>>();
        let n = usize::try_from(u64::from(info.width) * u64::from(info.height))
            .map_err(|_| "image too large".to_string())?;
        if luma.len() != n {
            return Err(format!(
                "decoded {} pixels for {} x {}",
                luma.len(),
                info.width,
                info.height
            ));
        }
        Ok(Self {
            width: info.width,
            height: info.height,
            luma,
        })
    }

    /// Population variance of the luma (0 for a uniform image).
    pub fn variance(&self) -> f64 {
        variance(&self.luma)
    }

    /// The fraction of pixels whose luma is more than [`INK_CONTRAST`] from the most
    /// common luma (rounded to an integer): what is drawn on the background.
    pub fn ink_fraction(&self) -> f64 {
        if self.luma.is_empty() {
            return 0.0;
        }
        let mut hist = [0usize; 256];
        for &y in &self.luma {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let k = y.round().clamp(0.0, 255.0) as usize;
            hist[k] += 1;
        }
        let mode = (0..256).max_by_key(|&k| hist[k]).unwrap_or(255);
        #[allow(clippy::cast_precision_loss)]
        let mode = mode as f64;
        let ink = self
            .luma
            .iter()
            .filter(|&&y| (y - mode).abs() > INK_CONTRAST)
            .count();
        #[allow(clippy::cast_precision_loss)]
        let f = ink as f64 / self.luma.len() as f64;
        f
    }

    /// Why the image is blank, if it is: luma variance below [`BLANK_VARIANCE`] or
    /// ink below [`MIN_INK_FRACTION`].
    pub fn blank_reason(&self) -> Option<String> {
        let (var, ink) = (self.variance(), self.ink_fraction());
        if var < BLANK_VARIANCE || ink < MIN_INK_FRACTION {
            Some(format!(
                "blank: luma variance {var:.1} (at least {BLANK_VARIANCE} needed), ink {:.2} % \
                 (at least {} % needed)",
                100.0 * ink,
                100.0 * MIN_INK_FRACTION
            ))
        } else {
            None
        }
    }

    /// Whether the image is blank (see [`Png::blank_reason`]).
    pub fn is_blank(&self) -> bool {
        self.blank_reason().is_some()
    }
}

/// Population variance of `v` (two-pass; 0 for an empty slice).
pub fn variance(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    #[allow(clippy::cast_precision_loss)]
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n
}

/// One checked figure.
#[derive(Debug, Clone)]
pub struct CheckedFigure {
    /// Its tag.
    pub tag: ImgTag,
    /// Its file.
    pub path: PathBuf,
    /// Its luma variance.
    pub variance: f64,
    /// Its ink fraction.
    pub ink: f64,
}

/// Checks every `<img>` of `dir/index.html`: a relative `src` inside the folder, an
/// `alt` text, `width` and `height` attributes, a file that exists and decodes as a
/// PNG of exactly that size, and not blank ([`Png::is_blank`]). Also that every PNG
/// in the folder is referenced (no figure missing from the page).
///
/// # Errors
///
/// Every problem found, one message each.
pub fn check_figures(dir: &Path) -> Result<Vec<CheckedFigure>, Vec<String>> {
    let index = dir.join("index.html");
    let html =
        std::fs::read_to_string(&index).map_err(|e| vec![format!("{}: {e}", index.display())])?;
    let tags = img_tags(&html).map_err(|e| vec![e])?;
    let mut problems = Vec::new();
    let mut checked = Vec::new();
    let referenced: Vec<PathBuf> = tags
        .iter()
        .map(|t| dir.join(percent_decode(&t.src)))
        .collect();
    if tags.is_empty() {
        problems.push(format!("{} has no <img>", index.display()));
    }
    for tag in tags {
        let src = &tag.src;
        let rel = percent_decode(src);
        let outside = rel.is_empty()
            || rel.contains(':')
            || rel.starts_with('/')
            || rel.split('/').any(|c| c == "..");
        if outside {
            problems.push(format!(
                "<img src={src:?}>: not a relative path inside the report"
            ));
            continue;
        }
        if !matches!(tag.alt.as_deref(), Some(a) if !a.is_empty()) {
            problems.push(format!("<img src={src:?}>: no alt text"));
        }
        let path = dir.join(&rel);
        let png = match Png::read(&path) {
            Ok(p) => p,
            Err(e) => {
                problems.push(format!("<img src={src:?}>: {e}"));
                continue;
            }
        };
        match (tag.width, tag.height) {
            (Some(w), Some(h)) if (w, h) == (png.width, png.height) => {}
            (w, h) => problems.push(format!(
                "<img src={src:?}>: states width {w:?}, height {h:?}; the PNG is {} x {}",
                png.width, png.height
            )),
        }
        if let Some(why) = png.blank_reason() {
            problems.push(format!("<img src={src:?}>: {why}"));
        }
        checked.push(CheckedFigure {
            tag,
            path,
            variance: png.variance(),
            ink: png.ink_fraction(),
        });
    }
    for png in files_with_ext(dir, "png") {
        if !referenced.contains(&png) {
            problems.push(format!("{} is not referenced by index.html", png.display()));
        }
    }
    if problems.is_empty() {
        Ok(checked)
    } else {
        Err(problems)
    }
}

/// Every file under `dir` (recursively, sorted) whose name ends in `.ext`, skipping
/// hidden entries (staging and backup folders).
pub fn files_with_ext(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name();
            let name = name.to_string_lossy();
            if name.starts_with('.') {
                continue;
            }
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// A CSV table: header and rows of fields.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Csv {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    /// Parses RFC 4180 CSV (CRLF or LF line ends, quoted fields with doubled quotes);
    /// every row must have as many fields as the header, which must be non-empty with
    /// unique, non-empty names.
    ///
    /// # Errors
    ///
    /// The first malformed line, by number.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut records: Vec<(usize, Vec<String>)> = Vec::new();
        let mut field = String::new();
        let mut record = Vec::new();
        let mut line = 1;
        let mut start_line = 1;
        let mut chars = text.chars().peekable();
        let mut quoted = false;
        let mut at_field_start = true;
        while let Some(c) = chars.next() {
            if quoted {
                match c {
                    '"' if chars.peek() == Some(&'"') => {
                        chars.next();
                        field.push('"');
                    }
                    '"' => {
                        quoted = false;
                        if !matches!(chars.peek(), None | Some(',' | '\r' | '\n')) {
                            return Err(format!("line {line}: text after a closing quote"));
                        }
                    }
                    '\n' => {
                        line += 1;
                        field.push(c);
                    }
                    _ => field.push(c),
                }
                continue;
            }
            match c {
                '"' if at_field_start => {
                    quoted = true;
                    at_field_start = false;
                }
                '"' => return Err(format!("line {line}: a quote inside an unquoted field")),
                ',' => {
                    record.push(std::mem::take(&mut field));
                    at_field_start = true;
                }
                '\r' if chars.peek() == Some(&'\n') => {}
                '\n' => {
                    record.push(std::mem::take(&mut field));
                    records.push((start_line, std::mem::take(&mut record)));
                    line += 1;
                    start_line = line;
                    at_field_start = true;
                }
                _ => {
                    field.push(c);
                    at_field_start = false;
                }
            }
        }
        if quoted {
            return Err(format!("line {start_line}: a quoted field is not closed"));
        }
        if !field.is_empty() || !record.is_empty() {
            record.push(field);
            records.push((start_line, record));
        }
        let mut it = records.into_iter();
        let (_, header) = it.next().ok_or("empty file: no header")?;
        if header.iter().any(String::is_empty) {
            return Err("line 1: an empty column name".into());
        }
        for (i, h) in header.iter().enumerate() {
            if header[..i].contains(h) {
                return Err(format!("line 1: column {h:?} twice"));
            }
        }
        let mut rows = Vec::new();
        for (n, r) in it {
            if r.len() != header.len() {
                return Err(format!(
                    "line {n}: {} fields, the header has {}",
                    r.len(),
                    header.len()
                ));
            }
            rows.push(r);
        }
        Ok(Self { header, rows })
    }

    /// Reads and parses a CSV file.
    ///
    /// # Errors
    ///
    /// As [`Csv::parse`], or the read error; the message names the file.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// A column as numbers (`NaN`, `inf`, `-inf` and an empty field as NaN / the
    /// infinities / NaN).
    ///
    /// # Errors
    ///
    /// No such column, or a field that is not a number.
    pub fn numbers(&self, column: &str) -> Result<Vec<f64>, String> {
        let k = self
            .header
            .iter()
            .position(|h| h == column)
            .ok_or_else(|| format!("no column {column:?} (columns: {})", self.header.join(", ")))?;
        self.rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                parse_number(&r[k]).ok_or_else(|| {
                    format!(
                        "row {}, column {column:?}: {:?} is not a number",
                        i + 1,
                        r[k]
                    )
                })
            })
            .collect()
    }
}

/// A CSV number as agon writes them (Rust's `{}` of an `f64`, `NaN`, `inf`, `-inf`).
pub fn parse_number(s: &str) -> Option<f64> {
    match s.trim() {
        "" | "NaN" | "nan" => Some(f64::NAN),
        t => t.parse().ok(),
    }
}

/// Parses every `.csv` and `.json` file under `dir` (recursively): CSV per
/// [`Csv::parse`] with at least one row, JSON as one JSON value. Returns how many of
/// each it read.
///
/// # Errors
///
/// Every file that does not parse, one message each.
pub fn check_tables(dir: &Path) -> Result<(usize, usize), Vec<String>> {
    let mut problems = Vec::new();
    let csv = files_with_ext(dir, "csv");
    let json = files_with_ext(dir, "json");
    for p in &csv {
        match Csv::read(p) {
            Ok(t) if t.rows.is_empty() => problems.push(format!("{}: no rows", p.display())),
            Ok(_) => {}
            Err(e) => problems.push(e),
        }
    }
    for p in &json {
        if let Err(e) = read_json(p) {
            problems.push(e);
        }
    }
    if problems.is_empty() {
        Ok((csv.len(), json.len()))
    } else {
        Err(problems)
    }
}

/// Reads a JSON file.
///
/// # Errors
///
/// The read or parse error, naming the file.
pub fn read_json(path: &Path) -> Result<serde_json::Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: not JSON: {e}", path.display()))
}

/// A report's table file `name`: `dir/name`, or `dir/tables/name` if only that exists.
pub fn table_file(dir: &Path, name: &str) -> PathBuf {
    let top = dir.join(name);
    let nested = dir.join("tables").join(name);
    if !top.exists() && nested.exists() {
        nested
    } else {
        top
    }
}

/// Copies the folder `from` (files and subfolders) to `to`: a report to damage in a
/// test.
///
/// # Panics
///
/// On any I/O error (a test helper).
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if src.is_dir() {
            copy_dir(&src, &dst);
        } else {
            std::fs::copy(&src, &dst).unwrap();
        }
    }
}

/// A file of the agon repository, by its path from the workspace root.
pub fn workspace_file(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

/// Runs `agon report --out out args...` in a fresh scratch folder `tag/name` and returns
/// the report folder.
///
/// # Panics
/// When the exit code is not one of `codes` (the message carries agon's stderr).
pub fn run_report(tag: &str, name: &str, args: &[&str], codes: &[i32]) -> PathBuf {
    let cwd = crate::cli::scratch(tag, name);
    let mut all = vec!["report".to_string(), "--out".into(), "out".into()];
    all.extend(args.iter().map(|s| (*s).to_string()));
    let run = crate::cli::run_in(&cwd, &all, None);
    assert!(
        run.status.code().is_some_and(|c| codes.contains(&c)),
        "agon {} exited {:?} (expected one of {codes:?}): {}",
        all.join(" "),
        run.status.code(),
        String::from_utf8_lossy(&run.stderr)
    );
    cwd.join("out")
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

    use super::*;

    fn encode(width: u32, height: u32, rgb: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, width, height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().unwrap();
            w.write_image_data(rgb).unwrap();
        }
        out
    }

    fn white(width: u32, height: u32) -> Vec<u8> {
        vec![255; (width * height * 3) as usize]
    }

    #[test]
    fn threshold_separates_blank_and_one_line_from_a_plot() {
        let (w, h) = (600, 400);
        let blank = Png::decode(&encode(w, h, &white(w, h))[..]).unwrap();
        assert_eq!((blank.width, blank.height), (w, h));
        assert_eq!(blank.variance(), 0.0);
        assert!(blank.is_blank());
        // One black row: variance 255^2 (1/H)(1 - 1/H) = 162.2 at H = 400.
        let mut one = white(w, h);
        for x in 0..w as usize {
            one[(200 * w as usize + x) * 3..][..3].fill(0);
        }
        let one = Png::decode(&encode(w, h, &one)[..]).unwrap();
        let want = 255.0_f64.powi(2) * (1.0 / 400.0) * (1.0 - 1.0 / 400.0);
        assert!((one.variance() - want).abs() < 1e-6, "{}", one.variance());
        assert!((one.ink_fraction() - 1.0 / 400.0).abs() < 1e-12);
        assert!(one.is_blank());
        // Forty lines: variance above the threshold, ink (10 %) too: not blank; the
        // ink test alone would not reject a page of text either.
        let mut many = white(w, h);
        for y in 0..40 {
            for x in 0..w as usize {
                many[((10 * y) * w as usize + x) * 3..][..3].fill(0);
            }
        }
        assert!(!Png::decode(&encode(w, h, &many)[..]).unwrap().is_blank());
        // A drawn plot: a frame, a grid of 10 lines each way, a sine curve 3 px
        // thick. Far fewer pixels than a report figure, still above the threshold.
        let mut plot = white(w, h);
        let mut set = |x: usize, y: usize| plot[(y * w as usize + x) * 3..][..3].fill(0);
        for k in 0..10 {
            for x in 0..w as usize {
                set(x, 20 + k * 36);
            }
            for y in 0..h as usize {
                set(30 + k * 60, y);
            }
        }
        for x in 0..w as usize {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let y = (200.0 + 150.0 * (x as f64 / 40.0).sin()) as usize;
            for d in 0..3 {
                set(x, y + d);
            }
        }
        let plot = Png::decode(&encode(w, h, &plot)[..]).unwrap();
        assert!(!plot.is_blank(), "{:?}", plot.blank_reason());
        // A dark background counts the same: ink is measured from the background.
        let inverted: Vec<f64> = plot.luma.iter().map(|y| 255.0 - y).collect();
        let inverted = Png {
            luma: inverted,
            ..plot.clone()
        };
        assert!((inverted.ink_fraction() - plot.ink_fraction()).abs() < 1e-12);
    }

    #[test]
    fn img_tags_and_entities() {
        let html =
            "<p>x</p><IMG src=\"a%20b.png\" width=\"3\" height='4' alt=\"A &lt;b&gt; &amp; c\">\
                    <imgx src=no><img src=c.png>";
        let tags = img_tags(html).unwrap();
        assert_eq!(tags.len(), 2);
        assert_eq!(tags[0].src, "a%20b.png");
        assert_eq!(percent_decode(&tags[0].src), "a b.png");
        assert_eq!((tags[0].width, tags[0].height), (Some(3), Some(4)));
        assert_eq!(tags[0].alt.as_deref(), Some("A <b> & c"));
        assert_eq!(
            (tags[1].src.as_str(), tags[1].alt.as_deref()),
            ("c.png", None)
        );
        assert!(img_tags("<img src=\"x").is_err());
        assert_eq!(
            tag_attr(
                "<body data-images-ok=\"3/3\" data-broken=\"\">",
                "body",
                "data-images-ok"
            )
            .as_deref(),
            Some("3/3")
        );
        assert_eq!(html_unescape("&#39;&#x41;&nope;&"), "'A&nope;&");
        assert_eq!(
            md_images("# T\n\n![a \\] b](x%20y.png)\n\n*a*\n![c](z.png) [link](no.md)"),
            ["x%20y.png", "z.png"]
        );
    }

    #[test]
    fn csv_rfc4180() {
        let t = Csv::parse("a,\"b, \"\"q\"\"\"\r\n1,\"x\r\ny\"\r\nNaN,-inf\r\n").unwrap();
        assert_eq!(t.header, ["a", "b, \"q\""]);
        assert_eq!(t.rows, [["1", "x\r\ny"], ["NaN", "-inf"]]);
        let a = t.numbers("a").unwrap();
        assert!(a[0] == 1.0 && a[1].is_nan());
        assert!(t.numbers("b").is_err());
        assert!(Csv::parse("a,b\n1\n").unwrap_err().contains("line 2"));
        assert!(Csv::parse("a,a\n").is_err());
        assert!(Csv::parse("a\n\"x\n").is_err());
        assert!(Csv::parse("a\nx\"y\n").is_err());
        // Without a final line end.
        assert_eq!(Csv::parse("a\n1").unwrap().rows, [["1"]]);
    }
}
