//! Drift check between the hand-written header `include/pseudonoise.h` and the Rust sources of
//! this crate: every exported function (`extern "C" fn pn_*`), every `#[repr(C)]` struct and
//! every `PN_*` constant must appear on both sides with the same C spelling, parameter names
//! and values. The Rust side is read from `src/*.rs` (not from a list kept by hand), so adding,
//! removing or changing an export without the header fails here. Layout is pinned by the C
//! compiler (`tests/c_program.rs` builds the C test against the header with `-Werror`) and by
//! the size checks below.

use std::collections::BTreeMap;
use std::path::Path;

/// Strips `/* */` and `//` comments.
fn strip_comments(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    loop {
        let block = rest.find("/*");
        let line = rest.find("//");
        match (block, line) {
            (Some(b), l) if l.is_none_or(|l| b < l) => {
                out.push_str(&rest[..b]);
                let end = rest[b..].find("*/").map_or(rest.len(), |e| b + e + 2);
                rest = &rest[end..];
            }
            (_, Some(l)) => {
                out.push_str(&rest[..l]);
                rest = rest[l..].find('\n').map_or("", |e| &rest[l + e..]);
            }
            _ => {
                out.push_str(rest);
                return out;
            }
        }
    }
}

/// Collapses whitespace and glues `*` to the type: `const pn_tone *` → `const pn_tone*`.
fn norm_c_type(t: &str) -> String {
    let t = t.replace('*', " * ");
    let words: Vec<&str> = t.split_whitespace().collect();
    let mut out = String::new();
    for w in words {
        if w == "*" {
            out.push('*');
        } else {
            if !out.is_empty() {
                out.push(' ');
            }
            out.push_str(w);
        }
    }
    out
}

/// Splits a C declaration `const pn_tone *tone` into (`const pn_tone*`, `tone`).
fn c_decl(d: &str) -> (String, String) {
    let d = d.trim();
    let split = d.rfind(|c: char| !(c.is_alphanumeric() || c == '_')).expect("a declaration has a type");
    (norm_c_type(&d[..=split]), d[split + 1..].to_owned())
}

/// `PnFooBar` → `pn_foo_bar`.
fn snake(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// The C spelling of a Rust FFI type.
fn rust_to_c(t: &str) -> String {
    let t = t.trim();
    if let Some(rest) = t.strip_prefix("*const") {
        return format!("const {}*", rust_to_c(rest)).replace("* *", "**").replace("const const", "const");
    }
    if let Some(rest) = t.strip_prefix("*mut") {
        return format!("{}*", rust_to_c(rest));
    }
    match t {
        "f64" => "double".to_owned(),
        "i32" => "int32_t".to_owned(),
        "u32" => "uint32_t".to_owned(),
        "i64" => "int64_t".to_owned(),
        "u64" => "uint64_t".to_owned(),
        "usize" => "size_t".to_owned(),
        "c_char" => "char".to_owned(),
        _ if t.starts_with("Pn") => snake(t),
        _ => panic!("no C spelling for the Rust type `{t}`: extend tests/header.rs"),
    }
}

/// Splits at top-level commas (none of our types nest commas, but arrays hold `;`).
fn params(list: &str) -> Vec<&str> {
    list.split(',').map(str::trim).filter(|p| !p.is_empty() && *p != "void").collect()
}

#[derive(Debug, Default, PartialEq)]
struct Api {
    /// name → (return type, [(type, parameter name)]).
    functions: BTreeMap<String, (String, Vec<(String, String)>)>,
    /// name → [(type, field name, array length)]; opaque structs have no fields.
    structs: BTreeMap<String, Vec<(String, String, Option<usize>)>>,
    constants: BTreeMap<String, i64>,
}

fn parse_header(text: &str) -> Api {
    let text: String = strip_comments(text)
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n");
    let text = text.replace("extern \"C\" {", "").replace('}', " } ");
    let mut api = Api::default();
    // Statements end with `;`, but struct and enum bodies contain `;`/`,`: handle blocks first.
    let mut rest = text.as_str();
    let mut outside = String::new();
    while let Some(start) = rest.find("typedef") {
        outside.push_str(&rest[..start]);
        let after = &rest[start..];
        let head_end = after.find([';', '{']).expect("a typedef ends");
        let head = &after[..head_end];
        if after.as_bytes()[head_end] == b';' {
            // `typedef struct pn_mekf pn_mekf;`: an opaque handle.
            let words: Vec<&str> = head.split_whitespace().collect();
            assert_eq!(words.len(), 4, "unexpected typedef `{head}`");
            assert_eq!(words[2], words[3]);
            api.structs.insert(words[2].to_owned(), Vec::new());
            rest = &after[head_end + 1..];
            continue;
        }
        let body_end = after.find('}').expect("a body ends");
        let body = &after[head_end + 1..body_end];
        let tail_end = after[body_end..].find(';').expect("typedef ends") + body_end;
        let alias = after[body_end + 1..tail_end].trim();
        let words: Vec<&str> = head.split_whitespace().collect();
        assert_eq!(words.get(2), Some(&alias), "typedef `{head}` must be named as its alias");
        match words[1] {
            "enum" => {
                for item in body.split(',') {
                    let (name, value) = item.split_once('=').expect("enumerators have explicit values");
                    api.constants.insert(name.trim().to_owned(), value.trim().parse().expect("an integer"));
                }
            }
            "struct" => {
                let fields = body
                    .split(';')
                    .filter(|f| !f.trim().is_empty())
                    .map(|f| {
                        let f = f.trim();
                        let (decl, len) = match f.split_once('[') {
                            Some((d, n)) => {
                                (d, Some(n.trim_end_matches(']').trim().parse().expect("a length")))
                            }
                            None => (f, None),
                        };
                        let (t, name) = c_decl(decl);
                        (t, name, len)
                    })
                    .collect();
                api.structs.insert(alias.to_owned(), fields);
            }
            other => panic!("unexpected typedef kind `{other}`"),
        }
        rest = &after[tail_end + 1..];
    }
    outside.push_str(rest);
    // What remains outside the typedefs: function prototypes.
    for stmt in outside.split(';').map(str::trim).filter(|s| !s.is_empty() && *s != "}") {
        let open = stmt.find('(').unwrap_or_else(|| panic!("not a prototype: `{stmt}`"));
        let (ret, name) = c_decl(&stmt[..open]);
        let list = stmt[open + 1..].trim_end().strip_suffix(')').expect("a prototype ends with `)`");
        let ps = params(list).into_iter().map(c_decl).collect();
        api.functions.insert(name, (ret, ps));
    }
    api
}

fn parse_rust(text: &str) -> Api {
    let text = strip_comments(text);
    let mut api = Api::default();
    // Constants: `pub const PN_X: i32 = 3;`.
    for line in text.lines().map(str::trim) {
        if let Some(rest) = line.strip_prefix("pub const PN_") {
            let (name, value) = rest.split_once(": i32 =").expect("PN_ constants are i32");
            api.constants.insert(
                format!("PN_{name}"),
                value.trim().trim_end_matches(';').parse().expect("an integer"),
            );
        }
    }
    // Structs: `#[repr(C)]` … `pub struct PnX { pub a: T, … }`; opaque handles: `pub struct PnX {`
    // marked `// opaque` are not in the header's field lists (see OPAQUE below).
    let mut rest = text.as_str();
    while let Some(i) = rest.find("pub struct Pn") {
        let before = &rest[..i];
        let after = &rest[i + "pub struct ".len()..];
        let name_end = after.find(|c: char| !c.is_alphanumeric()).expect("a struct name ends");
        let name = snake(&after[..name_end]);
        let repr_c = before.rfind("#[repr(C)]").is_some_and(|r| !before[r..].contains("pub struct"));
        let body_start = after.find('{').expect("struct body");
        let body_end = after.find('}').expect("struct body end");
        if repr_c {
            let fields = after[body_start + 1..body_end]
                .split(',')
                .map(str::trim)
                .filter(|f| !f.is_empty())
                .map(|f| {
                    let f = f.trim_start_matches("pub ");
                    let (field, t) = f.split_once(':').expect("a field has a type");
                    let t = t.trim();
                    match t.strip_prefix('[').and_then(|a| a.strip_suffix(']')) {
                        Some(array) => {
                            let (elem, n) = array.split_once(';').expect("an array type");
                            (
                                rust_to_c(elem),
                                field.trim().to_owned(),
                                Some(n.trim().parse().expect("a length")),
                            )
                        }
                        None => (rust_to_c(t), field.trim().to_owned(), None),
                    }
                })
                .collect();
            api.structs.insert(name, fields);
        } else {
            // Not `repr(C)`: only ever handed out behind a pointer (an opaque handle).
            api.structs.insert(name, Vec::new());
        }
        rest = &after[body_end..];
    }
    // Functions: `pub [unsafe] extern "C" fn pn_x(a: T, …) [-> R] {`.
    let mut rest = text.as_str();
    while let Some(i) = rest.find("extern \"C\" fn ") {
        let after = &rest[i + "extern \"C\" fn ".len()..];
        let open = after.find('(').expect("parameters");
        let name = after[..open].trim().to_owned();
        let close = after.find(')').expect("parameters end");
        let ps = params(&after[open + 1..close])
            .into_iter()
            .map(|p| {
                let (n, t) = p.split_once(':').expect("a parameter has a type");
                (rust_to_c(t), n.trim().to_owned())
            })
            .collect();
        let brace = after.find('{').expect("a body");
        let ret = after[close + 1..brace].trim();
        let ret = match ret.strip_prefix("->") {
            Some(r) => rust_to_c(r),
            None => "void".to_owned(),
        };
        api.functions.insert(name, (ret, ps));
        rest = &after[brace..];
    }
    api
}

fn rust_api() -> Api {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files: Vec<_> =
        std::fs::read_dir(&dir).expect("src/").map(|e| e.expect("entry").path()).collect();
    files.sort();
    let mut api = Api::default();
    for f in files.iter().filter(|f| f.extension().is_some_and(|e| e == "rs")) {
        let part = parse_rust(&std::fs::read_to_string(f).expect("readable source"));
        api.functions.extend(part.functions);
        api.structs.extend(part.structs);
        api.constants.extend(part.constants);
    }
    api
}

fn header_api() -> Api {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/pseudonoise.h");
    parse_header(&std::fs::read_to_string(path).expect("the header"))
}

#[test]
fn header_and_rust_exports_agree() {
    let (h, r) = (header_api(), rust_api());
    // Sanity: the parsers found the API (an empty parse would agree trivially).
    assert!(r.functions.len() >= 7, "found only {:?}", r.functions.keys());
    assert!(r.functions.contains_key("pn_predict") && r.structs.contains_key("pn_prediction"));
    assert_eq!(h.constants, r.constants, "PN_* constants differ between header and Rust");
    assert_eq!(h.structs, r.structs, "structs differ between header and Rust");
    assert_eq!(h.functions, r.functions, "function prototypes differ between header and Rust");
}

#[test]
fn the_parsers_see_a_change() {
    // The check above must fail on a drifted header: rename a parameter, change a type, drop a
    // field, change a constant.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/pseudonoise.h");
    let text = std::fs::read_to_string(path).expect("the header");
    let r = rust_api();
    for (from, to) in [
        ("double window_s, pn_prediction *out);", "double window, pn_prediction *out);"),
        ("int32_t pn_classify(double cadence", "int32_t pn_classify(float cadence"),
        ("    double offaxis_ratio;\n", ""),
        ("PN_ERR_PANIC = 6", "PN_ERR_PANIC = 7"),
        ("const pn_three_axis_config *config", "pn_three_axis_config *config"),
    ] {
        assert!(text.contains(from), "the header no longer contains `{from}`: update this test");
        assert_ne!(parse_header(&text.replacen(from, to, 1)), r, "`{from}` → `{to}` went unnoticed");
    }
}

/// The struct sizes the header's layout implies on LP64 (8-byte doubles and u64, 4-byte int32
/// with padding to 8): a reordering in Rust that keeps names and types would change them only
/// if it changes the padding, which the C program then catches by `sizeof` checks.
#[test]
fn struct_sizes() {
    use pseudonoise_ffi::*;
    use std::mem::size_of;
    assert_eq!(size_of::<PnResonance>(), 4 + 4 + 8 + 8 + 3 * 8);
    assert_eq!(size_of::<PnPrediction>(), 8 + 8 + 8 + 8 + 2 * size_of::<PnResonance>());
    assert_eq!(size_of::<PnThreeAxisConfig>(), 6 * 8 + 2 * 4);
    assert_eq!(size_of::<PnTrackerSummary>(), 5 * 8);
    assert_eq!(size_of::<PnThreeAxisSummary>(), 2 * 40 + 16);
}

#[test]
fn the_c_program_calls_every_function() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/test_pseudonoise.c");
    let program = strip_comments(&std::fs::read_to_string(path).expect("the C test program"));
    for name in header_api().functions.keys() {
        assert!(program.contains(&format!("{name}(")), "tests/c/test_pseudonoise.c never calls {name}");
    }
}

#[test]
fn no_function_shares_a_name_with_a_type() {
    // C has one namespace for typedef names and functions.
    let h = header_api();
    for name in h.functions.keys() {
        assert!(!h.structs.contains_key(name), "`{name}` is both a type and a function");
    }
}
