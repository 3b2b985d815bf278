//! Delimited numeric text: one record per line, values separated by commas or whitespace,
//! `#` comment lines and blank lines skipped, line numbers kept for error messages.
//!
//! Numbers are written so that they read back to the same `f64` (shortest round-trip
//! digits), or rounded to a number of significant digits; see [`format_number`].

use std::fmt;
use std::io::{self, BufRead, Write};

/// How the values of a line are separated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Delimiter {
    /// Commas, each optionally surrounded by spaces or tabs; written as `,`.
    Comma,
    /// Runs of spaces and tabs; written as a single space.
    Space,
    /// Runs of spaces and tabs; written as a single tab.
    Tab,
}

impl Delimiter {
    /// The delimiter of a file whose first data line is `line`: [`Delimiter::Comma`] if it
    /// has a comma, else [`Delimiter::Tab`] if it has a tab, else [`Delimiter::Space`].
    #[must_use]
    pub fn detect(line: &str) -> Self {
        if line.contains(',') {
            Self::Comma
        } else if line.contains('\t') {
            Self::Tab
        } else {
            Self::Space
        }
    }

    /// The separator written between two output values.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Comma => ",",
            Self::Space => " ",
            Self::Tab => "\t",
        }
    }
}

/// A line that is not valid input, before it is tied to a file and line number.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LineError {
    /// A field that does not parse as a number.
    NotANumber {
        /// The field as written.
        text: String,
        /// Its 1-based column.
        column: usize,
    },
    /// An empty field between two commas (or after a trailing comma).
    EmptyField {
        /// Its 1-based column.
        column: usize,
    },
    /// Bytes that are not UTF-8.
    NotUtf8,
}

impl fmt::Display for LineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotANumber { text, column } => {
                write!(f, "'{text}' is not a number (column {column})")
            }
            Self::EmptyField { column } => write!(f, "empty value (column {column})"),
            Self::NotUtf8 => f.write_str("the line is not valid UTF-8 text"),
        }
    }
}

/// Why [`LineReader::next_line`] failed.
#[derive(Debug)]
pub enum ReadError {
    /// The underlying reader failed.
    Io(io::Error),
    /// Line `line` (1-based) is not text.
    Line {
        /// The 1-based line number.
        line: usize,
        /// What was wrong.
        error: LineError,
    },
}

/// Reads the data lines of a text stream: skips blank lines and lines whose first
/// non-blank character is `#` (whatever their encoding), strips the line ending (`\n` or `\r\n`) and a leading
/// UTF-8 byte order mark, and counts physical lines from 1.
pub struct LineReader<R> {
    input: R,
    line: usize,
    buf: Vec<u8>,
}

impl<R: BufRead> LineReader<R> {
    /// A reader at the start of `input`.
    pub const fn new(input: R) -> Self {
        Self {
            input,
            line: 0,
            buf: Vec::new(),
        }
    }

    /// The next data line and its 1-based line number, or `None` at the end of the input.
    ///
    /// # Errors
    /// [`ReadError::Io`] if reading fails, [`ReadError::Line`] for a line that is not UTF-8.
    pub fn next_line(&mut self) -> Result<Option<(usize, &str)>, ReadError> {
        loop {
            self.buf.clear();
            if self
                .input
                .read_until(b'\n', &mut self.buf)
                .map_err(ReadError::Io)?
                == 0
            {
                return Ok(None);
            }
            self.line += 1;
            if let Some(range) = data_range(&self.buf, self.line) {
                return text_of(&self.buf[range], self.line).map(|t| Some((self.line, t)));
            }
        }
    }
}

/// Where the data of a physical line (`raw`, with its line ending) is: without the ending
/// (and, on line 1, a byte order mark); `None` for a blank or `#` line.
fn data_range(raw: &[u8], line: usize) -> Option<std::ops::Range<usize>> {
    let start = if line == 1 && raw.starts_with(b"\xEF\xBB\xBF") {
        3
    } else {
        0
    };
    let mut end = raw.len();
    while end > start && matches!(raw[end - 1], b'\n' | b'\r') {
        end -= 1;
    }
    let content = raw[start..end].trim_ascii_start();
    (!(content.is_empty() || content.starts_with(b"#"))).then_some(start..end)
}

/// A data line as text.
fn text_of(raw: &[u8], line: usize) -> Result<&str, ReadError> {
    std::str::from_utf8(raw).map_err(|_| ReadError::Line {
        line,
        error: LineError::NotUtf8,
    })
}

/// [`LineReader`]'s lines of bytes already in memory, without copying them: the same
/// rules (comments, blank lines, line endings, a byte order mark, 1-based line numbers).
pub struct SliceLines<'a> {
    rest: &'a [u8],
    line: usize,
}

impl<'a> SliceLines<'a> {
    /// The lines of `bytes`.
    #[must_use]
    pub const fn new(bytes: &'a [u8]) -> Self {
        Self {
            rest: bytes,
            line: 0,
        }
    }

    /// An upper bound of the data lines left (the line breaks, plus one).
    #[must_use]
    pub fn size_hint(&self) -> usize {
        self.rest.iter().filter(|&&b| b == b'\n').count() + 1
    }

    /// The next data line and its 1-based line number, or `None` at the end.
    ///
    /// # Errors
    /// [`ReadError::Line`] for a line that is not UTF-8.
    pub fn next_line(&mut self) -> Result<Option<(usize, &'a str)>, ReadError> {
        while !self.rest.is_empty() {
            let end = self
                .rest
                .iter()
                .position(|&b| b == b'\n')
                .map_or(self.rest.len(), |i| i + 1);
            let (raw, rest) = self.rest.split_at(end);
            self.rest = rest;
            self.line += 1;
            if let Some(range) = data_range(raw, self.line) {
                return text_of(&raw[range], self.line).map(|t| Some((self.line, t)));
            }
        }
        Ok(None)
    }
}

/// A decimal number as Rust's `f64::from_str` reads it (the nearest double: Eisel–Lemire
/// with a big-number fallback), by `fast-float2`, about twice as fast on long files.
#[must_use]
pub fn parse_f64(field: &str) -> Option<f64> {
    match fast_float2::parse::<f64, _>(field) {
        Ok(v) => Some(v),
        // What fast-float2 refuses and the standard library reads (none known): the
        // standard library decides.
        Err(_) => field.parse().ok(),
    }
}

/// Parses the numbers of `line`, separated as `delimiter` says, into `out` (cleared first).
///
/// # Errors
/// [`LineError::NotANumber`] or [`LineError::EmptyField`], with the 1-based column.
pub fn parse_values(line: &str, delimiter: Delimiter, out: &mut Vec<f64>) -> Result<(), LineError> {
    out.clear();
    let mut push = |column: usize, field: &str| {
        let field = field.trim();
        if field.is_empty() {
            return Err(LineError::EmptyField { column });
        }
        let value = parse_f64(field).ok_or_else(|| LineError::NotANumber {
            text: field.to_owned(),
            column,
        })?;
        out.push(value);
        Ok(())
    };
    match delimiter {
        Delimiter::Comma => {
            for (i, field) in line.split(',').enumerate() {
                push(i + 1, field)?;
            }
        }
        Delimiter::Space | Delimiter::Tab => {
            // split_whitespace's fields are already trimmed.
            for (i, field) in line.split_whitespace().enumerate() {
                let value = parse_f64(field).ok_or_else(|| LineError::NotANumber {
                    text: field.to_owned(),
                    column: i + 1,
                })?;
                out.push(value);
            }
        }
    }
    Ok(())
}

/// Writes one line: `fields` joined by `delimiter`, then `\n`.
///
/// # Errors
/// Whatever `out` returns.
pub fn write_fields<W: Write, S: AsRef<str>>(
    out: &mut W,
    fields: &[S],
    delimiter: Delimiter,
) -> io::Result<()> {
    for (i, field) in fields.iter().enumerate() {
        if i > 0 {
            out.write_all(delimiter.as_str().as_bytes())?;
        }
        out.write_all(field.as_ref().as_bytes())?;
    }
    out.write_all(b"\n")
}

/// Writes one line of numbers, each formatted by [`format_number`].
///
/// # Errors
/// Whatever `out` returns.
pub fn write_values<W: Write>(
    out: &mut W,
    values: &[f64],
    delimiter: Delimiter,
    significant_digits: Option<usize>,
    scratch: &mut String,
) -> io::Result<()> {
    scratch.clear();
    for (i, &v) in values.iter().enumerate() {
        if i > 0 {
            scratch.push_str(delimiter.as_str());
        }
        format_number(v, significant_digits, scratch);
    }
    scratch.push('\n');
    out.write_all(scratch.as_bytes())
}

/// Appends `x` to `out` as plain decimal text that any CSV reader parses.
///
/// - Without `significant_digits`: the shortest digits that read back to exactly `x`
///   (as Rust's and Python's float printing).
/// - With `Some(n)`: rounded to `n` significant digits (n ≥ 1), trailing zeros dropped.
///
/// Integers print without a decimal point (`1`, `-90`, `0`); zero of either sign prints
/// as `0`. Exponent notation (`1.5e-7`, `2e16`) is used only when the decimal exponent is
/// below −4 or at least 16, as in Python's `repr`. NaN and infinities print as `NaN`, `inf`
/// and `-inf` (posekit's conversions never produce them from valid input).
pub fn format_number(x: f64, significant_digits: Option<usize>, out: &mut String) {
    use fmt::Write as _;
    if !x.is_finite() {
        let _ = write!(out, "{x}");
        return;
    }
    if x == 0.0 {
        out.push('0');
        return;
    }
    let sci = match significant_digits {
        None => format!("{:e}", x.abs()),
        Some(n) => format!("{:.*e}", n.max(1) - 1, x.abs()),
    };
    // `sci` is `d[.ddd]e[-]k`; anything else would be a bug in `core::fmt`.
    let Some((mantissa, exponent)) = sci.split_once('e') else {
        let _ = write!(out, "{x}");
        return;
    };
    let Ok(exponent) = exponent.parse::<i32>() else {
        let _ = write!(out, "{x}");
        return;
    };
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let digits = digits.trim_end_matches('0');
    let digits = if digits.is_empty() { "0" } else { digits };
    if x < 0.0 {
        out.push('-');
    }
    if !(-4..16).contains(&exponent) {
        let (first, rest) = digits.split_at(1);
        out.push_str(first);
        if !rest.is_empty() {
            out.push('.');
            out.push_str(rest);
        }
        let _ = write!(out, "e{exponent}");
    } else if exponent < 0 {
        out.push_str("0.");
        for _ in 0..(-exponent - 1) {
            out.push('0');
        }
        out.push_str(digits);
    } else {
        let int_len = usize::try_from(exponent).unwrap_or(0) + 1;
        if digits.len() <= int_len {
            out.push_str(digits);
            for _ in digits.len()..int_len {
                out.push('0');
            }
        } else {
            let (int, frac) = digits.split_at(int_len);
            out.push_str(int);
            out.push('.');
            out.push_str(frac);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(x: f64, digits: Option<usize>) -> String {
        let mut s = String::new();
        format_number(x, digits, &mut s);
        s
    }

    #[test]
    fn numbers_print_plainly() {
        assert_eq!(fmt(1.0, None), "1");
        assert_eq!(fmt(-90.0, None), "-90");
        assert_eq!(fmt(0.0, None), "0");
        assert_eq!(fmt(-0.0, None), "0");
        assert_eq!(fmt(0.5, None), "0.5");
        assert_eq!(fmt(-0.25, None), "-0.25");
        assert_eq!(fmt(123.456, None), "123.456");
        assert_eq!(fmt(0.0001, None), "0.0001");
        assert_eq!(fmt(0.00001, None), "1e-5");
        assert_eq!(fmt(-1.5e-7, None), "-1.5e-7");
        assert_eq!(fmt(1e15, None), "1000000000000000");
        assert_eq!(fmt(1e16, None), "1e16");
        assert_eq!(fmt(2.5e300, None), "2.5e300");
        assert_eq!(fmt(f64::NAN, None), "NaN");
        assert_eq!(fmt(f64::NEG_INFINITY, None), "-inf");
    }

    #[test]
    fn significant_digits_round() {
        assert_eq!(fmt(std::f64::consts::FRAC_1_SQRT_2, Some(6)), "0.707107");
        assert_eq!(fmt(90.000_000_000_000_01, Some(6)), "90");
        assert_eq!(fmt(9.9996, Some(4)), "10");
        assert_eq!(fmt(123_456.0, Some(3)), "123000");
        assert_eq!(fmt(6.123e-17, Some(3)), "6.12e-17");
        assert_eq!(fmt(-0.5, Some(1)), "-0.5");
    }

    #[test]
    fn shortest_digits_round_trip() {
        let mut x = 1.234_567_890_123_456_7e-300_f64;
        while x.is_finite() {
            for v in [x, -x, x * std::f64::consts::PI, 1.0 / x] {
                assert_eq!(fmt(v, None).parse::<f64>(), Ok(v), "{v:e}");
            }
            x *= 1.7e7;
        }
        for v in [
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::EPSILON,
            0.1,
            0.3,
            1.0 / 3.0,
        ] {
            assert_eq!(fmt(v, None).parse::<f64>(), Ok(v), "{v:e}");
        }
    }

    #[test]
    fn values_parse_with_columns() {
        let mut v = Vec::new();
        parse_values(" 1, -2.5 ,3e2,\t4", Delimiter::Comma, &mut v).unwrap();
        assert_eq!(v, [1.0, -2.5, 300.0, 4.0]);
        parse_values("1  2\t 3", Delimiter::Space, &mut v).unwrap();
        assert_eq!(v, [1.0, 2.0, 3.0]);
        assert_eq!(
            parse_values("1,abc,3", Delimiter::Comma, &mut v),
            Err(LineError::NotANumber {
                text: "abc".into(),
                column: 2
            })
        );
        assert_eq!(
            parse_values("1,2,", Delimiter::Comma, &mut v),
            Err(LineError::EmptyField { column: 3 })
        );
        assert_eq!(
            parse_values("1 2,3", Delimiter::Space, &mut v),
            Err(LineError::NotANumber {
                text: "2,3".into(),
                column: 2
            })
        );
    }

    /// The same checks for both readers.
    macro_rules! reader_checks {
        ($new:expr) => {{
            let input = "\u{feff}# comment\r\n\r\n  \n1,2\r\n  # indented comment\n3 4";
            let mut r = $new(input.as_bytes());
            assert_eq!(r.next_line().unwrap(), Some((4, "1,2")));
            assert_eq!(r.next_line().unwrap(), Some((6, "3 4")));
            assert_eq!(r.next_line().unwrap(), None);
            let mut r = $new(&b"1\n\xff\xfe\n"[..]);
            assert_eq!(r.next_line().unwrap(), Some((1, "1")));
            assert!(matches!(
                r.next_line(),
                Err(ReadError::Line {
                    line: 2,
                    error: LineError::NotUtf8
                })
            ));
        }};
    }

    #[test]
    fn readers_skip_comments_and_count_lines() {
        reader_checks!(LineReader::new);
        reader_checks!(SliceLines::new);
    }

    #[test]
    fn numbers_parse_as_the_standard_library_does() {
        for text in [
            "0",
            "-0",
            "1",
            "1.5",
            "-2.25e-3",
            ".5",
            "5.",
            "1e308",
            "2.2250738585072014e-308",
            "4.9e-324",
            "1311868164.363181",
            "0.999999940",
            "1.000000e+00",
            "9.043680e-12",
            "inf",
            "-inf",
            "infinity",
            "NaN",
            "nan",
            "+3",
            "123456789012345678901234567890",
            "0.1000000000000000055511151231257827",
            "7.0e-1",
        ] {
            let want: f64 = text.parse().unwrap();
            let got = parse_f64(text).unwrap();
            assert!(
                got == want || (got.is_nan() && want.is_nan()),
                "{text}: {got:e} vs {want:e}"
            );
            assert_eq!(
                got.to_bits() == want.to_bits(),
                !want.is_nan() || got.is_nan(),
                "{text}"
            );
        }
        for bad in ["x", "1,5", "", "1e", "--1", "0x10"] {
            assert_eq!(parse_f64(bad), None, "{bad}");
            assert!(bad.parse::<f64>().is_err());
        }
    }

    #[test]
    fn delimiter_detection() {
        assert_eq!(Delimiter::detect("1, 2"), Delimiter::Comma);
        assert_eq!(Delimiter::detect("1\t2"), Delimiter::Tab);
        assert_eq!(Delimiter::detect("1 2"), Delimiter::Space);
    }
}
