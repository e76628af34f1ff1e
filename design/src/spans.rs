//! Where each key of a design file is: the dotted path of every key and array
//! element (`plant.links[1].mass`), with the line of the key and the byte range of
//! its value, from the TOML parser's own spans (so `[[plant.links]]` entries,
//! inline tables and dotted keys are all located exactly).

use std::collections::HashMap;
use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// One located key: the line of the key (or array element) and its value's bytes.
#[derive(Debug, Clone)]
struct Located {
    line: usize,
    value: Range<usize>,
}

/// The key index of one design file's text.
#[derive(Debug, Clone, Default)]
pub(crate) struct KeyIndex {
    keys: HashMap<String, Located>,
}

/// 1-based line of byte offset `byte` in `text`.
pub(crate) fn line_of(text: &str, byte: usize) -> usize {
    text.as_bytes()[..byte.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

impl KeyIndex {
    /// Indexes `text`; a text that does not parse gives an empty index.
    pub(crate) fn new(text: &str) -> Self {
        let mut keys = HashMap::new();
        if let Ok(t) = DeTable::parse(text) {
            walk(text, "", t.get_ref(), &mut keys);
        }
        Self { keys }
    }

    /// Line of the key `path` (e.g. `plant.links[1].mass`), if it is written.
    pub(crate) fn line(&self, path: &str) -> Option<usize> {
        self.keys.get(path).map(|k| k.line)
    }

    /// Whether `path` is written in the file.
    #[cfg(test)]
    pub(crate) fn has(&self, path: &str) -> bool {
        self.keys.contains_key(path)
    }

    /// The most specific key whose value contains byte `at` (a parse or type
    /// error's position), with its line.
    pub(crate) fn key_at(&self, at: usize) -> Option<(&str, usize)> {
        self.keys
            .iter()
            .filter(|(_, k)| k.value.start <= at && at < k.value.end.max(k.value.start + 1))
            .min_by_key(|(p, k)| (k.value.end - k.value.start, std::cmp::Reverse(p.len())))
            .map(|(p, k)| (p.as_str(), k.line))
    }
}

fn walk(text: &str, prefix: &str, table: &DeTable<'_>, out: &mut HashMap<String, Located>) {
    for (k, v) in table.iter() {
        let path = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        out.insert(
            path.clone(),
            Located {
                line: line_of(text, k.span().start),
                value: v.span(),
            },
        );
        match v.get_ref() {
            DeValue::Table(t) => walk(text, &path, t, out),
            DeValue::Array(a) => {
                for (i, e) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    out.insert(
                        p.clone(),
                        Located {
                            line: line_of(text, e.span().start),
                            value: e.span(),
                        },
                    );
                    if let DeValue::Table(t) = e.get_ref() {
                        walk(text, &p, t, out);
                    }
                }
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_of_tables_entries_have_their_own_lines() {
        let text = "[plant]\nkind = \"chain\"\n\n[[plant.links]]\njoint = \"revolute\"\nmass = 1.0\n\n[[plant.links]]\njoint = \"revolute\"\nmass = -1.0\n";
        let ix = KeyIndex::new(text);
        assert_eq!(ix.line("plant.kind"), Some(2));
        assert_eq!(ix.line("plant.links[0].mass"), Some(6));
        assert_eq!(ix.line("plant.links[1].mass"), Some(10));
        assert!(!ix.has("plant.links[2]"));
    }

    #[test]
    fn key_at_finds_the_innermost_value() {
        let text = "[plant]\npassage_points = [[1.0, 2.0], [3.0, \"x\"]]\n";
        let ix = KeyIndex::new(text);
        let at = text.find("\"x\"").unwrap_or(0);
        assert_eq!(ix.key_at(at), Some(("plant.passage_points[1]", 2)));
    }
}
