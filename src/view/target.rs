//! Request targets into route segments. Only plain names pass: anything that could name a
//! path outside the runs (dot segments, percent-encoding, backslashes, NUL, empty segments,
//! absolute-form URLs) is refused here, before routing; and no route ever joins a segment
//! into a file path anyway (names are matched against directory listings).

/// A request target that passed the check.
#[derive(Debug, PartialEq, Eq)]
pub struct Target<'a> {
    pub segments: Vec<&'a str>,
    query: Option<&'a str>,
}

impl<'a> Target<'a> {
    /// The target of `url` (`/a/b?k=v`), or `None` when it is not plain.
    pub fn parse(url: &'a str) -> Option<Self> {
        let (path, query) = match url.split_once('?') {
            Some((p, q)) => (p, Some(q)),
            None => (url, None),
        };
        let rest = path.strip_prefix('/')?;
        if query.is_some_and(|q| !q.bytes().all(|b| plain_byte(b) || b == b'=' || b == b'&')) {
            return None;
        }
        if rest.is_empty() {
            return Some(Self {
                segments: Vec::new(),
                query,
            });
        }
        let segments: Vec<&str> = rest.split('/').collect();
        segments
            .iter()
            .all(|s| plain_segment(s))
            .then_some(Self { segments, query })
    }

    /// The query parameter `key` as an unsigned integer (absent or malformed: `None`).
    pub fn number(&self, key: &str) -> Option<u64> {
        self.query?
            .split('&')
            .filter_map(|kv| kv.split_once('='))
            .find(|(k, _)| *k == key)
            .and_then(|(_, v)| digits(v))
    }
}

/// A decimal number without sign or spaces (Rust's `parse` would take a leading `+`).
pub fn digits(s: &str) -> Option<u64> {
    if s.is_empty() || s.len() > 19 || !s.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

fn plain_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'.' || b == b'_' || b == b'-'
}

/// A file or route name: letters, digits, `.`, `_`, `-`, not starting with a dot.
fn plain_segment(s: &str) -> bool {
    !s.is_empty() && s.len() <= 200 && !s.starts_with('.') && s.bytes().all(plain_byte)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_targets_pass() {
        let t = Target::parse("/api/run/3/snapshot/lattice_400.npy").unwrap();
        assert_eq!(
            t.segments,
            ["api", "run", "3", "snapshot", "lattice_400.npy"]
        );
        assert_eq!(Target::parse("/").unwrap().segments.len(), 0);
        let t = Target::parse("/api/live/frame?after=12").unwrap();
        assert_eq!(t.number("after"), Some(12));
        assert_eq!(t.number("from"), None);
    }

    #[test]
    fn anything_that_could_leave_the_runs_is_refused() {
        for bad in [
            "/../config.toml",
            "/api/run/0/snapshot/../config.toml",
            "/%2e%2e/%2e%2e/etc/passwd",
            "/api/run/0/snapshot/..%2F..%2Fconfig.toml",
            "/api/run/0/snapshot/%252e%252e%252fconfig.toml",
            "/api/run/0/snapshot/..\\..\\config.toml",
            "//etc/passwd",
            "/api/run/0/snapshot/.hidden",
            "/api//runs",
            "/api/runs/",
            "/a\0b",
            "etc/passwd",
            "http://127.0.0.1/../x",
            "/api/live/frame?after=%31",
        ] {
            assert_eq!(Target::parse(bad), None, "{bad:?} refused");
        }
        assert_eq!(digits("+1"), None);
        assert_eq!(digits("12"), Some(12));
    }
}
