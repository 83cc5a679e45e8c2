//! The crate's module graph has no cycle: no file module imports, directly or through others, a
//! module that imports it.
//!
//! Every `src/**/*.rs` file is a module (`src/a/mod.rs` and `src/a.rs` are `a`). An edge A → B is
//! a path in A that names B: a `use crate::…`, `use super::…`, `use self::…` or `use child::…`
//! (a module A declares), or the same written inline (`crate::x::y::f(..)`). A path names the
//! deepest file module it reaches: `crate::world::World` names `src/world/mod.rs` (which
//! re-exports it), `crate::world::world::World` names `src/world/world.rs`. Paths inside a
//! file's inline modules (`mod tests { use super::*; }`) count from where they stand, so an
//! inline module's `super` is its own file: no edge.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A token of Rust source, as far as paths are concerned.
#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    /// `::`
    Colons,
    Punct(char),
}

/// The tokens of `src`, without comments, string and character literals, lifetimes and
/// numbers.
fn lex(src: &str) -> Vec<Tok> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let n = c.len();
    // Skips a string body starting after its opening quote; raw strings end at `"` + `hashes` #.
    let skip_str = |mut i: usize, raw: Option<usize>| -> usize {
        while i < n {
            match raw {
                None if c[i] == '\\' => i += 2,
                None if c[i] == '"' => return i + 1,
                Some(h) if c[i] == '"' && (0..h).all(|k| c.get(i + 1 + k) == Some(&'#')) => {
                    return i + 1 + h
                }
                _ => i += 1,
            }
        }
        n
    };
    while i < n {
        let ch = c[i];
        if ch == '/' && c.get(i + 1) == Some(&'/') {
            while i < n && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            while i < n {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if ch == '"' {
            i = skip_str(i + 1, None);
        } else if ch == '\'' {
            if c.get(i + 1) == Some(&'\\') {
                // An escaped character literal.
                i += 2;
                while i < n && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if c.get(i + 2) == Some(&'\'') {
                i += 3;
            } else {
                // A lifetime or label.
                i += 1;
                while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
            }
        } else if ch.is_ascii_digit() {
            while i < n
                && (c[i].is_alphanumeric()
                    || c[i] == '_'
                    || (c[i] == '.' && c.get(i + 1).is_some_and(|d| d.is_ascii_digit())))
            {
                i += 1;
            }
        } else if ch.is_alphabetic() || ch == '_' {
            let s = i;
            while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let word: String = c[s..i].iter().collect();
            let raw_prefix = word == "r" || word == "br" || word == "cr";
            if raw_prefix && (c.get(i) == Some(&'"') || c.get(i) == Some(&'#')) {
                let mut h = 0;
                while c.get(i) == Some(&'#') {
                    h += 1;
                    i += 1;
                }
                if c.get(i) == Some(&'"') {
                    i = skip_str(i + 1, Some(h));
                    continue;
                }
                // `r#ident`: a raw identifier.
                let s = i;
                while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
                out.push(Tok::Ident(c[s..i].iter().collect()));
                continue;
            }
            if (word == "b" || word == "c") && c.get(i) == Some(&'"') {
                i = skip_str(i + 1, None);
                continue;
            }
            if word == "b" && c.get(i) == Some(&'\'') {
                i += 1;
                if c.get(i) == Some(&'\\') {
                    i += 1;
                }
                while i < n && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
                continue;
            }
            out.push(Tok::Ident(word));
        } else if ch == ':' && c.get(i + 1) == Some(&':') {
            out.push(Tok::Colons);
            i += 2;
        } else if ch.is_whitespace() {
            i += 1;
        } else {
            out.push(Tok::Punct(ch));
            i += 1;
        }
    }
    out
}

/// The module path of a file under `src`: `lib.rs` → [], `a/mod.rs` and `a.rs` → [a], `a/b.rs`
/// → [a, b].
fn module_of(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().expect("a file name");
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && !(parts.is_empty() && (stem == "lib" || stem == "main")) {
        parts.push(stem.to_string());
    }
    parts
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("readable src")
        .map(|e| e.expect("entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The leaf paths of the use tree starting at `toks[*i]` (after `use`), each prefixed by
/// `prefix`; `*i` ends past the tree.
fn use_tree(toks: &[Tok], i: &mut usize, prefix: &[String], out: &mut Vec<Vec<String>>) {
    let mut path = prefix.to_vec();
    loop {
        match toks.get(*i) {
            Some(Tok::Colons) => *i += 1,
            Some(Tok::Ident(s)) if s == "as" => {
                *i += 2; // the alias
                out.push(path);
                return;
            }
            Some(Tok::Ident(s)) => {
                if s == "self" && !path.is_empty() {
                    // `a::{self, ..}`: `a` itself.
                } else {
                    path.push(s.clone());
                }
                *i += 1;
            }
            Some(Tok::Punct('*')) => {
                *i += 1;
                out.push(path);
                return;
            }
            Some(Tok::Punct('{')) => {
                *i += 1;
                loop {
                    match toks.get(*i) {
                        Some(Tok::Punct('}')) => {
                            *i += 1;
                            return;
                        }
                        Some(Tok::Punct(',')) => *i += 1,
                        None => return,
                        _ => use_tree(toks, i, &path, out),
                    }
                }
            }
            _ => {
                out.push(path);
                return;
            }
        }
    }
}

struct Graph {
    files: BTreeMap<Vec<String>, PathBuf>,
    edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
}

/// The deepest file module that the absolute path `segs` reaches.
fn resolve(files: &BTreeMap<Vec<String>, PathBuf>, segs: &[String]) -> Vec<String> {
    let mut m: Vec<String> = Vec::new();
    for s in segs {
        let mut next = m.clone();
        next.push(s.clone());
        if files.contains_key(&next) {
            m = next;
        } else {
            break;
        }
    }
    m
}

/// `path` as written in module `here` (a file module plus its inline modules) made absolute:
/// `crate`, `super`, `self` and a first segment that is a child module of `here`; None for a
/// path into another crate.
fn absolute(
    files: &BTreeMap<Vec<String>, PathBuf>,
    here: &[String],
    children: &BTreeSet<String>,
    path: &[String],
) -> Option<Vec<String>> {
    let first = path.first()?;
    let mut at: Vec<String>;
    let mut rest = path;
    if first == "crate" {
        at = Vec::new();
        rest = &path[1..];
    } else if first == "self" || first == "super" {
        at = here.to_vec();
        while let Some(s) = rest.first() {
            if s == "self" {
                rest = &rest[1..];
            } else if s == "super" {
                at.pop()?;
                rest = &rest[1..];
            } else {
                break;
            }
        }
    } else if children.contains(first) {
        at = here.to_vec();
    } else {
        return None;
    }
    at.extend(rest.iter().cloned());
    let _ = files;
    Some(at)
}

fn build(src: &Path) -> Graph {
    let mut paths = Vec::new();
    rust_files(src, &mut paths);
    let files: BTreeMap<Vec<String>, PathBuf> = paths
        .iter()
        .map(|p| {
            (
                module_of(p.strip_prefix(src).expect("under src")),
                p.clone(),
            )
        })
        .collect();
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (module, path) in &files {
        let text = std::fs::read_to_string(path).expect("readable file");
        let toks = lex(&text);
        // Child modules per inline depth: the file's `mod x;` and each inline module's own.
        let mut file_children = BTreeSet::new();
        for w in toks.windows(3) {
            if let [Tok::Ident(m), Tok::Ident(name), Tok::Punct(';')] = w {
                if m == "mod" {
                    file_children.insert(name.clone());
                }
            }
        }
        let mut out = BTreeSet::new();
        // The inline modules open at each point: (name, brace depth inside it).
        let mut inline: Vec<(String, usize)> = Vec::new();
        let mut depth = 0usize;
        let mut i = 0;
        while i < toks.len() {
            let mut here = module.clone();
            here.extend(inline.iter().map(|m| m.0.clone()));
            let children = if inline.is_empty() {
                file_children.clone()
            } else {
                BTreeSet::new()
            };
            let mut add = |p: &[String]| {
                if let Some(abs) = absolute(&files, &here, &children, p) {
                    let target = resolve(&files, &abs);
                    if &target != module {
                        out.insert(target);
                    }
                }
            };
            match &toks[i] {
                Tok::Ident(k) if k == "mod" => {
                    if let (Some(Tok::Ident(name)), Some(Tok::Punct('{'))) =
                        (toks.get(i + 1), toks.get(i + 2))
                    {
                        depth += 1;
                        inline.push((name.clone(), depth));
                        i += 3;
                        continue;
                    }
                    i += 1;
                }
                Tok::Ident(k) if k == "use" => {
                    i += 1;
                    let mut leaves = Vec::new();
                    use_tree(&toks, &mut i, &[], &mut leaves);
                    for l in &leaves {
                        add(l);
                    }
                }
                Tok::Ident(s)
                    if matches!(toks.get(i + 1), Some(Tok::Colons))
                        && !matches!(i.checked_sub(1).map(|k| &toks[k]), Some(Tok::Colons)) =>
                {
                    // An inline path: its segments up to the first non-identifier.
                    let mut p = vec![s.clone()];
                    let mut k = i + 1;
                    while let (Some(Tok::Colons), Some(Tok::Ident(x))) =
                        (toks.get(k), toks.get(k + 1))
                    {
                        p.push(x.clone());
                        k += 2;
                    }
                    add(&p);
                    i = k;
                }
                Tok::Punct('{') => {
                    depth += 1;
                    i += 1;
                }
                Tok::Punct('}') => {
                    if inline.last().is_some_and(|m| m.1 == depth) {
                        inline.pop();
                    }
                    depth = depth.saturating_sub(1);
                    i += 1;
                }
                _ => i += 1,
            }
        }
        edges.insert(module.clone(), out);
    }
    Graph { files, edges }
}

fn name(m: &[String]) -> String {
    if m.is_empty() {
        "crate".to_string()
    } else {
        format!("crate::{}", m.join("::"))
    }
}

/// The strongly connected components of more than one module (Tarjan).
fn cycles(g: &Graph) -> Vec<Vec<Vec<String>>> {
    struct T<'a> {
        g: &'a Graph,
        index: BTreeMap<&'a Vec<String>, usize>,
        low: BTreeMap<&'a Vec<String>, usize>,
        stack: Vec<&'a Vec<String>>,
        on: BTreeSet<&'a Vec<String>>,
        out: Vec<Vec<Vec<String>>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a Vec<String>) {
        let k = t.index.len();
        t.index.insert(v, k);
        t.low.insert(v, k);
        t.stack.push(v);
        t.on.insert(v);
        for w in &t.g.edges[v] {
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low.get_mut(v).expect("visited");
                *lv = (*lv).min(lw);
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low.get_mut(v).expect("visited");
                *lv = (*lv).min(iw);
            }
        }
        if t.low[v] == t.index[v] {
            let mut scc = Vec::new();
            loop {
                let w = t.stack.pop().expect("on the stack");
                t.on.remove(w);
                scc.push(w.clone());
                if w == v {
                    break;
                }
            }
            if scc.len() > 1 {
                scc.sort();
                t.out.push(scc);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in g.edges.keys() {
        if !t.index.contains_key(v) {
            visit(&mut t, v);
        }
    }
    t.out
}

/// One cycle through the first module of `scc`, by a breadth-first search inside it.
fn one_cycle(g: &Graph, scc: &[Vec<String>]) -> Vec<Vec<String>> {
    let inside: BTreeSet<&Vec<String>> = scc.iter().collect();
    let start = &scc[0];
    let mut prev: BTreeMap<&Vec<String>, &Vec<String>> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for w in &g.edges[v] {
            if w == start {
                let mut path = vec![v.clone()];
                let mut x = v;
                while x != start {
                    x = prev[x];
                    path.push(x.clone());
                }
                path.reverse();
                path.push(start.clone());
                return path;
            }
            if inside.contains(w) && !prev.contains_key(w) {
                prev.insert(w, v);
                queue.push_back(w);
            }
        }
    }
    Vec::new()
}

#[test]
fn the_module_graph_has_no_cycle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let g = build(&src);
    assert!(g.files.len() > 10, "found the crate's files");
    let found = cycles(&g);
    let mut report = String::new();
    for scc in &found {
        let files: Vec<String> = scc
            .iter()
            .map(|m| {
                g.files[m]
                    .strip_prefix(&src)
                    .expect("under src")
                    .display()
                    .to_string()
            })
            .collect();
        let cycle: Vec<String> = one_cycle(&g, scc).iter().map(|m| name(m)).collect();
        report += &format!(
            "\n{} modules import each other: {}\n  e.g. {}",
            scc.len(),
            files.join(", "),
            cycle.join(" -> ")
        );
    }
    assert!(found.is_empty(), "import cycles:{report}");
}

/// Every module `from` reaches through its imports (itself excluded unless on a cycle).
fn reach(g: &Graph, from: &[String]) -> BTreeSet<Vec<String>> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![from.to_vec()];
    while let Some(m) = todo.pop() {
        for w in &g.edges[&m] {
            if seen.insert(w.clone()) {
                todo.push(w.clone());
            }
        }
    }
    seen
}

/// The pair geometry is a function of shapes and poses: nothing in `contact` reaches the world
/// (`world/world.rs`), the pipeline or the apparatus controls.
#[test]
fn contact_geometry_does_not_reach_the_world() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let g = build(&src);
    let world = vec!["world".to_string(), "world".to_string()];
    let mut bad = Vec::new();
    for m in g
        .files
        .keys()
        .filter(|m| m.first().is_some_and(|f| f == "contact"))
    {
        for r in reach(&g, m) {
            let pipeline = r.first().is_some_and(|f| f == "pipeline");
            let control = r
                .last()
                .is_some_and(|l| l.ends_with("_control") || l == "insertion");
            if r == world || pipeline || control {
                bad.push(format!("{} -> {}", name(m), name(&r)));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "contact modules that reach the world:\n{}",
        bad.join("\n")
    );
}

/// The resolver itself: re-exports, `super` in inline modules, use trees, inline paths.
#[test]
fn paths_resolve_to_the_file_modules_they_name() {
    let dir = std::env::temp_dir().join(format!("layout_probe_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("a")).unwrap();
    let write = |p: &str, s: &str| std::fs::write(dir.join(p), s).unwrap();
    write("lib.rs", "pub mod a;\npub mod b;\nmod c;\n");
    write("a/mod.rs", "mod x;\nmod y;\npub use x::X;\n");
    // x names y through a use tree; y names a/mod.rs through its re-export: a cycle.
    write(
        "a/x.rs",
        "use super::{y::{self, Y}, y::Y as Why};\npub struct X;\n\
         #[cfg(test)]\nmod tests { use super::*; use super::super::y::Y; }\n",
    );
    write(
        "a/y.rs",
        "// use crate::c;\nfn f() { let _ = \"crate::b\"; crate::a::X; }\n",
    );
    write("b.rs", "fn g() { crate::c::h(); }\n");
    write(
        "c.rs",
        "pub fn h() { let _ = 'x'; let _: &'static str = r#\"crate::b\"#; }\n",
    );
    let g = build(&dir);
    let m = |s: &str| -> Vec<String> {
        s.split("::")
            .filter(|x| !x.is_empty())
            .map(String::from)
            .collect()
    };
    let e = |s: &str| g.edges[&m(s)].iter().map(|v| name(v)).collect::<Vec<_>>();
    assert_eq!(e(""), Vec::<String>::new());
    assert_eq!(e("a"), ["crate::a::x"]);
    assert_eq!(e("a::x"), ["crate::a::y"]);
    assert_eq!(e("a::y"), ["crate::a"]);
    assert_eq!(e("b"), ["crate::c"]);
    assert_eq!(e("c"), Vec::<String>::new());
    let found = cycles(&g);
    assert_eq!(found.len(), 1);
    assert_eq!(found[0], [m("a"), m("a::x"), m("a::y")]);
    assert_eq!(one_cycle(&g, &found[0]).len(), 4);
    let _ = std::fs::remove_dir_all(&dir);
}
