//! Every public item of the library carries an example that runs as a doctest.
//!
//! This test reads the crate's own sources (`src/**/*.rs`) and checks that each public type,
//! trait, function, method, constant and type alias — and each method declared in a public
//! trait — has a fenced code block (```) in its doc comment. `cargo test --doc` then runs those
//! blocks. Items in `#[cfg(test)]` modules and `pub(crate)`/`pub(super)` items are not public and
//! are skipped. The scan is line based and relies on `rustfmt` layout (one item header per line),
//! which `.ci/run` enforces with `cargo fmt --check`.
//!
//! On failure the message lists every item without an example as `file:line: name`.

use std::fs;
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> =
        fs::read_dir(dir).expect("src/ is readable").map(|e| e.expect("directory entry").path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Net `{` minus `}` on a line, ignoring line comments, string and char literals (enough for
/// rustfmt-formatted code).
fn brace_balance(line: &str) -> i64 {
    let code = line.split("//").next().unwrap_or("");
    let mut depth = 0;
    let mut in_str = false;
    let mut prev = ' ';
    let chars: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if in_str {
            if c == '"' && prev != '\\' {
                in_str = false;
            }
        } else if c == '"' {
            in_str = true;
        } else if c == '\'' && i + 2 < chars.len() && chars[i + 2] == '\'' {
            i += 2; // a char literal such as '{'
        } else if c == '{' {
            depth += 1;
        } else if c == '}' {
            depth -= 1;
        }
        prev = if prev == '\\' && c == '\\' { ' ' } else { c };
        i += 1;
    }
    depth
}

/// The name of a public item declared on this (trimmed) line, if any.
fn public_item(line: &str) -> Option<String> {
    let mut rest = line.strip_prefix("pub ")?;
    for qualifier in ["const fn ", "unsafe fn ", "const unsafe fn "] {
        if let Some(r) = rest.strip_prefix(qualifier) {
            return Some(name_of(r));
        }
    }
    for kind in ["fn ", "struct ", "enum ", "trait ", "type ", "const ", "static "] {
        if let Some(r) = rest.strip_prefix(kind) {
            rest = r;
            return Some(name_of(rest));
        }
    }
    None
}

fn name_of(rest: &str) -> String {
    rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect()
}

/// Whether the doc comment directly above `lines[index]` (attributes in between allowed)
/// contains a fenced code block.
fn has_example(lines: &[&str], index: usize) -> bool {
    let mut j = index;
    while j > 0 {
        j -= 1;
        let l = lines[j].trim();
        if l.starts_with("///") {
            if l.contains("```") {
                return true;
            }
        } else if l == ")]" {
            // The end of an attribute rustfmt split over several lines: skip to its start.
            while j > 0 && !lines[j].trim().starts_with("#[") {
                j -= 1;
            }
        } else if !(l.starts_with("#[") || l.starts_with("#![") || l.ends_with(")]") || l.ends_with(',')) {
            return false;
        }
    }
    false
}

/// Whether the item at `lines[index]` carries `#[doc(hidden)]` (a crate-private switch of a
/// public trait, or a type only the crate can name): not part of the documented API.
fn is_hidden(lines: &[&str], index: usize) -> bool {
    lines[..index]
        .iter()
        .rev()
        .map(|l| l.trim())
        .take_while(|l| l.starts_with("#[") || l.starts_with("///"))
        .any(|l| l == "#[doc(hidden)]")
}

#[test]
fn every_public_item_has_a_doctest() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    let mut missing = Vec::new();
    let mut checked = 0;
    for file in &files {
        let text = fs::read_to_string(file).expect("source is UTF-8");
        let lines: Vec<&str> = text.lines().collect();
        let mut depth: i64 = 0;
        // Depth at which a skipped region (test module) or a public trait's body starts.
        let mut skip_until: Option<i64> = None;
        let mut trait_body: Option<i64> = None;
        let mut pending_trait: Option<i64> = None;
        let mut pending_cfg_test = false;
        for (i, raw) in lines.iter().enumerate() {
            let line = raw.trim();
            let before = depth;
            depth += brace_balance(raw);
            if let Some(d) = skip_until {
                if depth <= d {
                    skip_until = None;
                }
                continue;
            }
            if line.starts_with("#[cfg(test)]") {
                pending_cfg_test = true;
                continue;
            }
            if pending_cfg_test && !line.starts_with("#[") {
                pending_cfg_test = false;
                if depth > before {
                    skip_until = Some(before);
                }
                continue;
            }
            if let Some(d) = pending_trait
                && depth > d
            {
                trait_body = Some(d);
                pending_trait = None;
                continue;
            }
            if let Some(d) = trait_body {
                if depth <= d && before > d {
                    trait_body = None;
                } else if before == d + 1 && (line.starts_with("fn ") || line.starts_with("unsafe fn ")) {
                    checked += 1;
                    let name = name_of(line.trim_start_matches("unsafe ").trim_start_matches("fn "));
                    if !has_example(&lines, i) && !is_hidden(&lines, i) {
                        missing.push(format!("{}:{}: {name} (trait method)", rel(file), i + 1));
                    }
                    continue;
                }
            }
            if let Some(name) = public_item(line) {
                checked += 1;
                if !has_example(&lines, i) && !is_hidden(&lines, i) {
                    missing.push(format!("{}:{}: {name}", rel(file), i + 1));
                }
                if line.starts_with("pub trait ") {
                    if depth > before {
                        trait_body = Some(before);
                    } else {
                        pending_trait = Some(before);
                    }
                }
            }
        }
    }
    assert!(checked > 100, "the scan found only {checked} public items: is the parser broken?");
    assert!(
        missing.is_empty(),
        "{} of {checked} public items have no example in their doc comment:\n{}",
        missing.len(),
        missing.join("\n")
    );
}

fn rel(file: &Path) -> String {
    file.strip_prefix(env!("CARGO_MANIFEST_DIR")).unwrap_or(file).display().to_string()
}
