//! Parameter files: the TOML subset `switchblade ident` writes and every command reads
//! (`--params FILE.toml`).
//!
//! ```toml
//! # identified by switchblade ident
//! [params]
//! m_C = 3.662
//! sigma_S = 4.127          # N m
//! normal_force = "paper"   # or "static"
//! ```
//!
//! Keys are the paper's names ([`sb_model::ParamsBuilder::NAMES`]); values are numbers, except
//! `normal_force`. Missing keys keep their defaults (Table I); an unknown key, a repeated key or a
//! value that is not a number is an error naming the line. Tables (`[params]`, `[stderr]`, ...)
//! are accepted; only keys outside a table or in `[params]` set parameters, so a file can carry
//! other sections (e.g. confidence intervals) beside them.

use std::fmt::Write as _;
use std::path::Path;

use sb_model::{NormalForce, ParamsBuilder};

/// Reads `path` on top of `base`.
///
/// # Errors
/// A message with the file name and line for unreadable files and bad lines.
pub fn read(path: &Path, base: ParamsBuilder) -> Result<ParamsBuilder, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    parse(&text, base).map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses parameter-file text on top of `base`.
///
/// # Errors
/// A message naming the line.
pub fn parse(text: &str, base: ParamsBuilder) -> Result<ParamsBuilder, String> {
    let mut b = base;
    let mut section = String::new();
    let mut seen = std::collections::BTreeSet::new();
    for (n, raw) in text.lines().enumerate() {
        let line = strip_comment(raw).trim();
        if line.is_empty() {
            continue;
        }
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            section = name.trim().to_owned();
            continue;
        }
        if !(section.is_empty() || section == "params") {
            continue;
        }
        let (key, value) = line.split_once('=').ok_or_else(|| format!("line {}: expected key = value", n + 1))?;
        let (key, value) = (key.trim(), value.trim());
        if !seen.insert(key.to_owned()) {
            return Err(format!("line {}: '{key}' appears twice", n + 1));
        }
        if key == "normal_force" {
            b.normal_force = match value.trim_matches('"') {
                "paper" => NormalForce::Paper,
                "static" => NormalForce::Static,
                other => return Err(format!("line {}: normal_force must be \"paper\" or \"static\", got {other}", n + 1)),
            };
            continue;
        }
        let v: f64 = value.parse().map_err(|_| format!("line {}: '{value}' is not a number", n + 1))?;
        b.set(key, v).map_err(|_| format!("line {}: unknown parameter '{key}'", n + 1))?;
    }
    Ok(b)
}

fn strip_comment(line: &str) -> &str {
    match line.find('#') {
        Some(i) if !line[..i].contains('"') || line[..i].matches('"').count() % 2 == 0 => &line[..i],
        _ => line,
    }
}

/// Formats parameters as a file [`read`] accepts, with an optional header comment.
#[must_use]
pub fn format(b: &ParamsBuilder, header: &str) -> String {
    let mut s = String::new();
    for line in header.lines() {
        let _ = writeln!(s, "# {line}");
    }
    s.push_str("[params]\n");
    for name in ParamsBuilder::NAMES {
        if let Some(v) = b.get(name) {
            let _ = writeln!(s, "{name} = {v:?}");
        }
    }
    let nf = match b.normal_force {
        NormalForce::Paper => "paper",
        NormalForce::Static => "static",
    };
    let _ = writeln!(s, "normal_force = \"{nf}\"");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        let mut b = ParamsBuilder::default();
        b.m_c = 4.2;
        b.normal_force = NormalForce::Static;
        let text = format(&b, "test");
        assert_eq!(parse(&text, ParamsBuilder::default()).unwrap(), b);
        let partial = parse("# c\n[params]\nsigma_S = 5.5 # N m\n[stderr]\nsigma_S = 0.1\n", ParamsBuilder::default()).unwrap();
        assert_eq!(partial.sigma_s, 5.5);
        assert_eq!(partial.m_c, ParamsBuilder::default().m_c);
        assert!(parse("m_C = x", b).unwrap_err().contains("line 1"));
        assert!(parse("wheels = 4", b).unwrap_err().contains("unknown parameter"));
        assert!(parse("m_C = 1\nm_C = 2", b).unwrap_err().contains("twice"));
        assert!(parse("just words", b).unwrap_err().contains("key = value"));
    }
}
