//! Reading input files, shared by every file format (model, coupling parameters, shards): regular files under a
//! size limit ([`read`]), tables only where tables belong (`strict`), one-line errors naming the file, the key
//! and the line, and the magnitude bound of every number.
//!
//! It depends on nothing but the error types, so that the model and the coupling both use it without depending
//! on each other.

use crate::error::{InputError, one_line};

pub mod read;
pub(crate) mod sections;
pub(crate) mod strict;

/// Magnitudes a model number may have [SI units]: positive quantities at least the first, every number at most
/// the second in size. 60 decades hold every inertia, stiffness, length and time of a drive train with margin,
/// and a product or quotient of a few such numbers (ω² = k/J, k², k·J) stays far from f64's overflow (1.8e308)
/// and underflow, so an overflow ends at the input that would cause it (exit 2, naming the key).
pub const MAGNITUDE_RANGE: (f64, f64) = (1e-30, 1e30);

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(offset, |p| offset - p - 1) + 1;
    (line, col)
}

/// A TOML syntax error as one line with its line, column and the text near it.
pub(crate) fn syntax_error(text: &str, source: &str, e: &toml::de::Error) -> InputError {
    let (line, column) = e.span().map_or((1, 1), |s| line_col(text, s.start));
    let near = text
        .lines()
        .nth(line.saturating_sub(1))
        .map(|l| l.trim())
        .filter(|l| !l.is_empty())
        .map(|l| format!(" near `{}`", l.chars().take(60).collect::<String>()))
        .unwrap_or_default();
    InputError::Syntax { file: source.to_string(), line, column, near, message: one_line(e.message().to_string()) }
}

/// Structural errors (missing, unknown, wrong type) with the key path serde reached.
pub(crate) fn structure_error(text: &str, source: &str, e: serde_path_to_error::Error<toml::de::Error>) -> InputError {
    let path = e.path().to_string();
    let path = if path == "." { String::new() } else { path };
    let message = one_line(e.inner().message().to_string());
    let quoted = message.split('`').nth(1).unwrap_or("").to_string();
    let join = |p: &str, k: &str| {
        if p.is_empty() { k.to_string() } else { format!("{p}.{k}") }
    };
    let names_missing_or_unknown =
        message.starts_with("missing field") || (message.starts_with("unknown field") && !path.ends_with(&quoted));
    let key = if names_missing_or_unknown {
        join(&path, &quoted)
    } else if path.is_empty() {
        "(top level)".to_string()
    } else {
        path
    };
    let at = e.inner().span().map(|s| line_col(text, s.start).0).map(|l| format!(" (line {l})")).unwrap_or_default();
    let message = if message.starts_with("unknown field") {
        format!("unknown key{at}: {message}")
    } else if message.starts_with("missing field") {
        format!("missing{at}: {message}")
    } else {
        format!("{message}{at}")
    };
    InputError::key(source, key, message)
}
