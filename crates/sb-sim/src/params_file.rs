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
//! Keys are the paper's names ([`sb_model::ParamsBuilder::NAMES`]); values are numbers
//! (integers accepted), except `normal_force`. Missing keys keep their defaults (Table I); an
//! unknown key or a value that is not a number is an error naming the line. The file is TOML,
//! read by the `toml` crate (its syntax errors, a repeated key among them, name line and
//! column); only keys outside a table or in `[params]` set parameters, so a file can carry other
//! sections (e.g. confidence intervals) beside them.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use sb_model::{NormalForce, ParamsBuilder};
use serde::Deserialize;
use toml::{Spanned, Value};

/// Reads `path` on top of `base`.
///
/// # Errors
/// A message with the file name and line for unreadable files and bad lines.
pub fn read(path: &Path, base: ParamsBuilder) -> Result<ParamsBuilder, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    parse(&text, base).map_err(|e| format!("{}: {e}", path.display()))
}

/// The `[params]` table, each value with where it stands in the file.
#[derive(Deserialize)]
struct Sections {
    #[serde(default)]
    params: BTreeMap<String, Spanned<Value>>,
}

/// Parses parameter-file text on top of `base`.
///
/// # Errors
/// A message naming the line.
pub fn parse(text: &str, base: ParamsBuilder) -> Result<ParamsBuilder, String> {
    let syntax = |e: toml::de::Error| e.to_string().trim_end().replace('\n', "\n  ");
    let top: BTreeMap<String, Spanned<Value>> = toml::from_str(text).map_err(syntax)?;
    let sections: Sections = toml::from_str(text).map_err(syntax)?;
    let line = |at: usize| text[..at.min(text.len())].matches('\n').count() + 1;
    let mut b = base;
    // Keys outside any table, then [params]: both set parameters.
    let keys = top.into_iter().filter(|(_, v)| !v.get_ref().is_table()).chain(sections.params);
    for (key, value) in keys {
        let n = line(value.span().start);
        let value = value.into_inner();
        if key == "normal_force" {
            b.normal_force = match value.as_str() {
                Some("paper") => NormalForce::Paper,
                Some("static") => NormalForce::Static,
                _ => return Err(format!("line {n}: normal_force must be \"paper\" or \"static\", got {value}")),
            };
            continue;
        }
        let v = match value {
            Value::Float(v) => v,
            Value::Integer(v) => v as f64,
            other => return Err(format!("line {n}: '{other}' is not a number")),
        };
        b.set(&key, v).map_err(|_| format!("line {n}: unknown parameter '{key}'"))?;
    }
    Ok(b)
}

/// A number as TOML writes it (`nan` and `inf` where Rust would print `NaN`, `inf`).
#[must_use]
pub fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:?}")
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
            let _ = writeln!(s, "{name} = {}", toml_float(v));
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
        let twice = parse("m_C = 1\nm_C = 2", b).unwrap_err();
        assert!(twice.contains("line 2") && twice.contains("duplicate key"), "{twice}");
        assert!(parse("just words", b).unwrap_err().contains("line 1"));
        assert!(parse("# a\nsigma_S = \"x\"", b).unwrap_err().contains("line 2: '\"x\"' is not a number"));
        assert!(parse("[params]\n\nwheels = 4", b).unwrap_err().contains("line 3: unknown parameter 'wheels'"));
        assert_eq!(parse("m_C = 4", b).unwrap().m_c, 4.0); // an integer is a number
        assert!(parse("normal_force = 3", b).unwrap_err().contains("normal_force must be"));
    }
}
