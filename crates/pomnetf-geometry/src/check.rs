//! Checking settings: every config type of the workspace has a `check()` that returns a
//! [`SettingError`] naming the refused setting by its dotted path (`omanip.transit.extend_step`).
//!
//! A config checks its own fields with [`positive`], [`non_negative`], [`at_least`] and the
//! like, which name the field alone; a parent that holds a config calls the child's `check()` and
//! prefixes its own field name with [`SettingError::within`], so the path is built by the
//! parents and no dotted string is written by hand:
//!
//! ```
//! use pomnetf_geometry::check::{self, SettingError};
//!
//! struct Inner { step: f64 }
//! struct Outer { inner: Inner, tries: usize }
//!
//! impl Inner {
//!     fn check(&self) -> Result<(), SettingError> {
//!         check::positive("step", self.step)
//!     }
//! }
//! impl Outer {
//!     fn check(&self) -> Result<(), SettingError> {
//!         self.inner.check().map_err(|e| e.within("inner"))?;
//!         check::at_least("tries", self.tries, 1)
//!     }
//! }
//!
//! let bad = Outer { inner: Inner { step: -1.0 }, tries: 3 };
//! let e = bad.check().map_err(|e| e.within("planner")).unwrap_err();
//! assert_eq!(e.path(), "planner.inner.step");
//! assert_eq!(e.to_string(), "planner.inner.step = -1: must be a positive finite number");
//! ```

use crate::Real;

/// A setting refused by a config's `check()`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path} = {value}: {rule}")]
pub struct SettingError {
    path: String,
    value: String,
    rule: Rule,
}

/// The rule a refused setting breaks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Rule {
    /// Must be finite and above 0.
    #[error("must be a positive finite number")]
    Positive,
    /// Must be finite and at least 0.
    #[error("must be a finite number at least 0")]
    NonNegative,
    /// Must be finite.
    #[error("must be a finite number")]
    Finite,
    /// Must be at least the given bound.
    #[error("must be at least {0}")]
    AtLeast(String),
    /// Must lie in a closed interval.
    #[error("must lie in [{0}, {1}]")]
    Within(String, String),
    /// Must be one of the listed values.
    #[error("must be one of {0}")]
    OneOf(String),
    /// Another rule, said in words.
    #[error("{0}")]
    Other(&'static str),
}

impl SettingError {
    /// A refused setting `field` (its own name, no parent) holding `value`.
    pub fn new(field: &str, value: impl std::fmt::Display, rule: Rule) -> SettingError {
        SettingError { path: field.to_string(), value: value.to_string(), rule }
    }

    /// The same error seen from the config that holds the refusing one in its field `parent`:
    /// the path gains `parent.` in front.
    #[must_use]
    pub fn within(mut self, parent: &str) -> SettingError {
        self.path = if self.path.is_empty() {
            parent.to_string()
        } else if self.path.starts_with('[') {
            format!("{parent}{}", self.path)
        } else {
            format!("{parent}.{}", self.path)
        };
        self
    }

    /// The same error for element `index` of a list field (`obstacle[2].size`).
    #[must_use]
    pub fn at_index(self, index: usize) -> SettingError {
        self.within(&format!("[{index}]"))
    }

    /// The dotted path of the setting (`omanip.transit.extend_step`).
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The refused value, as written by its `Display`.
    pub fn value(&self) -> &str {
        &self.value
    }

    /// The rule it breaks.
    pub fn rule(&self) -> &Rule {
        &self.rule
    }
}

/// `Ok` when `value` is finite and above 0.
pub fn positive(field: &str, value: Real) -> Result<(), SettingError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SettingError::new(field, value, Rule::Positive))
    }
}

/// `Ok` when `value` is finite and at least 0.
pub fn non_negative(field: &str, value: Real) -> Result<(), SettingError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(SettingError::new(field, value, Rule::NonNegative))
    }
}

/// `Ok` when `value` is finite.
pub fn finite(field: &str, value: Real) -> Result<(), SettingError> {
    if value.is_finite() { Ok(()) } else { Err(SettingError::new(field, value, Rule::Finite)) }
}

/// `Ok` when `value >= min` (integers: counts, sizes).
pub fn at_least<T: PartialOrd + std::fmt::Display>(
    field: &str,
    value: T,
    min: T,
) -> Result<(), SettingError> {
    if value >= min {
        Ok(())
    } else {
        Err(SettingError::new(field, value, Rule::AtLeast(min.to_string())))
    }
}

/// `Ok` when `value` is finite and in `[min, max]`.
pub fn within(field: &str, value: Real, min: Real, max: Real) -> Result<(), SettingError> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(SettingError::new(field, value, Rule::Within(min.to_string(), max.to_string())))
    }
}

/// Checks every field of a list with `check_one` and names the first failure's `[index]`.
pub fn each<T>(
    items: &[T],
    mut check_one: impl FnMut(&T) -> Result<(), SettingError>,
) -> Result<(), SettingError> {
    for (i, item) in items.iter().enumerate() {
        check_one(item).map_err(|e| e.at_index(i))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parents_build_the_path() {
        let e = positive("extend_step", 0.0).unwrap_err().within("transit").within("omanip");
        assert_eq!(e.path(), "omanip.transit.extend_step");
        assert_eq!(e.value(), "0");
        assert_eq!(e.rule(), &Rule::Positive);
        let e = each(&[1.0, -2.0], |v| non_negative("", *v)).unwrap_err().within("size");
        assert_eq!(e.path(), "size[1]");
        assert_eq!(e.to_string(), "size[1] = -2: must be a finite number at least 0");
    }

    #[test]
    fn each_rule_accepts_and_refuses() {
        assert!(positive("a", 1e-9).is_ok());
        assert!(positive("a", Real::NAN).is_err());
        assert!(positive("a", Real::INFINITY).is_err());
        assert!(non_negative("a", 0.0).is_ok());
        assert!(non_negative("a", -1e-12).is_err());
        assert!(finite("a", -3.0).is_ok());
        assert!(finite("a", Real::NEG_INFINITY).is_err());
        assert!(at_least("n", 1usize, 1).is_ok());
        assert_eq!(at_least("n", 0usize, 1).unwrap_err().to_string(), "n = 0: must be at least 1");
        assert!(within("p", 0.5, 0.0, 1.0).is_ok());
        assert!(within("p", 1.5, 0.0, 1.0).is_err());
        assert!(within("p", Real::NAN, 0.0, 1.0).is_err());
    }
}
