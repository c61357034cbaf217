//! Reading the rotor file's TOML with the position of every key, so that
//! an error names the line, the element and the field.
//!
//! A [`Section`] is one table of the file (`[rotor]`, one `[[bearing]]`,
//! an inline `looseness = { … }`); its readers take a field by name and
//! check its type and value, and [`Section::finish`] refuses every field
//! that no reader took (a misspelt name is an error, never ignored).

use std::cell::RefCell;
use std::ops::Range;

use toml_edit::{Item, TableLike, Value};

use super::error::{line_of, RotorFileError};

/// The file being read: its name (for errors) and text.
#[derive(Clone, Copy)]
pub(super) struct Source<'a> {
    pub name: &'a str,
    pub text: &'a str,
}

impl Source<'_> {
    /// An error at byte `span` (or nowhere in particular).
    pub fn error(
        &self,
        span: Option<Range<usize>>,
        element: Option<&str>,
        field: Option<&str>,
        message: impl Into<String>,
    ) -> RotorFileError {
        RotorFileError {
            file: self.name.to_string(),
            line: span.map(|s| line_of(self.text, s.start)),
            element: element.map(str::to_string),
            field: field.map(str::to_string),
            message: message.into(),
        }
    }
}

/// What a length, stiffness or other magnitude may be: the range outside
/// which a value can only be a unit slip or a typing error.
#[derive(Clone, Copy, Debug)]
pub(super) struct Range64 {
    pub min: f64,
    pub max: f64,
    /// Whether `min` itself is allowed.
    pub min_inclusive: bool,
    /// The unit, for the message.
    pub unit: &'static str,
}

impl Range64 {
    /// `(min, max]`.
    pub const fn open(min: f64, max: f64, unit: &'static str) -> Self {
        Self { min, max, min_inclusive: false, unit }
    }

    /// `[min, max]`.
    pub const fn closed(min: f64, max: f64, unit: &'static str) -> Self {
        Self { min, max, min_inclusive: true, unit }
    }

    fn contains(&self, v: f64) -> bool {
        let above = if self.min_inclusive { v >= self.min } else { v > self.min };
        above && v <= self.max
    }

    /// What a value must be, in words.
    pub fn describe(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let low = if self.min_inclusive { "at least" } else { "more than" };
        if self.max.is_infinite() {
            format!("{low} {}{unit}", num(self.min))
        } else {
            format!("{low} {} and at most {}{unit}", num(self.min), num(self.max))
        }
    }
}

/// A number as people write it: `0`, `0.05`, `20`, `1e13`, `2e-5`.
pub(super) fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The label of the file's top level, whose tables are named `[rotor]`, ….
pub(super) const FILE: &str = "the file";

/// One table of the file.
pub(super) struct Section<'a> {
    pub source: Source<'a>,
    table: &'a dyn TableLike,
    /// `[[bearing]] 2 "journal_right"`, `[rotor]`, …
    pub label: String,
    span: Option<Range<usize>>,
    taken: RefCell<Vec<String>>,
}

impl<'a> Section<'a> {
    pub fn new(source: Source<'a>, table: &'a dyn TableLike, label: String, span: Option<Range<usize>>) -> Self {
        Self { source, table, label, span, taken: RefCell::new(Vec::new()) }
    }

    /// Names this section after its `name` field (when it has a string one),
    /// for the errors that follow.
    pub fn named(mut self) -> Self {
        if let Some(name) = self.table.get("name").and_then(Item::as_str) {
            self.label = format!("{} \"{name}\"", self.label);
        }
        self
    }

    /// An error at `field` (its line), or at the section.
    pub fn error(&self, field: Option<&str>, message: impl Into<String>) -> RotorFileError {
        let span = field.and_then(|f| self.key_span(f)).or_else(|| self.span.clone());
        self.source.error(span, Some(&self.label), field, message)
    }

    fn key_span(&self, field: &str) -> Option<Range<usize>> {
        self.table.key(field).and_then(|k| k.span()).or_else(|| self.table.get(field).and_then(Item::span))
    }

    /// Whether the field is there.
    pub fn has(&self, field: &str) -> bool {
        self.table.contains_key(field)
    }

    /// The item of `field`, marked as read.
    pub fn take_item(&self, field: &str) -> Option<&'a Item> {
        self.take(field)
    }

    fn take(&self, field: &str) -> Option<&'a Item> {
        let item = self.table.get(field)?;
        self.taken.borrow_mut().push(field.to_string());
        Some(item)
    }

    fn value(&self, field: &str) -> Result<Option<&'a Value>, RotorFileError> {
        match self.take(field) {
            None => Ok(None),
            Some(item) => match item.as_value() {
                Some(v) => Ok(Some(v)),
                None => Err(self.error(Some(field), "must be a value, not a table")),
            },
        }
    }

    fn missing(&self, field: &str, what: &str) -> RotorFileError {
        // A misspelt field is the likelier cause: name it.
        if let Some((key, _)) = self.table.iter().find(|(k, _)| similar(field, k)) {
            return self.error(
                Some(key),
                format!("is not a field of this table (did you mean `{field}`?), and `{field}` is missing: it must be {what}"),
            );
        }
        self.error(None, format!("the field `{field}` is missing: it must be {what}"))
    }

    /// A number (integer or float) in `range`.
    pub fn opt_f64(&self, field: &str, range: Range64) -> Result<Option<f64>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        let x = number(v).ok_or_else(|| self.error(Some(field), format!("must be a number in {}", range.unit)))?;
        check(x, range).map_err(|m| self.error(Some(field), m))?;
        Ok(Some(x))
    }

    /// A required number in `range`.
    pub fn f64(&self, field: &str, range: Range64) -> Result<f64, RotorFileError> {
        self.opt_f64(field, range)?.ok_or_else(|| self.missing(field, &format!("a number, {}", range.describe())))
    }

    /// A number, or a pair `[left, right]` of numbers, each in `range`.
    pub fn opt_one_or_pair(&self, field: &str, range: Range64) -> Result<Option<[f64; 2]>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        let bad = || {
            self.error(Some(field), format!("must be a number or a pair [left, right] of numbers in {}", range.unit))
        };
        let pair = match v {
            Value::Array(a) => {
                let values: Vec<f64> = a.iter().map(number).collect::<Option<_>>().ok_or_else(bad)?;
                <[f64; 2]>::try_from(values).map_err(|_| bad())?
            }
            other => {
                let x = number(other).ok_or_else(bad)?;
                [x, x]
            }
        };
        for x in pair {
            check(x, range).map_err(|m| self.error(Some(field), m))?;
        }
        Ok(Some(pair))
    }

    /// A number or an array of numbers, each in `range`.
    pub fn opt_number_or_array(&self, field: &str, range: Range64) -> Result<Option<Vec<f64>>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        let values = match v {
            Value::Array(a) => a.iter().map(number).collect::<Option<Vec<_>>>(),
            other => number(other).map(|x| vec![x]),
        }
        .ok_or_else(|| self.error(Some(field), format!("must be a number or an array of numbers in {}", range.unit)))?;
        for &x in &values {
            check(x, range).map_err(|m| self.error(Some(field), m))?;
        }
        Ok(Some(values))
    }

    /// `value` (of `field`, already taken) as a pair `[x, y]` of numbers in `range`.
    pub fn pair_of(&self, field: &str, value: &Value, range: Range64) -> Result<[f64; 2], RotorFileError> {
        let bad = || self.error(Some(field), format!("must be \"auto\" or a pair [x, y] of numbers in {}", range.unit));
        let Value::Array(a) = value else { return Err(bad()) };
        let values: Vec<f64> = a.iter().map(number).collect::<Option<_>>().ok_or_else(bad)?;
        let pair = <[f64; 2]>::try_from(values).map_err(|_| bad())?;
        for x in pair {
            check(x, range).map_err(|m| self.error(Some(field), m))?;
        }
        Ok(pair)
    }

    /// An array of numbers, each in `range`.
    pub fn opt_f64_array(&self, field: &str, range: Range64) -> Result<Option<Vec<f64>>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        let bad = || self.error(Some(field), format!("must be an array of numbers in {}", range.unit));
        let Value::Array(a) = v else { return Err(bad()) };
        let values: Vec<f64> = a.iter().map(number).collect::<Option<_>>().ok_or_else(bad)?;
        for &x in &values {
            check(x, range).map_err(|m| self.error(Some(field), m))?;
        }
        Ok(Some(values))
    }

    /// A whole number, at least `min`.
    pub fn opt_usize(&self, field: &str, min: usize) -> Result<Option<usize>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        let n = v
            .as_integer()
            .filter(|&n| n >= min as i64)
            .ok_or_else(|| self.error(Some(field), format!("must be a whole number, at least {min}")))?;
        Ok(Some(n as usize))
    }

    /// An array of whole numbers.
    pub fn opt_usize_array(&self, field: &str) -> Result<Option<Vec<i64>>, RotorFileError> {
        self.opt_array(field, "node numbers", Value::as_integer)
    }

    /// An array whose every element `item` converts (`what` they must be).
    fn opt_array<T>(
        &self,
        field: &str,
        what: &str,
        item: impl Fn(&'a Value) -> Option<T>,
    ) -> Result<Option<Vec<T>>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        let bad = || self.error(Some(field), format!("must be an array of {what}"));
        let Value::Array(a) = v else { return Err(bad()) };
        a.iter().map(item).collect::<Option<Vec<_>>>().map(Some).ok_or_else(bad)
    }

    /// An integer (any sign).
    pub fn opt_i64(&self, field: &str) -> Result<Option<i64>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        v.as_integer().map(Some).ok_or_else(|| self.error(Some(field), "must be a whole number"))
    }

    /// A string.
    pub fn opt_str(&self, field: &str) -> Result<Option<&'a str>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        v.as_str().map(Some).ok_or_else(|| self.error(Some(field), "must be a string"))
    }

    /// A required string.
    pub fn str(&self, field: &str) -> Result<&'a str, RotorFileError> {
        self.opt_str(field)?.ok_or_else(|| self.missing(field, "a string"))
    }

    /// One of `choices`.
    pub fn opt_choice(&self, field: &str, choices: &[&str]) -> Result<Option<&'a str>, RotorFileError> {
        let Some(s) = self.opt_str(field)? else { return Ok(None) };
        if choices.contains(&s) {
            Ok(Some(s))
        } else {
            Err(self.error(Some(field), format!("is \"{s}\": it must be one of {}", quoted(choices))))
        }
    }

    /// An array of strings.
    pub fn opt_str_array(&self, field: &str) -> Result<Option<Vec<&'a str>>, RotorFileError> {
        self.opt_array(field, "strings", Value::as_str)
    }

    /// A Boolean.
    pub fn opt_bool(&self, field: &str) -> Result<Option<bool>, RotorFileError> {
        let Some(v) = self.value(field)? else { return Ok(None) };
        v.as_bool().map(Some).ok_or_else(|| self.error(Some(field), "must be true or false"))
    }

    /// The raw value, for fields of more than one form (`centre = "auto"`
    /// or `[x, y]`).
    pub fn opt_raw(&self, field: &str) -> Result<Option<&'a Value>, RotorFileError> {
        self.value(field)
    }

    /// A sub-table (`[pedestal.looseness]` or `looseness = { … }`), or a
    /// table of the file (`[rotor]`, named so).
    pub fn opt_table(&self, field: &str) -> Result<Option<Section<'a>>, RotorFileError> {
        let Some(item) = self.take(field) else { return Ok(None) };
        let table = item.as_table_like().ok_or_else(|| self.error(Some(field), "must be a table"))?;
        let span = self.key_span(field);
        let label = if self.label == FILE { format!("[{field}]") } else { format!("{}.{field}", self.label) };
        Ok(Some(Section::new(self.source, table, label, span)))
    }

    /// Refuses, before any field is read, every field that is not one of
    /// `known`: for a table with alternative forms (a disc by its mass or
    /// its dimensions, a table of speeds or none), so that a misspelt field
    /// is named rather than the field the other form then misses.
    pub fn known(&self, known: &[&str]) -> Result<(), RotorFileError> {
        for (key, _) in self.table.iter() {
            if !known.contains(&key) {
                return Err(self.unknown(key, known));
            }
        }
        Ok(())
    }

    fn unknown(&self, key: &str, known: &[&str]) -> RotorFileError {
        let hint =
            known.iter().find(|k| similar(k, key)).map(|k| format!(" (did you mean `{k}`?)")).unwrap_or_default();
        self.error(Some(key), format!("is not a field of this table{hint}; the fields are {}", quoted(known)))
    }

    /// Refuses every field no reader took, naming the ones that exist.
    pub fn finish(&self, known: &[&str]) -> Result<(), RotorFileError> {
        let taken = self.taken.borrow();
        for (key, _) in self.table.iter() {
            if !taken.iter().any(|t| t == key) {
                return Err(self.unknown(key, known));
            }
        }
        Ok(())
    }
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f.value()),
        Value::Integer(i) => Some(*i.value() as f64),
        _ => None,
    }
}

fn check(x: f64, range: Range64) -> Result<(), String> {
    if x.is_nan() {
        return Err("is NaN: it must be a number".into());
    }
    if range.contains(x) {
        return Ok(());
    }
    let slip = if x > range.max && range.max.is_finite() && x.is_finite() {
        format!(" ({} {} is out of all proportion for this field: a unit slip?)", num(x), range.unit)
    } else {
        String::new()
    };
    Err(format!("is {}: it must be {}{slip}", num(x), range.describe()))
}

fn quoted(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// Whether two names differ by one edit (a typo).
fn similar(a: &str, b: &str) -> bool {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    if a == b || a.len().abs_diff(b.len()) > 1 {
        return false;
    }
    // Levenshtein distance ≤ 1, or one transposition.
    let mut d: Vec<Vec<usize>> = (0..=a.len())
        .map(|i| {
            (0..=b.len())
                .map(|j| {
                    if i == 0 {
                        j
                    } else if j == 0 {
                        i
                    } else {
                        0
                    }
                })
                .collect()
        })
        .collect();
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[a.len()][b.len()] <= 2 && a.len() > 3
}
