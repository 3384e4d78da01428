//! Where a key stands in YAML text, for messages about values that parsed but are wrong.

/// The line of the first `key:` at or after line `from` (1-based), for messages about keys whose
/// value parsed but is wrong.
pub fn line_of(text: &str, key: &str, from: usize) -> Option<usize> {
    let is_name = |c: char| c.is_alphanumeric() || c == '_' || c == '-' || c == '.';
    text.lines()
        .enumerate()
        .skip(from.saturating_sub(1))
        .find_map(|(i, line)| {
            let code = line.split('#').next().unwrap_or("");
            code.match_indices(key).find_map(|(at, _)| {
                let before = code[..at].chars().next_back();
                let after = code[at + key.len()..].trim_start();
                let starts = before.is_none_or(|c| !is_name(c) && c != '\'' && c != '"');
                (starts && after.starts_with(':')).then_some(i + 1)
            })
        })
}
