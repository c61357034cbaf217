//! The error of a rotor file: where it is (file, line, the element by its
//! table, index and name, the field) and what the value must be.

use std::fmt;

/// What is wrong in a rotor file, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct RotorFileError {
    /// The file as it was named (or `<text>` for a string).
    pub file: String,
    /// 1-based line of the field (or of the element's table), when known.
    pub line: Option<usize>,
    /// The element: its table, 1-based index and name (`[[bearing]] 2
    /// "journal_right"`), or the top-level table (`[rotor]`).
    pub element: Option<String>,
    /// The field, when one is at fault.
    pub field: Option<String>,
    /// What is wrong and what it must be.
    pub message: String,
}

impl fmt::Display for RotorFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        write!(f, ":")?;
        if let Some(element) = &self.element {
            write!(f, " {element}:")?;
        }
        if let Some(field) = &self.field {
            write!(f, " `{field}`")?;
        }
        write!(f, " {}", self.message)
    }
}

impl std::error::Error for RotorFileError {}

/// 1-based line of byte `offset` in `text`.
pub(super) fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}
