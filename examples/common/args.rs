//! A small, strict command-line parser shared by the examples.
//!
//! Arguments are `--name value` or `--name=value`. Anything unknown, repeated, missing its value
//! or unparsable is refused with one line naming the argument; [`fail`] prints it on stderr and
//! exits with status 2, so nothing reaches stdout. Arguments and values are quoted in messages
//! with control characters escaped, so a message stays on one line whatever the input.
//!
//! Each example describes its command line in one `USAGE` text, the single source of its flags:
//! the accepted names are exactly the flags its `Options:` section lists ([`flags`]), `--help`
//! or `-h` in place of an argument prints the text on stdout and exits with status 0, and asking
//! [`Args`] for a name the text does not list is a bug in the example, caught on its first run.

#![allow(dead_code)] // each example uses part of it

use std::collections::BTreeMap;

/// Parsed `--name value` pairs.
pub struct Args {
    values: BTreeMap<String, String>,
    /// The names the usage text lists (without `--`).
    known: Vec<&'static str>,
}

/// Prints `error: {message}` on stderr, as one line (control characters escaped), and exits
/// with status 2.
pub fn fail(message: impl std::fmt::Display) -> ! {
    eprintln!("error: {}", shown(&message.to_string()));
    std::process::exit(2)
}

/// The flags (names without `--`, in order) that the `Options:` section of `usage` lists: every
/// line of that section that starts with two spaces and a dash names one flag with its first
/// `--name` (wrapped descriptions are indented further). `--help` is not among them: it is
/// recognised by [`Args::from_env`] itself.
pub fn flags(usage: &'static str) -> Vec<&'static str> {
    let mut out = Vec::new();
    let mut in_options = false;
    for line in usage.lines() {
        if !line.starts_with(' ') {
            in_options = line.trim_end() == "Options:";
            continue;
        }
        let Some(entry) = line.strip_prefix("  -").filter(|_| in_options) else { continue };
        // `--name …`, or `-x, --name …`: the first word spelled with two dashes.
        let Some(start) = format!("-{entry}").find("--") else { continue };
        let name = &entry[start + 1..];
        let end = name.find(|c: char| !(c.is_ascii_alphanumeric() || c == '-')).unwrap_or(name.len());
        let name = &name[..end];
        if name != "help" && !name.is_empty() {
            out.push(name);
        }
    }
    out
}

/// Whether `args` asks for help: `--help` or `-h` where an argument name is expected (the value
/// of a `--name value` pair is skipped, so a value spelled `--help` is still a value).
fn wants_help(args: &[String], known: &[&str]) -> bool {
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        if arg == "--help" || arg == "-h" {
            return true;
        }
        if let Some(name) = arg.strip_prefix("--")
            && !name.contains('=')
            && known.contains(&name)
        {
            it.next();
        }
    }
    false
}

impl Args {
    /// Parses the process arguments against `usage` (the example's `USAGE`): the accepted names
    /// are its [`flags`]. On `--help` or `-h` prints `usage` on stdout and exits with status 0.
    pub fn from_env(usage: &'static str) -> Result<Self, String> {
        let known = flags(usage);
        let args = Self::utf8(std::env::args_os().skip(1))?;
        if wants_help(&args, &known) {
            print!("{usage}");
            std::process::exit(0);
        }
        Self::parse(args, known)
    }

    /// The arguments as given by the operating system, as strings: an argument that is not
    /// valid UTF-8 is refused (`std::env::args` would panic on it).
    fn utf8(args: impl IntoIterator<Item = std::ffi::OsString>) -> Result<Vec<String>, String> {
        args.into_iter()
            .map(|a| {
                a.into_string()
                    .map_err(|a| format!("argument `{}` is not valid UTF-8", shown(&a.to_string_lossy())))
            })
            .collect()
    }

    /// Parses operating-system arguments (as [`from_env`](Self::from_env) does, without the
    /// `--help` handling); `known` lists the accepted names (without `--`). The fuzz target's
    /// entry point for non-UTF-8 input.
    pub fn parse_os(args: Vec<std::ffi::OsString>, known: Vec<&'static str>) -> Result<Self, String> {
        Self::parse(Self::utf8(args)?, known)
    }

    /// Parses `args`; `known` lists the accepted names (without `--`).
    pub fn parse(args: Vec<String>, known: Vec<&'static str>) -> Result<Self, String> {
        let mut values = BTreeMap::new();
        let mut it = args.into_iter();
        while let Some(arg) = it.next() {
            let Some(body) = arg.strip_prefix("--") else {
                return Err(format!("unexpected argument `{}` (arguments are `--name value`)", shown(&arg)));
            };
            let (name, value) = match body.split_once('=') {
                Some((n, v)) => (n.to_string(), v.to_string()),
                None => {
                    let name = body.to_string();
                    if !known.contains(&name.as_str()) {
                        return Err(format!("unknown argument `--{}`", shown(&name)));
                    }
                    match it.next() {
                        Some(v) => (name, v),
                        None => return Err(format!("argument `--{name}` needs a value")),
                    }
                }
            };
            if !known.contains(&name.as_str()) {
                return Err(format!("unknown argument `--{}`", shown(&name)));
            }
            if values.insert(name.clone(), value).is_some() {
                return Err(format!("argument `--{name}` given more than once"));
            }
        }
        Ok(Self { values, known })
    }

    /// The raw value of `--name`, if given.
    ///
    /// # Panics
    /// When the usage text does not list `--name`: the example reads a flag it does not
    /// document (and could never be given). Every successful run of an example asks for all of
    /// its flags, so this fails the example's first run, whatever the command line.
    pub fn raw(&self, name: &str) -> Option<&str> {
        assert!(
            self.known.contains(&name),
            "bug: the example reads `--{name}`, which its USAGE does not list"
        );
        self.values.get(name).map(String::as_str)
    }

    /// `--name` as a finite float, if given.
    pub fn f64(&self, name: &str) -> Result<Option<f64>, String> {
        match self.raw(name) {
            None => Ok(None),
            Some(s) => {
                let x: f64 = s
                    .trim()
                    .parse()
                    .map_err(|_| format!("argument `--{name}`: `{}` is not a number", shown(s)))?;
                if !x.is_finite() {
                    return Err(format!("argument `--{name}` must be finite, got `{}`", shown(s)));
                }
                Ok(Some(x))
            }
        }
    }

    /// `--name` as a finite float, required.
    pub fn required_f64(&self, name: &str) -> Result<f64, String> {
        self.f64(name)?.ok_or_else(|| format!("missing required argument `--{name}`"))
    }

    /// `--name` as a finite, strictly positive float, if given.
    pub fn positive_f64(&self, name: &str) -> Result<Option<f64>, String> {
        match self.f64(name)? {
            Some(x) if x <= 0.0 => Err(format!("argument `--{name}` must be positive, got {x}")),
            other => Ok(other),
        }
    }

    /// `--name` as a finite, strictly positive float, required.
    pub fn required_positive_f64(&self, name: &str) -> Result<f64, String> {
        self.positive_f64(name)?.ok_or_else(|| format!("missing required argument `--{name}`"))
    }

    /// `--name` as an unsigned integer, if given.
    pub fn u64(&self, name: &str) -> Result<Option<u64>, String> {
        match self.raw(name) {
            None => Ok(None),
            Some(s) => s
                .trim()
                .parse()
                .map(Some)
                .map_err(|_| format!("argument `--{name}`: `{}` is not a non-negative integer", shown(s))),
        }
    }

    /// `--name` as one of `choices`, if given.
    pub fn choice<'a>(&self, name: &str, choices: &[&'a str]) -> Result<Option<&'a str>, String> {
        match self.raw(name) {
            None => Ok(None),
            Some(s) => choices.iter().copied().find(|c| *c == s).map(Some).ok_or_else(|| {
                format!("argument `--{name}` must be one of {}, got `{}`", choices.join("|"), shown(s))
            }),
        }
    }
}

/// `text` with control characters (line breaks included) escaped, for quoting user input in a
/// one-line message.
pub fn shown(text: &str) -> String {
    text.chars()
        .flat_map(|c| if c.is_control() { c.escape_default().collect::<Vec<_>>() } else { vec![c] })
        .collect()
}
