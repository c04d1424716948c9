//! The messages of sb-sim's logs that identification reads, by serde_json: the fields it needs
//! of `/setup`, `/sensors`, `/command`, `/state` and `/estimate` (other fields are ignored;
//! `null`, a non-finite number in the log, reads as NaN).

use serde::Deserialize;
use serde::de::DeserializeOwned;

/// `/setup`: which rig the next samples come from.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct SetupMessage {
    /// "supported" (the fixture) or "edge".
    pub setup: String,
    /// The fixture's tread angle \[rad\] (supported only).
    #[serde(default)]
    pub alpha: Option<f64>,
}

/// `/sensors`: the gyro rate \[rad/s\].
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct SensorsMessage {
    /// Gyro rate (None when null or absent).
    #[serde(default)]
    pub gyro: Option<f64>,
}

/// `/command`: the command sent.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct CommandMessage {
    /// u = (u₁, u₂).
    pub u: Vec<Option<f64>>,
}

/// `/state` or `/estimate`: the time and the configuration (state) or the estimate.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct MotionMessage {
    /// Time \[s\].
    pub t: f64,
    /// q (`/state`).
    #[serde(default)]
    pub q: Option<Vec<Option<f64>>>,
    /// q̇ (`/state`).
    #[serde(default)]
    pub qd: Option<Vec<Option<f64>>>,
    /// x̂ (`/estimate`).
    #[serde(default)]
    pub x: Option<Vec<Option<f64>>>,
}

/// The message, or `None` when it is not JSON of that shape.
#[must_use]
pub fn parse<T: DeserializeOwned>(json: &str) -> Option<T> {
    serde_json::from_str(json).ok()
}

/// Numbers with `null` as NaN.
#[must_use]
pub fn with_nan(v: &[Option<f64>]) -> Vec<f64> {
    v.iter().map(|x| x.unwrap_or(f64::NAN)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_log_messages() {
        let m = r#"{"t":0.01,"q":[0.1,-2e-3,null,4],"qd":[0,0,0,0],"mode":"NS","energy":1.5}"#;
        let s: MotionMessage = parse(m).unwrap();
        assert_eq!(s.t, 0.01);
        let q = with_nan(s.q.as_deref().unwrap());
        assert_eq!(q.len(), 4);
        assert!(q[2].is_nan() && q[1] == -2e-3 && q[3] == 4.0);
        assert!(s.x.is_none());
        let c: CommandMessage = parse(r#"{"t":0.0,"u":[0.5,-0.25],"u_feedback":[9.0,9.0]}"#).unwrap();
        assert_eq!(with_nan(&c.u), vec![0.5, -0.25]);
        let g: SensorsMessage = parse(r#"{"t":0.0,"gyro":null}"#).unwrap();
        assert_eq!(g.gyro, None);
        assert!(parse::<MotionMessage>(r#"{"q":[1]}"#).is_none()); // no t
        assert!(parse::<MotionMessage>("not json").is_none());
    }
}
