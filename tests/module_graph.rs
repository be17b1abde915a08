//! The module graph of `src/`: every top-level module stands on one floor of the map in
//! `src/lib.rs`'s documentation, and every path one module writes to another (`crate::x` in the
//! library, `froth::x` in the binary's `src/main.rs` and `src/cli`) points to a lower floor. A
//! newcomer can then read the floors bottom to top and never meet a name from above; no import
//! circle can form. The README's layout names every module too.
//!
//! Only code counts: comments and string literals are blanked first. Sub-modules of one
//! top-level module may use each other freely.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Arrows known to point up, each with the change that removes it. The test fails once one is
/// gone, so that the list empties as they land.
const KNOWN_UPWARD: &[(&str, &str)] = &[];

/// The binary's top-level module: `src/main.rs` and `src/cli`.
const BINARY: &str = "cli";

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The top-level modules as the files say: each `src/x.rs` and `src/x/` (the library's), and
/// the binary's.
fn modules_on_disk() -> BTreeSet<String> {
    let mut modules = BTreeSet::new();
    for entry in fs::read_dir(src()).expect("src/ is readable") {
        let path = entry.expect("src/ entry").path();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        if path.is_dir() || (path.extension().is_some_and(|e| e == "rs") && name != "lib") {
            modules.insert(if name == "main" { BINARY.into() } else { name });
        }
    }
    modules
}

/// The floors of `src/lib.rs`'s map, bottom first: a line `//! Floor N, ...` opens floor N (1,
/// 2, … in order) and each list line after it, ``//! - [`x`]: ...`` or ``//! - `x`: ...``,
/// names one module on it.
fn floors() -> Vec<Vec<String>> {
    let mut floors: Vec<Vec<String>> = Vec::new();
    for (i, line) in read(&src().join("lib.rs")).lines().enumerate() {
        let Some(doc) = line.strip_prefix("//!") else {
            continue;
        };
        let doc = doc.trim_start();
        if let Some(rest) = doc.strip_prefix("Floor ") {
            let n: usize = rest
                .split(|c: char| !c.is_ascii_digit())
                .next()
                .and_then(|d| d.parse().ok())
                .unwrap_or_else(|| panic!("src/lib.rs:{}: a floor without a number", i + 1));
            assert_eq!(
                n,
                floors.len() + 1,
                "src/lib.rs:{}: floors are numbered 1, 2, … in order",
                i + 1
            );
            floors.push(Vec::new());
        } else if let Some(item) = doc.strip_prefix("- ") {
            let name = item.trim_start_matches('[').trim_start_matches('`');
            let name: String = name
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if let Some(floor) = floors.last_mut() {
                floor.push(name);
            }
        }
    }
    assert!(!floors.is_empty(), "src/lib.rs's map declares no floor");
    floors
}

/// Floor of each module.
fn floor_of() -> BTreeMap<String, usize> {
    let mut floor_of = BTreeMap::new();
    for (i, floor) in floors().iter().enumerate() {
        for m in floor {
            assert!(
                floor_of.insert(m.clone(), i + 1).is_none(),
                "src/lib.rs's map names `{m}` twice"
            );
        }
    }
    floor_of
}

/// `text` with its comments, strings and character literals blanked (newlines kept, so line
/// numbers hold).
fn code_only(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let ident = |i: usize| i < c.len() && (c[i].is_alphanumeric() || c[i] == '_');
    let mut out = String::with_capacity(text.len());
    let blank = |out: &mut String, from: usize, to: usize| {
        for &ch in &c[from..to.min(c.len())] {
            out.push(if ch == '\n' { '\n' } else { ' ' });
        }
    };
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        let end = if c[i] == '/' && next == Some('/') {
            (i..c.len()).find(|&j| c[j] == '\n').unwrap_or(c.len())
        } else if c[i] == '/' && next == Some('*') {
            let (mut j, mut depth) = (i, 0);
            while j < c.len() {
                if c[j] == '/' && c.get(j + 1) == Some(&'*') {
                    depth += 1;
                    j += 2;
                } else if c[j] == '*' && c.get(j + 1) == Some(&'/') {
                    depth -= 1;
                    j += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    j += 1;
                }
            }
            j
        } else if c[i] == '"' {
            let mut j = i + 1;
            while j < c.len() && c[j] != '"' {
                j += if c[j] == '\\' { 2 } else { 1 };
            }
            j + 1
        } else if c[i] == 'r'
            && (!ident(i.wrapping_sub(1)) || (c[i - 1] == 'b' && !ident(i.wrapping_sub(2))))
            && matches!(next, Some('"' | '#'))
        {
            let hashes = c[i + 1..].iter().take_while(|&&ch| ch == '#').count();
            if c.get(i + 1 + hashes) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            let mut j = i + 2 + hashes;
            while j < c.len()
                && !(c[j] == '"'
                    && c[j + 1..]
                        .iter()
                        .take(hashes)
                        .filter(|&&h| h == '#')
                        .count()
                        == hashes)
            {
                j += 1;
            }
            j + 1 + hashes
        } else if c[i] == '\'' && next == Some('\\') {
            (i + 3..c.len())
                .find(|&j| c[j] == '\'')
                .map_or(c.len(), |j| j + 1)
        } else if c[i] == '\'' && c.get(i + 2) == Some(&'\'') {
            i + 3
        } else {
            out.push(c[i]);
            i += 1;
            continue;
        };
        blank(&mut out, i, end);
        i = end;
    }
    out
}

/// The first segment of each path `prefix::…` in `code`, with its line: `crate::a::b` gives
/// `a`, `crate::{a::b, c}` gives `a` and `c`.
fn paths_from(code: &str, prefix: &str) -> Vec<(String, usize)> {
    let c: Vec<char> = code.chars().collect();
    let p: Vec<char> = prefix.chars().collect();
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let skip_space = |mut i: usize| {
        while i < c.len() && c[i].is_whitespace() {
            i += 1;
        }
        i
    };
    let word = |i: usize| -> String { c[i..].iter().take_while(|&&ch| ident(ch)).collect() };
    let line = |i: usize| 1 + c[..i].iter().filter(|&&ch| ch == '\n').count();
    let mut found = Vec::new();
    for i in 0..c.len() {
        if !c[i..].starts_with(&p) || (i > 0 && ident(c[i - 1])) {
            continue;
        }
        let j = skip_space(i + p.len());
        if !c[j..].starts_with(&[':', ':']) {
            continue;
        }
        let j = skip_space(j + 2);
        if c.get(j) != Some(&'{') {
            found.push((word(j), line(i)));
            continue;
        }
        // A group: the first word of each item at its top level.
        let (mut k, mut depth, mut item_start) = (j + 1, 1, true);
        while k < c.len() && depth > 0 {
            match c[k] {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 1 => item_start = true,
                ch if ident(ch) && item_start && depth == 1 => {
                    found.push((word(k), line(k)));
                    item_start = false;
                }
                _ => {}
            }
            k += 1;
        }
    }
    found
}

/// What `src/lib.rs` re-exports at the crate's root (`pub use config::Config;` makes
/// `crate::Config` a path into `config`).
fn root_reexports() -> BTreeMap<String, String> {
    let mut names = BTreeMap::new();
    for line in code_only(&read(&src().join("lib.rs"))).lines() {
        let Some(rest) = line.trim().strip_prefix("pub use ") else {
            continue;
        };
        let (module, items) = rest.split_once("::").expect("pub use module::item");
        for item in items
            .trim_end_matches(';')
            .trim_matches(['{', '}'])
            .split(',')
        {
            let name = item.rsplit(" as ").next().unwrap().trim();
            names.insert(name.to_string(), module.trim().to_string());
        }
    }
    names
}

fn rust_files(dir: &Path, files: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("readable directory") {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            rust_files(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

/// Module → module it names → where (`file:line`), self-references and the crate root left out.
type Graph = BTreeMap<String, BTreeMap<String, Vec<String>>>;

fn graph() -> Graph {
    let modules = modules_on_disk();
    let reexports = root_reexports();
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    files.sort();
    let mut graph = Graph::new();
    for file in files {
        let rel = file.strip_prefix(src()).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let from = match first.trim_end_matches(".rs") {
            "lib" => continue,
            "main" => BINARY.to_string(),
            m => m.to_string(),
        };
        // The binary names the library `froth`; its own `crate` is the binary.
        let prefix = if from == BINARY { "froth" } else { "crate" };
        let code = code_only(&read(&file));
        for (name, line) in paths_from(&code, prefix) {
            let to = if modules.contains(&name) {
                name
            } else if let Some(m) = reexports.get(&name) {
                m.clone()
            } else {
                panic!(
                    "src/{}:{line}: `{prefix}::{name}` is neither a module nor a name src/lib.rs re-exports",
                    rel.display()
                );
            };
            if to != from {
                let at = format!("src/{}:{line}", rel.display());
                graph
                    .entry(from.clone())
                    .or_default()
                    .entry(to)
                    .or_default()
                    .push(at);
            }
        }
    }
    graph
}

fn known(from: &str, to: &str) -> bool {
    KNOWN_UPWARD.contains(&(from, to))
}

/// The graph as one line per module, bottom floor first, each arrow with its count.
fn describe(graph: &Graph, floor_of: &BTreeMap<String, usize>) -> String {
    let mut modules: Vec<&String> = floor_of.keys().collect();
    modules.sort_by_key(|m| (floor_of[*m], *m));
    let mut s = String::new();
    for m in modules {
        let arrows: Vec<String> = graph
            .get(m)
            .into_iter()
            .flatten()
            .map(|(to, at)| format!("{to}({})", at.len()))
            .collect();
        s += &format!("  {} {m} -> {}\n", floor_of[m], arrows.join(" "));
    }
    s
}

#[test]
fn every_module_stands_on_one_floor_of_the_map() {
    let on_disk = modules_on_disk();
    let mapped: BTreeSet<String> = floor_of().into_keys().collect();
    let unmapped: Vec<_> = on_disk.difference(&mapped).collect();
    let gone: Vec<_> = mapped.difference(&on_disk).collect();
    assert!(
        unmapped.is_empty() && gone.is_empty(),
        "src/lib.rs's map must name every module of src/ once: missing {unmapped:?}, not in src/ {gone:?}"
    );
    // And the library declares exactly the modules on disk (the binary's aside).
    let declared: BTreeSet<String> = read(&src().join("lib.rs"))
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|m| m.trim_end_matches(';').to_string())
        .collect();
    let library: BTreeSet<String> = on_disk.into_iter().filter(|m| m != BINARY).collect();
    assert_eq!(declared, library, "src/lib.rs's `pub mod` lines");
}

#[test]
fn every_arrow_points_down_the_floors() {
    let floor_of = floor_of();
    let graph = graph();
    println!(
        "floor module -> modules it names (paths):\n{}",
        describe(&graph, &floor_of)
    );
    let mut against = Vec::new();
    for (from, arrows) in &graph {
        for (to, at) in arrows {
            let (f, t) = (floor_of[from], floor_of[to]);
            if t >= f && !known(from, to) {
                against.push(format!(
                    "{from} (floor {f}) names {to} (floor {t}) at {}",
                    at.join(", ")
                ));
            }
        }
    }
    assert!(
        against.is_empty(),
        "arrows against the floors of src/lib.rs (a module may name only modules on lower floors):\n{}",
        against.join("\n")
    );
}

#[test]
fn no_circle_between_modules() {
    let graph = graph();
    // Depth-first search; a back edge closes a circle.
    fn visit<'a>(
        m: &'a str,
        graph: &'a Graph,
        path: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
        circles: &mut Vec<String>,
    ) {
        if let Some(at) = path.iter().position(|p| *p == m) {
            circles.push(format!("{} -> {m}", path[at..].join(" -> ")));
            return;
        }
        if !done.insert(m) {
            return;
        }
        path.push(m);
        for to in graph.get(m).into_iter().flat_map(|a| a.keys()) {
            if !known(m, to) {
                visit(to, graph, path, done, circles);
            }
        }
        path.pop();
    }
    let (mut done, mut circles) = (BTreeSet::new(), Vec::new());
    for m in graph.keys() {
        visit(m, &graph, &mut Vec::new(), &mut done, &mut circles);
    }
    assert!(
        circles.is_empty(),
        "import circles:\n{}",
        circles.join("\n")
    );
}

#[test]
fn each_known_upward_arrow_is_still_there() {
    let graph = graph();
    for (from, to) in KNOWN_UPWARD {
        assert!(
            graph.get(*from).is_some_and(|a| a.contains_key(*to)),
            "{from} no longer names {to}: remove the arrow from KNOWN_UPWARD in tests/module_graph.rs"
        );
    }
}

#[test]
fn the_readme_layout_names_every_module_on_its_own_line_with_its_floor() {
    let readme = read(&src().join("../README.md"));
    let layout = readme
        .split("\n## Layout\n")
        .nth(1)
        .expect("README.md has a ## Layout section");
    let layout = layout.split("\n## ").next().unwrap();
    for (m, floor) in floor_of() {
        let path = if m == BINARY {
            "`src/cli`".to_string()
        } else if src().join(&m).is_dir() {
            format!("`src/{m}`")
        } else {
            format!("`src/{m}.rs`")
        };
        let start = format!("- {path} (");
        let lines: Vec<&str> = layout.lines().filter(|l| l.starts_with(&start)).collect();
        assert_eq!(
            lines.len(),
            1,
            "README.md's layout has {} lines starting `{start}`, one wanted",
            lines.len()
        );
        let written: String = lines[0][start.len()..]
            .trim_start_matches("floor ")
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        assert_eq!(
            written,
            floor.to_string(),
            "README.md's layout puts {path} on floor {written}, src/lib.rs on {floor}"
        );
    }
}

#[test]
fn the_checker_reads_paths_as_the_compiler_does() {
    let code = code_only(
        "use crate::{a::b, c::{d, e}};\n// crate::f\nlet s = \"crate::g\"; let r = r#\"crate::h\"#;\nlet ch = '\"'; crate::i::j(); $crate::k::l!(); my_crate::m;",
    );
    let names: Vec<(String, usize)> = paths_from(&code, "crate");
    let want = [("a", 1), ("c", 1), ("i", 4), ("k", 4)];
    assert_eq!(
        names,
        want.map(|(n, l)| (n.to_string(), l)).to_vec(),
        "{code}"
    );
}
