//! Dotted parameter paths: `vehicle.dry_mass_kg`, `winds[1].speed_mps`,
//! `launch.vel_ned_mps[2]` (`winds.1.speed_mps` is the same as `winds[1].speed_mps`).
//!
//! One syntax serves `--set` overrides (paths into the campaign document), grid axes and
//! dispersions (paths into a run's [`super::RunDoc`]). Paths address a JSON image of the typed
//! document, so every field of the schema is reachable without a hand-kept registry.

use serde_json::Value;
use std::fmt;
use thiserror::Error;

/// A path error.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PathError {
    /// The path text is malformed.
    #[error("malformed path `{0}`")]
    Malformed(String),
    /// The path names nothing in the document.
    #[error("`{0}` names nothing")]
    NotFound(String),
}

/// One segment of a path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Segment {
    /// A mapping key.
    Key(String),
    /// A sequence index.
    Index(usize),
}

/// A parsed path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Path {
    segments: Vec<Segment>,
    text: String,
}

impl fmt::Display for Path {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl Path {
    /// Parses `a.b[2].c` or `a.b.2.c`.
    pub fn parse(text: &str) -> Result<Path, PathError> {
        let bad = || PathError::Malformed(text.to_string());
        let mut segments = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            if key.is_empty() && rest.is_empty() {
                return Err(bad());
            }
            if !key.is_empty() {
                if !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                    return Err(bad());
                }
                match key.parse::<usize>() {
                    Ok(i) if !segments.is_empty() => segments.push(Segment::Index(i)),
                    _ => segments.push(Segment::Key(key.to_string())),
                }
            } else if segments.is_empty() {
                return Err(bad());
            }
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(bad)?;
                let idx = rest[1..close].parse::<usize>().map_err(|_| bad())?;
                segments.push(Segment::Index(idx));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(bad());
                }
            }
        }
        let mut canonical = String::new();
        for seg in &segments {
            match seg {
                Segment::Key(k) if canonical.is_empty() => canonical.push_str(k),
                Segment::Key(k) => {
                    canonical.push('.');
                    canonical.push_str(k);
                }
                Segment::Index(i) => canonical.push_str(&format!("[{i}]")),
            }
        }
        Ok(Path { segments, text: canonical })
    }

    /// The path in canonical form (`a.b[1].c`, whichever index form was written).
    #[must_use]
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The segments.
    #[must_use]
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// A column name for the path: `.` and `[i]` become `_` and `_i`
    /// (`launch.vel_ned_mps[2]` gives `launch_vel_ned_mps_2`).
    #[must_use]
    pub fn column_name(&self) -> String {
        let mut s = String::new();
        for seg in &self.segments {
            if !s.is_empty() {
                s.push('_');
            }
            match seg {
                Segment::Key(k) => s.push_str(k),
                Segment::Index(i) => s.push_str(&i.to_string()),
            }
        }
        s
    }

    /// The value the path names, if any.
    #[must_use]
    pub fn get<'a>(&self, doc: &'a Value) -> Option<&'a Value> {
        let mut v = doc;
        for seg in &self.segments {
            v = match seg {
                Segment::Key(k) => v.as_object()?.get(k)?,
                Segment::Index(i) => v.as_array()?.get(*i)?,
            };
        }
        Some(v)
    }

    /// The number the path names, if it names a number.
    #[must_use]
    pub fn get_f64(&self, doc: &Value) -> Option<f64> {
        self.get(doc).and_then(Value::as_f64)
    }

    /// Sets the value at the path. Every segment but the last must exist; the last must name
    /// an existing element or a key of an existing mapping.
    pub fn set(&self, doc: &mut Value, value: Value) -> Result<(), PathError> {
        let not_found = || PathError::NotFound(self.text.clone());
        let (last, parents) = self.segments.split_last().ok_or_else(not_found)?;
        let mut v = doc;
        for seg in parents {
            v = match seg {
                Segment::Key(k) => v.as_object_mut().and_then(|m| m.get_mut(k)),
                Segment::Index(i) => v.as_array_mut().and_then(|a| a.get_mut(*i)),
            }
            .filter(|c| !c.is_null())
            .ok_or_else(not_found)?;
        }
        match last {
            Segment::Key(k) => {
                v.as_object_mut().ok_or_else(not_found)?.insert(k.clone(), value);
            }
            Segment::Index(i) => {
                *v.as_array_mut().and_then(|a| a.get_mut(*i)).ok_or_else(not_found)? = value;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn parses_both_index_forms() {
        let a = Path::parse("winds[1].speed_mps").unwrap();
        let b = Path::parse("winds.1.speed_mps").unwrap();
        assert_eq!(a, b);
        assert_eq!(b.as_str(), "winds[1].speed_mps");
        assert_eq!(a.column_name(), "winds_1_speed_mps");
        assert_eq!(Path::parse("launch.vel_ned_mps[2]").unwrap().column_name(), "launch_vel_ned_mps_2");
        for bad in ["", "a..b", "a[x]", "a[1", "[1]", "a.b-c", "a[1]b"] {
            assert!(Path::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn get_and_set() {
        let mut d = json!({"a": {"b": [1.0, 2.0]}, "c": null});
        let p = Path::parse("a.b[1]").unwrap();
        assert_eq!(p.get_f64(&d), Some(2.0));
        p.set(&mut d, json!(5.0)).unwrap();
        assert_eq!(p.get_f64(&d), Some(5.0));
        Path::parse("a.new").unwrap().set(&mut d, json!(1)).unwrap();
        assert!(Path::parse("a.b[7]").unwrap().set(&mut d, json!(1)).is_err());
        assert!(Path::parse("c.x").unwrap().set(&mut d, json!(1)).is_err());
        assert!(Path::parse("x.y").unwrap().get(&d).is_none());
    }
}
