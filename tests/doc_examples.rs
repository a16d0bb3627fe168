//! Every public item of the library that does something carries an example that runs as a
//! doctest, and every example shows something.
//!
//! This test reads the crate's own sources (`src/**/*.rs`) and checks that
//! - each public type, trait, function, method, constant and type alias — and each method
//!   declared in a public trait — has a fenced code block (```) in its doc comment, except plain
//!   getters (`fn name(&self) -> …`, no other argument), whose one-line docs say what they return
//!   and for which an example would only echo a constructor or setter;
//! - every such example asserts something (`assert!`, `assert_eq!`, …): `cargo test --doc` runs
//!   the blocks, and an example without an assertion checks nothing;
//! - a getter's example, if it has one, is not an echo: not every assertion of it may be
//!   `assert_eq!(… .name(), v)` with `v` written earlier in the example (as in
//!   `assert_eq!(s.with_count(10)?.count(), Some(10))`). Examples that relate the value to
//!   something else (a derived quantity, a default, a unit conversion) pass.
//!
//! Items in `#[cfg(test)]` modules and `pub(crate)`/`pub(super)` items are not public and are
//! skipped. The scan is line based and relies on `rustfmt` layout (one item header per line),
//! which `.ci/run` enforces with `cargo fmt --check`.
//!
//! On failure the message lists every offending item as `file:line: name (reason)`.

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

/// The code lines of the fenced blocks in the doc comment directly above `lines[index]`
/// (attributes in between allowed), hidden `# ` lines included; `None` without a fence.
fn example(lines: &[&str], index: usize) -> Option<Vec<String>> {
    let mut j = index;
    let mut doc = Vec::new();
    while j > 0 {
        j -= 1;
        let l = lines[j].trim();
        if let Some(d) = l.strip_prefix("///") {
            doc.push(d.trim());
        } else if l == ")]" {
            // The end of an attribute rustfmt split over several lines: skip to its start.
            while j > 0 && !lines[j].trim().starts_with("#[") {
                j -= 1;
            }
        } else if !(l.starts_with("#[") || l.starts_with("#![") || l.ends_with(")]") || l.ends_with(',')) {
            break;
        }
    }
    doc.reverse();
    let mut code = Vec::new();
    let (mut fences, mut inside) = (0, false);
    for d in doc {
        if d.starts_with("```") {
            fences += 1;
            inside = !inside;
        } else if inside {
            code.push(d.strip_prefix("# ").unwrap_or(d).to_string());
        }
    }
    (fences > 0).then_some(code)
}

/// The name of a plain getter declared on this (trimmed) line: `[pub] [const] fn name(&self)`
/// with no other argument.
fn getter(line: &str) -> Option<String> {
    let rest = line.strip_prefix("pub ").unwrap_or(line);
    let rest = rest.strip_prefix("const ").unwrap_or(rest);
    let rest = rest.strip_prefix("fn ")?;
    let name = name_of(rest);
    let after = rest[name.len()..].trim_start_matches(|c| c != '(');
    after.starts_with("(&self)").then_some(name)
}

/// Splits `a, b` at its first top-level comma.
fn split_top_comma(args: &str) -> Option<(&str, &str)> {
    let mut depth = 0_i32;
    for (i, c) in args.char_indices() {
        match c {
            '(' | '[' | '{' | '<' => depth += 1,
            ')' | ']' | '}' | '>' => depth -= 1,
            ',' if depth == 0 => return Some((&args[..i], &args[i + 1..])),
            _ => {}
        }
    }
    None
}

/// `text` contains `value` as a whole literal or expression (not inside a longer number or
/// name; a type suffix such as `_f64` may follow).
fn mentions(text: &str, value: &str) -> bool {
    let word = |c: char| c.is_alphanumeric() || c == '.' || c == '_';
    let mut from = 0;
    while let Some(k) = text[from..].find(value) {
        let (start, end) = (from + k, from + k + value.len());
        let before_ok = !text[..start].chars().next_back().is_some_and(word);
        let tail = &text[end..];
        let after_ok = !tail.chars().next().is_some_and(word) || tail.starts_with('_');
        if before_ok && after_ok {
            return true;
        }
        from = end;
    }
    false
}

/// Whether every assertion of a getter `name`'s example echoes a value written earlier in it.
fn is_echo(name: &str, code: &[String]) -> bool {
    let call = format!(".{name}()");
    let mut asserts = 0;
    for (i, line) in code.iter().enumerate() {
        let l = line.trim();
        if !l.starts_with("assert") {
            continue;
        }
        asserts += 1;
        let echo = (|| {
            let args = l.strip_prefix("assert_eq!(")?;
            let args = args.split(" //").next()?.trim().strip_suffix(");")?;
            let (lhs, rhs) = split_top_comma(args)?;
            let lhs = lhs.trim();
            if !lhs.ends_with(&call) {
                return None;
            }
            let mut v = rhs.trim().trim_start_matches('&');
            if let Some(inner) = v.strip_prefix("Some(").and_then(|x| x.strip_suffix(')')) {
                v = inner.trim_start_matches('&');
            }
            let v = v.strip_suffix("[..]").unwrap_or(v);
            let earlier = format!("{}\n{lhs}", code[..i].join("\n"));
            (!v.is_empty() && mentions(&earlier, v)).then_some(())
        })()
        .is_some();
        if !echo {
            return false;
        }
    }
    asserts > 0
}

/// What is wrong with the example of the item `name` declared on `lines[index]`, if anything.
fn example_problem(lines: &[&str], index: usize, name: &str) -> Option<&'static str> {
    if is_hidden(lines, index) {
        return None;
    }
    let is_getter = getter(lines[index].trim()).is_some();
    match example(lines, index) {
        None if is_getter => None,
        None => Some("no example"),
        Some(code) if !code.iter().any(|l| l.contains("assert")) => Some("example asserts nothing"),
        Some(code) if is_getter && is_echo(name, &code) => Some("getter example only echoes its input"),
        Some(_) => None,
    }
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
                    if let Some(why) = example_problem(&lines, i, &name) {
                        missing.push(format!("{}:{}: {name} (trait method: {why})", rel(file), i + 1));
                    }
                    continue;
                }
            }
            if let Some(name) = public_item(line) {
                checked += 1;
                if let Some(why) = example_problem(&lines, i, &name) {
                    missing.push(format!("{}:{}: {name} ({why})", rel(file), i + 1));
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
        "{} of {checked} public items lack a useful example in their doc comment:\n{}",
        missing.len(),
        missing.join("\n")
    );
}

fn rel(file: &Path) -> String {
    file.strip_prefix(env!("CARGO_MANIFEST_DIR")).unwrap_or(file).display().to_string()
}

/// The rules themselves, on small sources: a getter may go without an example, an echo is
/// refused, an example relating the value to something else passes, functions need one.
#[test]
fn the_rules_on_examples() {
    let src = |doc: &str, item: &str| format!("{doc}\n{item}");
    let check = |text: &str, name: &str| {
        let lines: Vec<&str> = text.lines().collect();
        example_problem(&lines, lines.len() - 1, name)
    };
    let getter = "    pub fn count(&self) -> Option<u64> {";
    assert_eq!(check(&src("    /// The count.", getter), "count"), None);
    let echo = "    /// ```\n    /// let s = Schedule::new(0.0_f64, 0.1)?;\n    /// assert_eq!(s.with_count(10)?.count(), Some(10));\n    /// ```";
    assert_eq!(check(&src(echo, getter), "count"), Some("getter example only echoes its input"));
    let useful = "    /// ```\n    /// let s: Summary<f64> = (0..25).map(f64::from).collect();\n    /// assert_eq!(s.count(), 25);\n    /// ```";
    assert_eq!(check(&src(useful, getter), "count"), None);
    let silent = "    /// ```\n    /// let s = Schedule::new(0.0_f64, 0.1)?;\n    /// ```";
    assert_eq!(check(&src(silent, getter), "count"), Some("example asserts nothing"));
    let function = "pub fn cadence(interval: f64, period: f64) -> f64 {";
    assert_eq!(check(&src("/// The cadence.", function), "cadence"), Some("no example"));
    let echo_literal = "/// ```\n/// let v = Sinusoid::new(15e-6_f64, 2.0, 0.0)?;\n/// assert_eq!(v.amplitude(), 15e-6);\n/// ```";
    assert_eq!(
        check(&src(echo_literal, "pub fn amplitude(&self) -> T {"), "amplitude"),
        Some("getter example only echoes its input")
    );
    let derived =
        "/// ```\n/// let v = Sinusoid::new(1.0_f64, 4.0, 0.0)?;\n/// assert_eq!(v.period(), 0.25);\n/// ```";
    assert_eq!(check(&src(derived, "pub fn period(&self) -> T {"), "period"), None);
}
