//! Shared checks of the parser targets.

/// Longest error line accepted, characters: `one_line` cuts long values and lines.
pub const MAX_ERROR_LEN: usize = deconflict_sim::MAX_ERROR_CHARS;

/// The error a user sees: one line, of bounded length.
pub fn check_error(message: &str) {
    let line = deconflict_sim::one_line(message);
    assert!(!line.contains('\n'), "more than one line: {line:?}");
    assert!(
        line.chars().count() <= MAX_ERROR_LEN,
        "error line of {} characters: {:?}",
        line.chars().count(),
        &line[..line.char_indices().nth(200).map_or(line.len(), |(i, _)| i)]
    );
}

/// Inputs that name more than a few thousand of anything (vehicles, seeds, steps) are
/// skipped: building 10^7 vehicles is allowed and slow, not a bug, and would only time the
/// fuzzer out. A run of five or more digits (underscores and hex included) marks them.
#[allow(dead_code)] // not every target reads text with counts
pub fn names_a_large_count(text: &str) -> bool {
    let mut run = 0;
    for c in text.chars() {
        if c.is_ascii_hexdigit() {
            run += 1;
            if run >= 5 {
                return true;
            }
        } else if c != '_' {
            run = 0;
        }
    }
    false
}
