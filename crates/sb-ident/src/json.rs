//! Just enough JSON to read the flat messages of sb-sim's logs (`{"t":0.01,"q":[...],...}`):
//! a number, an array of numbers (with `null` for non-finite values) or a string under a key.
//! No nesting, no escapes inside the values read; that is all the channels use.

/// The raw text right after `"key":`, if the key is present.
fn value_start<'a>(json: &'a str, key: &str) -> Option<&'a str> {
    let pat = format!("\"{key}\":");
    let i = json.find(&pat)?;
    Some(json[i + pat.len()..].trim_start())
}

fn parse_number(s: &str) -> Option<f64> {
    let s = s.trim();
    if s == "null" {
        return Some(f64::NAN);
    }
    s.parse().ok()
}

/// The number under `key` (`null` → NaN).
#[must_use]
pub fn number(json: &str, key: &str) -> Option<f64> {
    let rest = value_start(json, key)?;
    let end = rest.find([',', '}']).unwrap_or(rest.len());
    parse_number(&rest[..end])
}

/// The array of numbers under `key` (`null` entries → NaN).
#[must_use]
pub fn numbers(json: &str, key: &str) -> Option<Vec<f64>> {
    let rest = value_start(json, key)?.strip_prefix('[')?;
    let end = rest.find(']')?;
    let body = rest[..end].trim();
    if body.is_empty() {
        return Some(Vec::new());
    }
    body.split(',').map(parse_number).collect()
}

/// The string under `key`.
#[must_use]
pub fn string<'a>(json: &'a str, key: &str) -> Option<&'a str> {
    let rest = value_start(json, key)?.strip_prefix('"')?;
    Some(&rest[..rest.find('"')?])
}

/// The boolean under `key`.
#[must_use]
pub fn boolean(json: &str, key: &str) -> Option<bool> {
    let rest = value_start(json, key)?;
    if rest.starts_with("true") {
        Some(true)
    } else if rest.starts_with("false") {
        Some(false)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_log_messages() {
        let m = r#"{"t":0.01,"q":[0.1,-2e-3,null,4],"mode":"NS","u":[0.5,-0.25],"u_feedback":[9.0,9.0],"fault":false}"#;
        assert_eq!(number(m, "t"), Some(0.01));
        let q = numbers(m, "q").unwrap();
        assert_eq!(q.len(), 4);
        assert!(q[2].is_nan() && q[1] == -2e-3);
        assert_eq!(numbers(m, "u").unwrap(), vec![0.5, -0.25]);
        assert_eq!(string(m, "mode"), Some("NS"));
        assert_eq!(boolean(m, "fault"), Some(false));
        assert_eq!(number(m, "energy"), None);
    }
}
