//! Error messages in a user's words: Rust type names become what to write, and a mistyped key
//! gets the nearest allowed one ("did you mean `protocol.temperature`?").

/// Levenshtein distance between `a` and `b`, by characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (diagonal + usize::from(ca != cb))
                .min(above + 1)
                .min(row[j] + 1);
            diagonal = above;
        }
    }
    row[b.len()]
}

/// The candidate nearest to `word` when it is close enough to be a typo of it: at most a
/// third of the longer name's characters (1 to 3) edits away. Ties go to the first.
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        .filter(|&(d, c)| {
            d > 0 && d <= (word.chars().count().max(c.chars().count()) / 3).clamp(1, 3)
        })
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// `"; did you mean `KEY`?"` for the dotted `key` (its last part mistyped), or nothing.
pub fn did_you_mean<'a>(key: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let (prefix, last) = match key.rsplit_once('.') {
        Some((p, l)) => (format!("{p}."), l),
        None => (String::new(), key),
    };
    nearest(last, candidates).map_or_else(String::new, |n| format!("; did you mean `{prefix}{n}`?"))
}

/// A deserialisation message about `key` in words: `expected f64` becomes `expected a number
/// (e.g. 1.5)`, and serde's `unknown field `x`, expected one of `a`, `b`` names the nearest
/// allowed key first.
pub(super) fn in_words(message: &str, key: &str) -> String {
    let mut m = message
        .replace("expected f64", "expected a number (e.g. 1.5)")
        .replace("expected f32", "expected a number (e.g. 1.5)")
        .replace("expected i64", "expected an integer");
    if let Some(rest) = m.strip_prefix("unknown field `") {
        let allowed: Vec<&str> = rest.split('`').skip(2).step_by(2).collect();
        let hint = did_you_mean(key, allowed.iter().copied());
        if let Some(end) = rest.find('`').filter(|_| !hint.is_empty()) {
            // `unknown field `x`; did you mean `s.y`? (expected one of …)`
            let field = &rest[..end];
            let tail = rest[end + 1..].trim_start_matches(',').trim();
            m = format!("unknown field `{field}`{hint} ({tail})");
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("temprature", "temperature"), 1);
        assert_eq!(edit_distance("cyclez", "cycles"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn the_nearest_key_is_named_and_far_ones_are_not() {
        let keys = ["kind", "cycles", "temperature", "hot_mcs", "cold_mcs"];
        assert_eq!(nearest("temprature", keys), Some("temperature"));
        assert_eq!(nearest("cyclez", keys), Some("cycles"));
        assert_eq!(nearest("hot", keys), None);
        assert_eq!(nearest("bubbles", keys), None);
        assert_eq!(
            did_you_mean("protocol.temprature", keys),
            "; did you mean `protocol.temperature`?"
        );
        assert_eq!(did_you_mean("shearing", ["protocol", "foam"]), "");
    }

    #[test]
    fn serde_messages_read_as_words() {
        assert_eq!(
            in_words(
                "invalid type: string \"hot\", expected f64",
                "protocol.temperature"
            ),
            "invalid type: string \"hot\", expected a number (e.g. 1.5)"
        );
        assert_eq!(
            in_words(
                "unknown field `temprature`, expected one of `kind`, `temperature`",
                "protocol.temprature"
            ),
            "unknown field `temprature`; did you mean `protocol.temperature`? (expected one of `kind`, `temperature`)"
        );
        // Nothing near: the message as it was.
        let far = "unknown field `zzz`, expected `kind` or `cycles`";
        assert_eq!(in_words(far, "protocol.zzz"), far);
    }
}
