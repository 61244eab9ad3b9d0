//! Input diagnostics: every error in an aircraft file points at `file:line:column` and shows
//! the offending line, with a suggestion where one can be made.

use std::fmt;
use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// A problem in an input file, located in the source text.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// File name as given by the user.
    pub path: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// The source line, for display.
    pub source_line: String,
    /// Width of the underline (characters, at least 1).
    pub width: usize,
    /// A hint: the likely intended key, the valid range, ...
    pub help: Option<String>,
}

impl Diagnostic {
    /// Locate `span` (byte range) of `text` and build a diagnostic.
    pub fn at(
        path: &str,
        text: &str,
        span: Option<Range<usize>>,
        message: impl Into<String>,
    ) -> Self {
        let span = span.unwrap_or(0..0);
        let start = span.start.min(text.len());
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        let line = text[..start].matches('\n').count() + 1;
        let column = text[line_start..start].chars().count() + 1;
        let end = span.end.clamp(start, line_end);
        let width = text[start..end].chars().count().max(1);
        Diagnostic {
            path: path.to_string(),
            line,
            column,
            message: message.into(),
            source_line: text[line_start..line_end]
                .trim_end_matches('\r')
                .to_string(),
            width,
            help: None,
        }
    }

    /// Attach a hint.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let gutter = self.line.to_string().len();
        writeln!(f, "{}", self.message)?;
        writeln!(
            f,
            "{:gutter$}--> {}:{}:{}",
            "", self.path, self.line, self.column
        )?;
        writeln!(f, "{:gutter$} |", "")?;
        writeln!(f, "{} | {}", self.line, self.source_line)?;
        write!(
            f,
            "{:gutter$} | {}{}",
            "",
            " ".repeat(self.column - 1),
            "^".repeat(self.width)
        )?;
        if let Some(help) = &self.help {
            write!(f, "\n{:gutter$} = help: {help}", "")?;
        }
        Ok(())
    }
}

/// Byte span of the value at a key path (`["mass", "ixx"]`; a numeric key indexes an array,
/// `["control_law", "damper", "feedback", "1"]`) in a parsed document, or of the deepest
/// table on the path that exists.
pub fn span_of(doc: &DeTable<'_>, path: &[&str]) -> Option<Range<usize>> {
    let mut table = doc;
    let mut best = None;
    let mut i = 0;
    while i < path.len() {
        let (k, v) = table
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == path[i])?;
        best = Some(k.span());
        let mut v = v;
        while i + 1 < path.len() {
            let DeValue::Array(items) = v.get_ref() else {
                break;
            };
            match path[i + 1]
                .parse::<usize>()
                .ok()
                .and_then(|ix| items.get(ix))
            {
                Some(item) => {
                    v = item;
                    i += 1;
                }
                None => return Some(v.span()),
            }
        }
        if i + 1 == path.len() {
            return Some(v.span());
        }
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return best,
        }
        i += 1;
    }
    best
}

/// Byte span of the key itself (not its value) at a path.
pub fn key_span_of(doc: &DeTable<'_>, path: &[&str]) -> Option<Range<usize>> {
    let (last, parents) = path.split_last()?;
    let mut table = doc;
    for key in parents {
        let (_, v) = table.iter().find(|(k, _)| k.get_ref().as_ref() == *key)?;
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return None,
        }
    }
    table
        .iter()
        .find(|(k, _)| k.get_ref().as_ref() == *last)
        .map(|(k, _)| k.span())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_line_and_column() {
        let text = "a = 1\nbb = -3.0\n";
        let d = Diagnostic::at("f.toml", text, Some(11..15), "bad");
        assert_eq!((d.line, d.column, d.width), (2, 6, 4));
        assert_eq!(d.source_line, "bb = -3.0");
        let shown = d.to_string();
        assert!(shown.contains("--> f.toml:2:6"), "{shown}");
        assert!(shown.contains("2 | bb = -3.0"), "{shown}");
    }

    #[test]
    fn finds_spans_by_path() {
        let text = "[mass]\nixx = 5.0\n";
        let doc = DeTable::parse(text).unwrap();
        let span = span_of(doc.get_ref(), &["mass", "ixx"]).unwrap();
        assert_eq!(&text[span], "5.0");
        let key = key_span_of(doc.get_ref(), &["mass", "ixx"]).unwrap();
        assert_eq!(&text[key], "ixx");
    }
}
