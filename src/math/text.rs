//! How numbers and echoed input appear in messages: every error message of the crate formats an
//! `f64` with [`Number`] (shortest round trip for ordinary magnitudes, exponent form for huge
//! and tiny ones) and cuts text it echoes from an input with [`cut`], so that a `1e308` is not
//! 309 digits and a multi-megabyte line is not printed whole.

use std::fmt;

/// The most characters of an input a message echoes; [`cut`] shortens longer text to this many
/// and an ellipsis.
pub const ECHO_CHARS: usize = 80;

/// A value for a message: as `Display` writes it (the shortest text that reads back as the same
/// `f64`) for magnitudes in [1e-5, 1e16) and zero, in exponent form otherwise (`1e308`,
/// `5e-324`, not 309 or 327 characters).
#[derive(Debug, Clone, Copy)]
pub struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// `text` as a message echoes it: at most [`ECHO_CHARS`] characters, the rest replaced by
/// `...` and the number of characters left out; every number in it longer than 24 characters
/// (a `1e308` written out, or read from a file as `1000...0`) rewritten with [`Number`].
///
/// ```
/// use acutus::math::cut;
/// assert_eq!(cut("got 12.5"), "got 12.5");
/// assert_eq!(cut(&format!("{}", 1e300)), "1e300");
/// let long = "x".repeat(1000);
/// assert_eq!(cut(&long), format!("{}... (920 more characters)", "x".repeat(80)));
/// ```
pub fn cut(text: &str) -> String {
    let text = shorten_numbers(text);
    let mut chars = text.char_indices();
    match chars.nth(ECHO_CHARS) {
        None => text,
        Some((end, _)) => {
            let more = text[end..].chars().count();
            format!("{}... ({more} more characters)", &text[..end])
        }
    }
}

/// Rewrites each run of number characters longer than 24 that parses as an `f64`.
fn shorten_numbers(text: &str) -> String {
    let is_num = |c: char| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-');
    if !text.chars().any(|c| c.is_ascii_digit()) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len().min(4 * ECHO_CHARS));
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit() || c == '-' || c == '.') {
        out.push_str(&rest[..start]);
        let run = &rest[start..];
        let len = run.find(|c: char| !is_num(c)).unwrap_or(run.len());
        let token = &run[..len];
        match token.parse::<f64>() {
            Ok(v) if len > 24 && v.is_finite() => out.push_str(&Number(v).to_string()),
            _ => out.push_str(token),
        }
        rest = &run[len..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_at_every_magnitude() {
        assert_eq!(Number(1e308).to_string(), "1e308");
        assert_eq!(Number(5e-324).to_string(), "5e-324");
        assert_eq!(Number(-f64::MAX).to_string(), "-1.7976931348623157e308");
        assert_eq!(Number(0.1 + 0.2).to_string(), "0.30000000000000004");
        assert_eq!(Number(12.5).to_string(), "12.5");
        assert_eq!(Number(f64::NAN).to_string(), "NaN");
    }

    #[test]
    fn echoes_are_cut_and_long_numbers_rewritten() {
        let huge = format!("{} after {}", 1e308, -5e-324);
        assert_eq!(cut(&huge), "1e308 after -5e-324");
        assert_eq!(cut("row 3 has 6 after 12"), "row 3 has 6 after 12");
        let line = format!("[{}]", "1, ".repeat(100_000));
        let c = cut(&line);
        assert!(c.chars().count() < ECHO_CHARS + 40, "{c}");
        assert!(c.ends_with(" more characters)"), "{c}");
        // Multi-byte characters are cut on a character boundary.
        assert_eq!(
            cut(&"é".repeat(81)),
            format!("{}... (1 more characters)", "é".repeat(80))
        );
    }
}
