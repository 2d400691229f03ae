//! Inverse-position branches (MODEL.md §3): a value type, with the rule
//! that defines them on [`Branch`] (`route` decides how they are computed).

use std::fmt;

/// One inverse-position branch.
///
/// A branch is one sheet of solutions of the loop equations for a mode's
/// inputs. The named ones are defined for **every** geometry by one rule:
/// *continuation from the flat pose (α = β = 0) along the straight path in
/// the mode's inputs from the flat pose's inputs to the requested ones, at
/// the requested z, keeping the sign of the determinant of the mode's 9×9
/// loop system* (equivalently of the 2×2 tilt Jacobian ∂tip_xy/∂(α, β) for
/// XYZ). A branch ends where that determinant would change sign (a fold:
/// the mode's IKS locus).
///
/// - Zαβ: [`Branch::Principal`].
/// - XYZ with h ≠ 0: [`Branch::Flat`] (the flat pose is regular there).
/// - XYZ with h = 0: the flat pose is an IKS of the mode, and two mirror
///   sheets (α, β) ↔ (−α, −β) meet there; [`Branch::Principal`] is the one
///   whose tilt, at the start of the path, has a positive dot product with
///   the small-angle estimate α − iβ = √(4 (x + iy)/a)
///   ([`small_tilt`](crate::model::small_tilt)); [`Branch::Mirror`]
///   is its mirror image, exact on every layout.
///
/// On the symmetric layout the closed forms of MODEL.md §3 are a fast
/// implementation of the same rule
/// ([`Route::ClosedForm`](crate::model::Route::ClosedForm)). Every other
/// mode, and every further solution, comes from a multi-start Newton:
/// [`Branch::Newton`] for the first when the mode has no continued branch,
/// [`Branch::Other`] for the rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// Zαβ, and XYZ with h = 0: continued from the flat pose (above).
    Principal,
    /// XYZ with h = 0: the mirror image (−α, −β) of [`Branch::Principal`].
    Mirror,
    /// XYZ with h ≠ 0: continued from the flat pose.
    Flat,
    /// The first multi-start solution of a mode without a continued branch.
    Newton,
    /// The k-th further multi-start solution, k ≥ 1.
    Other(usize),
    /// The forward kinematics' solution (not requestable).
    Forward,
}

/// The named branches a request may give; besides them, [`OTHER_PREFIX`]
/// followed by N ≥ 1 (`other1`, `other2`, …).
pub const BRANCH_NAMES: [&str; 4] = ["principal", "mirror", "flat", "newton"];

/// The prefix of the numbered branches `other1`, `other2`, ….
pub const OTHER_PREFIX: &str = "other";

impl Branch {
    /// The branch a request names: `principal`, `mirror`, `flat`, `newton`
    /// or `otherN` (N ≥ 1); `None` for anything else.
    pub fn parse(name: &str) -> Option<Branch> {
        match name {
            "principal" => Some(Branch::Principal),
            "mirror" => Some(Branch::Mirror),
            "flat" => Some(Branch::Flat),
            "newton" => Some(Branch::Newton),
            _ => {
                let k = name.strip_prefix(OTHER_PREFIX)?;
                // Digits only, no sign or leading zero: one spelling per branch.
                let canonical = !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()) && !k.starts_with('0');
                k.parse::<usize>().ok().filter(|_| canonical).map(Branch::Other)
            }
        }
    }

    /// The JSON name (`principal`, …, `other2`, `forward`).
    pub fn name(&self) -> String {
        match self {
            Branch::Principal => "principal".into(),
            Branch::Mirror => "mirror".into(),
            Branch::Flat => "flat".into(),
            Branch::Newton => "newton".into(),
            Branch::Other(k) => format!("{OTHER_PREFIX}{k}"),
            Branch::Forward => "forward".into(),
        }
    }
}

impl fmt::Display for Branch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_junk_is_refused() {
        for b in [Branch::Principal, Branch::Mirror, Branch::Flat, Branch::Newton, Branch::Other(1), Branch::Other(12)]
        {
            assert_eq!(Branch::parse(&b.name()), Some(b));
        }
        for bad in ["", "other", "other0", "other-1", "other+1", "other01", "forward", "Principal", "flat "] {
            assert_eq!(Branch::parse(bad), None, "{bad:?}");
        }
    }
}
