//! "Did you mean" for names: the close candidate to a misspelt joint, key or link, by edit
//! distance, for the one-line messages of every reader.

/// ` (did you mean 'x'?)` for a close candidate, or nothing.
pub fn did_you_mean(candidate: Option<&str>) -> String {
    candidate.map(|c| format!(" (did you mean '{c}'?)")).unwrap_or_default()
}

/// ` (did you mean 'x'?)` for the value among `names` closest to `given` (a prefix of one, or
/// within the typo distance of [`closest`]), or nothing: the message of every key that takes one
/// of a few words.
pub fn suggest(given: &str, names: &[&str]) -> String {
    let prefix = (given.len() >= 3)
        .then(|| names.iter().copied().find(|n| n.starts_with(given)))
        .flatten();
    did_you_mean(prefix.or_else(|| closest(given, names.iter().copied())))
}

/// The candidate with the smallest edit distance to `name`, if it is close enough to be a typo.
pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let best = candidates
        .map(|c| (edit_distance(name, c), c))
        .min_by_key(|(d, _)| *d)?;
    (best.0 <= (name.len().max(3) / 2).max(2)).then_some(best.1)
}

/// Levenshtein distance between two strings, by characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_suggests_typos() {
        assert_eq!(edit_distance("elbow", "elbw"), 1);
        assert_eq!(closest("elbw", ["ankle", "elbow", "wrist"].into_iter()), Some("elbow"));
        assert_eq!(closest("zzzzzz", ["ankle", "elbow"].into_iter()), None);
    }
}
