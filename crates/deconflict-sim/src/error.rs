//! The simulator's error type.

use std::path::PathBuf;

/// Everything that can go wrong building or running a simulation.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A value failed validation; `field` says where.
    #[error("invalid {field}: {message}")]
    Invalid {
        /// The field or object, e.g. "dt" or "vehicle 3".
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// The control law refused a value (a vehicle's state, the parameters); `context` says
    /// whose.
    #[error("invalid {context}: {source}")]
    Law {
        /// The vehicle or object, e.g. "vehicle 3" or "params".
        context: String,
        /// The law's error, naming the field.
        source: deconflict::Error,
    },
    /// A scenario or snapshot file could not be read or parsed.
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong (with line and field where known).
        message: String,
    },
    /// Writing output failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl SimError {
    /// A value failed validation: `field` and what is wrong with it.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        SimError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The law refused a value of `context` (a vehicle, the parameters).
    pub fn law(context: impl Into<String>, source: deconflict::Error) -> Self {
        SimError::Law {
            context: context.into(),
            source,
        }
    }

    /// A file could not be read or parsed.
    pub fn file(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        SimError::File {
            path: path.into(),
            message: message.into(),
        }
    }
}

/// The most characters of an input value an error message repeats ([`echo`]).
pub const MAX_ECHO_CHARS: usize = 64;

/// The longest error line [`one_line`] returns, characters: a message that would be longer
/// (long values echoed by a parser) keeps its start and end around an ellipsis.
pub const MAX_ERROR_CHARS: usize = 1000;

/// An input value as an error message quotes it: in quotes with escapes (`{:?}`), and cut
/// after [`MAX_ECHO_CHARS`] characters with an ellipsis and the value's length, so a 50 MB
/// field does not make a 50 MB error line: `"aaaa…" (50000000 bytes)`.
pub fn echo(raw: &str) -> String {
    match raw.char_indices().nth(MAX_ECHO_CHARS) {
        None => format!("{raw:?}"),
        Some((cut, _)) => {
            let quoted = format!("{:?}", &raw[..cut]);
            format!("{}…\" ({} bytes)", &quoted[..quoted.len() - 1], raw.len())
        }
    }
}

/// A token (a run without whitespace) longer than this is cut by [`one_line`].
const MAX_TOKEN_CHARS: usize = 160;

/// `text` with every whitespace-free run longer than [`MAX_TOKEN_CHARS`] cut to its first
/// [`MAX_ECHO_CHARS`] characters, an ellipsis and its length, and the whole cut around its
/// middle if still longer than [`MAX_ERROR_CHARS`].
fn bounded(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(2 * MAX_ERROR_CHARS));
    let mut rest = text;
    while !rest.is_empty() {
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let (token, tail) = rest.split_at(end);
        match token.char_indices().nth(MAX_TOKEN_CHARS) {
            None => out.push_str(token),
            Some(_) => {
                let cut = token
                    .char_indices()
                    .nth(MAX_ECHO_CHARS)
                    .map_or(0, |(i, _)| i);
                out.push_str(&token[..cut]);
                out.push_str(&format!("…({} bytes)", token.len()));
            }
        }
        let space = tail.len() - tail.trim_start().len();
        out.push_str(&tail[..space]);
        rest = &tail[space..];
    }
    let chars = out.chars().count();
    if chars <= MAX_ERROR_CHARS {
        return out;
    }
    // " … (N characters cut) … " with N's digits bounded by those of `chars`.
    let marker = |cut: usize| format!(" … ({cut} characters cut) … ");
    let room = MAX_ERROR_CHARS - marker(chars).chars().count();
    let tail = room * 3 / 10;
    let head = room - tail;
    let at = |k: usize| out.char_indices().nth(k).map_or(out.len(), |(i, _)| i);
    format!(
        "{}{}{}",
        &out[..at(head)],
        marker(chars - head - tail),
        &out[at(chars - tail)..]
    )
}

/// A library message on one line, as the `deconflict` command and the Python package print
/// it. Multi-line parser reports — a position line, a source excerpt with carets, the
/// message — become "position (`excerpt`): message". Long values are cut (see
/// [`MAX_ERROR_CHARS`]): an error line stays readable whatever the input.
pub fn one_line(message: &str) -> String {
    let mut text = Vec::new();
    let mut excerpt = None;
    for line in message.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if line.starts_with('|') {
            continue; // gutter or caret line of an excerpt
        }
        match line.split_once(" | ") {
            Some((number, code)) if number.chars().all(|c| c.is_ascii_digit()) => {
                excerpt.get_or_insert(code.trim());
            }
            _ => text.push(line),
        }
    }
    let line = match (text.as_slice(), excerpt) {
        ([], _) => message.trim().to_string(),
        ([one], None) => one.to_string(),
        ([one], Some(code)) => format!("{one} (`{code}`)"),
        ([first, rest @ ..], None) => format!("{first}: {}", rest.join(" ")),
        ([first, rest @ ..], Some(code)) => format!("{first} (`{code}`): {}", rest.join(" ")),
    };
    bounded(&line)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (issue 11): a 50 MB field was echoed into a 52 MB error line.
    #[test]
    fn long_values_are_cut_in_error_lines() {
        let big = "9".repeat(50_000_000);
        let e = echo(&big);
        assert_eq!(e, format!("\"{}…\" (50000000 bytes)", "9".repeat(64)));
        assert_eq!(echo("abc"), "\"abc\"");
        assert_eq!(
            echo(&"é".repeat(100)).chars().count(),
            64 + 2 + " (200 bytes)".len() + 1
        );
        let line = one_line(&format!("line 2: field x: {big} is not finite"));
        assert_eq!(
            line,
            format!(
                "line 2: field x: {}…(50000000 bytes) is not finite",
                "9".repeat(64)
            )
        );
        let spaced = one_line(&format!("unknown variant \"{}\"", "a ".repeat(10_000)));
        assert!(
            spaced.chars().count() <= MAX_ERROR_CHARS,
            "{}",
            spaced.len()
        );
        assert!(spaced.starts_with("unknown variant \"a a"), "{spaced}");
        assert!(spaced.contains("characters cut"), "{spaced}");
        // Found by the scenario_toml fuzzer: a long line of short tokens and multi-byte
        // characters (a TOML excerpt) gave 1027 bytes; the cut counts characters, and its
        // marker is inside the bound.
        for len in [
            MAX_ERROR_CHARS - 1,
            MAX_ERROR_CHARS,
            MAX_ERROR_CHARS + 1,
            5000,
            123_456,
        ] {
            let text: String = "ig. 5–6 of\u{feff} ".chars().cycle().take(len).collect();
            let line = one_line(&format!(
                "TOML parse error at line 1\n1 | {text}\n  | ^\nbad"
            ));
            assert!(
                line.chars().count() <= MAX_ERROR_CHARS,
                "{len}: {}",
                line.chars().count()
            );
            assert!(
                line.starts_with("TOML parse error at line 1 (`ig. 5–6"),
                "{line}"
            );
            assert!(line.ends_with("bad"), "{line}");
        }
        // Short messages are unchanged.
        let short = "line 3: field speed: -1 must be >= 0";
        assert_eq!(one_line(short), short);
    }
}
