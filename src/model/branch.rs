//! Inverse-position branch names (SHIM for the api; the lead's core refactor
//! replaces this file).

use std::fmt;

/// A named solution of the inverse (or forward) position problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// XYZ h = 0 and Zαβ on the symmetric layout: the principal solution.
    Principal,
    /// XYZ h = 0: the principal solution's mirror image.
    Mirror,
    /// XYZ h ≠ 0: the branch continuous with the flat pose.
    Flat,
    /// Newton from the flat pose (generic layouts and modes).
    Newton,
    /// Further solutions of the multi-start, numbered from 1.
    Other(usize),
    /// The forward-kinematics solution.
    Forward,
}

impl Branch {
    /// The branch of `name` (`principal`, `mirror`, `flat`, `newton`,
    /// `otherN` with N ≥ 1, `forward`), `None` for any other text.
    pub fn parse(name: &str) -> Option<Branch> {
        Some(match name {
            "principal" => Branch::Principal,
            "mirror" => Branch::Mirror,
            "flat" => Branch::Flat,
            "newton" => Branch::Newton,
            "forward" => Branch::Forward,
            _ => match name.strip_prefix("other")?.parse::<usize>() {
                Ok(k) if k > 0 && !name[5..].starts_with('+') && !name[5..].starts_with('0') => Branch::Other(k),
                _ => return None,
            },
        })
    }

    /// The name [`Branch::parse`] reads.
    pub fn name(&self) -> String {
        self.to_string()
    }
}

impl fmt::Display for Branch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Branch::Principal => f.write_str("principal"),
            Branch::Mirror => f.write_str("mirror"),
            Branch::Flat => f.write_str("flat"),
            Branch::Newton => f.write_str("newton"),
            Branch::Other(k) => write!(f, "other{k}"),
            Branch::Forward => f.write_str("forward"),
        }
    }
}
