//! The warnings of a sweep's variants that the task as written does not give (a period swept
//! past the duration, a payload that alone scales an inertia...). Variants warn alike with their
//! own values in the text, so warnings are grouped by their text with every number taken out:
//! one line per group, with the number of variants and the first variant's own text. The groups
//! of shards merge into those of the whole sweep ([`merge`]), ordered by first variant.

use super::study::Row;

/// One group of alike warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// How many variants gave it.
    pub count: usize,
    /// The first of them, by variant index.
    pub first_variant: usize,
    /// Its text, as that first variant gave it.
    pub text: String,
}

impl Warning {
    /// The line printed on standard error at the end of a sweep.
    pub fn line(&self) -> String {
        format!(
            "warning: {} variant(s), first variant {}: {}",
            self.count, self.first_variant, self.text
        )
    }
}

/// The text with each number (digits, a point, a sign before them; not digits ending a name
/// such as `joint2`) as `#`, so that warnings differing only in a variant's values are one
/// group.
pub fn shape(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut k = 0;
    while k < chars.len() {
        let digit_at = |i: usize| chars.get(i).is_some_and(char::is_ascii_digit);
        let in_name = k > 0 && (chars[k - 1].is_alphanumeric() || chars[k - 1] == '_');
        let starts = !in_name && (digit_at(k) || (matches!(chars[k], '-' | '.') && digit_at(k + 1)));
        if !starts {
            out.push(chars[k]);
            k += 1;
            continue;
        }
        k += 1;
        while k < chars.len() && (chars[k].is_ascii_digit() || (chars[k] == '.' && digit_at(k + 1))) {
            k += 1;
        }
        out.push('#');
    }
    out
}

/// The groups of the rows' warnings, in the order of their first variant. A variant counts once
/// in a group, whatever number of its warnings fall in it.
pub fn collect(rows: &[Row]) -> Vec<Warning> {
    let mut groups: Vec<(String, Warning)> = Vec::new();
    let mut sorted: Vec<&Row> = rows.iter().collect();
    sorted.sort_by_key(|r| r.variant);
    for row in sorted {
        let mut seen: Vec<String> = Vec::new();
        for text in &row.warnings {
            let key = shape(text);
            if seen.contains(&key) {
                continue;
            }
            match groups.iter_mut().find(|(k, _)| *k == key) {
                Some((_, w)) => w.count += 1,
                None => groups.push((
                    key.clone(),
                    Warning {
                        count: 1,
                        first_variant: row.variant,
                        text: text.clone(),
                    },
                )),
            }
            seen.push(key);
        }
    }
    groups.into_iter().map(|(_, w)| w).collect()
}

/// The groups of several shards' warnings as one sweep's: counts summed, each group's first
/// variant and text those of its earliest variant, ordered by first variant. The same as
/// [`collect`] over all the shards' rows, since no variant is in two shards.
pub fn merge(lists: &[Vec<Warning>]) -> Vec<Warning> {
    // Each group with the place, in its list, of the entry that gave its first variant: the
    // groups one variant starts all come from the one shard that holds it, in its order.
    let mut groups: Vec<(String, usize, Warning)> = Vec::new();
    for (at, w) in lists.iter().flat_map(|l| l.iter().enumerate()) {
        let key = shape(&w.text);
        match groups.iter_mut().find(|(k, _, _)| *k == key) {
            Some((_, place, g)) => {
                g.count += w.count;
                if w.first_variant < g.first_variant {
                    g.first_variant = w.first_variant;
                    g.text = w.text.clone();
                    *place = at;
                }
            }
            None => groups.push((key, at, w.clone())),
        }
    }
    groups.sort_by_key(|(_, place, w)| (w.first_variant, *place));
    groups.into_iter().map(|(_, _, w)| w).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(variant: usize, warnings: &[&str]) -> Row {
        Row {
            variant,
            values: vec![variant as f64],
            outcome: Err("not solved".into()),
            warnings: warnings.iter().map(|s| s.to_string()).collect(),
        }
    }

    #[test]
    fn numbers_are_taken_out_of_the_text_and_nothing_else() {
        assert_eq!(
            shape("t.yaml: key 'period': period 25.5 s is longer than duration -20 s: 80% done"),
            "t.yaml: key 'period': period # s is longer than duration # s: #% done"
        );
        assert_eq!(shape("a-b. .5 x2 joint_3 (-1)"), "a-b. # x2 joint_3 (#)");
    }

    #[test]
    fn alike_warnings_are_one_group_and_shards_merge_into_the_whole() {
        let rows = [
            row(0, &[]),
            row(1, &["mass 3 kg alone", "period 25 s is longer"]),
            row(2, &["period 30 s is longer", "period 30 s is longer"]),
            row(3, &["mass 4 kg alone"]),
            row(4, &["period 35 s is longer"]),
        ];
        let whole = collect(&rows);
        // Variant 1's two groups in its own order, though variant 2 is the one that warns most.
        let expect = [(2, 1, "mass 3 kg alone"), (3, 1, "period 25 s is longer")];
        assert_eq!(whole.len(), 2, "{whole:?}");
        for (w, (count, first, text)) in whole.iter().zip(expect) {
            assert_eq!((w.count, w.first_variant, w.text.as_str()), (count, first, text));
        }
        assert_eq!(
            whole[1].line(),
            "warning: 3 variant(s), first variant 1: period 25 s is longer"
        );
        // Shards 0/2 and 1/2, merged in either order.
        let even: Vec<Row> = rows.iter().filter(|r| r.variant % 2 == 0).cloned().collect();
        let odd: Vec<Row> = rows.iter().filter(|r| r.variant % 2 == 1).cloned().collect();
        assert_eq!(merge(&[collect(&even), collect(&odd)]), whole);
        assert_eq!(merge(&[collect(&odd), collect(&even)]), whole);
    }
}
