//! Workspace limits (MODEL.md §9): the actuator stroke, the passive
//! prismatic range and the spherical-joint cone, and which of them a
//! configuration violates.

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::closure::Configuration;
use super::error::Error;
use super::geometry::{invalid, out_of_range};

/// Workspace limits (MODEL.md §9). Build with [`Limits::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    stroke: [f64; 2],
    branch_length: [f64; 2],
    max_tilt: f64,
}

impl Limits {
    /// Limits with stroke `[q_min, q_max]`, branch range `[b_min, b_max]`
    /// (`b_max` = +∞ allowed) and tilt cone (`None`: no limit).
    ///
    /// # Errors
    /// [`Error::InvalidGeometry`] naming `stroke`, `branchLength` or
    /// `maxTilt` when a bound is not finite or min ≥ max, or the tilt is
    /// not in (0, π/2].
    pub fn new(stroke: [f64; 2], branch_length: [f64; 2], max_tilt: Option<f64>) -> Result<Limits, Error> {
        if !(stroke[0].is_finite() && stroke[1].is_finite()) || stroke[0] >= stroke[1] {
            return Err(invalid(
                "stroke",
                format!("need finite q_min < q_max in m, got [{}, {}]", stroke[0], stroke[1]),
            ));
        }
        if !branch_length[0].is_finite() || branch_length[1].is_nan() || branch_length[0] >= branch_length[1] {
            return Err(invalid(
                "branchLength",
                format!(
                    "need finite b_min < b_max in m (b_max may be null), got [{}, {}]",
                    branch_length[0], branch_length[1]
                ),
            ));
        }
        let max_tilt = match max_tilt {
            None => f64::INFINITY,
            Some(t) if t.is_finite() && t > 0.0 && t <= PI / 2.0 => t,
            Some(t) => {
                return Err(out_of_range(
                    "maxTilt",
                    t,
                    ([0.0, PI / 2.0], [true, false], true),
                    format!("need a cone angle in (0, π/2] rad, got {t}"),
                ))
            }
        };
        Ok(Limits { stroke, branch_length, max_tilt })
    }

    /// Actuator stroke [q_min, q_max], m.
    pub fn stroke(&self) -> [f64; 2] {
        self.stroke
    }

    /// Passive prismatic range [b_min, b_max], m (b_max may be +∞).
    pub fn branch_length(&self) -> [f64; 2] {
        self.branch_length
    }

    /// Largest angle between z_B and the MS normal, rad (+∞: none).
    pub fn max_tilt(&self) -> f64 {
        self.max_tilt
    }

    /// cos of the tilt cone: a configuration violates the cone when
    /// cos α cos β (the cosine of its tilt) is below this; −∞ without a
    /// cone. Comparing cosines spares a sweep one inverse cosine per cell.
    pub fn min_cos_tilt(&self) -> f64 {
        if self.max_tilt.is_finite() {
            self.max_tilt.cos()
        } else {
            f64::NEG_INFINITY
        }
    }
}

impl Default for Limits {
    /// Stroke [0, 0.4] m (reproduces the paper's workspace figures), b_i ≥ 0,
    /// no tilt cone.
    fn default() -> Self {
        Limits { stroke: [0.0, 0.4], branch_length: [0.0, f64::INFINITY], max_tilt: f64::INFINITY }
    }
}

/// Which limit a configuration violates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// Actuator stroke q_min ≤ q_i ≤ q_max.
    Stroke,
    /// Passive prismatic range b_min ≤ b_i ≤ b_max.
    BranchLength,
    /// Spherical-joint cone: angle(z_B, m) ≤ max tilt.
    Tilt,
}

impl LimitKind {
    /// Every limit, in the order [`violations`] lists them.
    pub const ALL: [LimitKind; 3] = [LimitKind::Stroke, LimitKind::BranchLength, LimitKind::Tilt];

    /// JSON name: `stroke`, `branchLength`, `tilt`.
    pub fn name(self) -> &'static str {
        match self {
            LimitKind::Stroke => "stroke",
            LimitKind::BranchLength => "branchLength",
            LimitKind::Tilt => "tilt",
        }
    }

    /// True for the tilt cone (an angle, rad); the others are lengths (m).
    pub fn is_angle(self) -> bool {
        self == LimitKind::Tilt
    }
}

/// One violated limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Which limit.
    pub kind: LimitKind,
    /// Leg, 0-based.
    pub leg: usize,
    /// The offending value (m or rad).
    pub value: f64,
    /// Allowed range (may be infinite).
    pub range: [f64; 2],
}

impl Violation {
    /// How far the value lies beyond the range (m or rad, > 0): below the
    /// lower bound by `range[0] − value`, above the upper by
    /// `value − range[1]`; +∞ for a value that is not a number.
    pub fn excess(&self) -> f64 {
        let [lo, hi] = self.range;
        if self.value < lo {
            lo - self.value
        } else if self.value > hi {
            self.value - hi
        } else {
            f64::INFINITY
        }
    }
}

/// Angle between the rod axis z_B and the MS normal m = R z_B: acos(cos α cos β).
pub fn tilt(c: &Configuration) -> f64 {
    (c.pose.alpha.cos() * c.pose.beta.cos()).clamp(-1.0, 1.0).acos()
}

/// Every limit that `c` violates, stroke first, then branch length, tilt.
pub fn violations(limits: &Limits, c: &Configuration) -> Vec<Violation> {
    let mut out = Vec::new();
    let outside = |v: f64, r: [f64; 2]| !(v >= r[0] && v <= r[1]);
    for i in 0..3 {
        if outside(c.q[i], limits.stroke()) {
            out.push(Violation { kind: LimitKind::Stroke, leg: i, value: c.q[i], range: limits.stroke() });
        }
    }
    for i in 0..3 {
        if outside(c.b[i], limits.branch_length()) {
            out.push(Violation { kind: LimitKind::BranchLength, leg: i, value: c.b[i], range: limits.branch_length() });
        }
    }
    let t = tilt(c);
    if t > limits.max_tilt() {
        for leg in 0..3 {
            out.push(Violation { kind: LimitKind::Tilt, leg, value: t, range: [0.0, limits.max_tilt()] });
        }
    }
    out
}

/// The first violated limit (stroke, then branch length, then tilt), without
/// allocating or an inverse cosine: the per-cell check of a sweep.
/// `min_cos_tilt` is [`Limits::min_cos_tilt`], passed in so a sweep
/// computes it once.
pub fn first_violation(
    limits: &Limits,
    q: &Vector3<f64>,
    b: &Vector3<f64>,
    cos_tilt: f64,
    min_cos_tilt: f64,
) -> Option<LimitKind> {
    let inside = |v: f64, r: [f64; 2]| v >= r[0] && v <= r[1];
    if !q.iter().all(|&v| inside(v, limits.stroke())) {
        Some(LimitKind::Stroke)
    } else if !b.iter().all(|&v| inside(v, limits.branch_length())) {
        Some(LimitKind::BranchLength)
    } else if cos_tilt < min_cos_tilt {
        Some(LimitKind::Tilt)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_limits_by_name() {
        assert!(matches!(
            Limits::new([0.4, 0.4], [0.0, f64::INFINITY], None),
            Err(Error::InvalidGeometry { field: "stroke", .. })
        ));
        assert!(matches!(
            Limits::new([0.0, 0.4], [0.1, 0.05], None),
            Err(Error::InvalidGeometry { field: "branchLength", .. })
        ));
        assert!(matches!(
            Limits::new([0.0, 0.4], [0.0, 1.0], Some(2.0)),
            Err(Error::OutOfRange { field: "maxTilt", .. })
        ));
    }

    /// The cone test by cosines (`min_cos_tilt`) flags exactly the
    /// configurations whose tilt acos(cos α cos β) exceeds the cone.
    #[test]
    fn the_cone_by_cosines_agrees_with_the_tilt_angle() {
        let g = crate::model::Geometry::fum(0.0);
        let limits = Limits::new([-1.0, 1.0], [-1.0, f64::INFINITY], Some(0.4)).unwrap();
        let mut flagged = 0;
        for i in -20..=20 {
            for j in -20..=20 {
                let (alpha, beta) = (0.03 * i as f64, 0.0301 * j as f64);
                let c = crate::model::closed_form::configuration(&g, 0.2, alpha, beta);
                let by_angle = violations(&limits, &c).iter().any(|v| v.kind == LimitKind::Tilt);
                let cos_tilt = alpha.cos() * beta.cos();
                let by_cos = first_violation(&limits, &c.q, &c.b, cos_tilt, limits.min_cos_tilt());
                assert_eq!(by_cos == Some(LimitKind::Tilt), by_angle, "α = {alpha}, β = {beta}");
                flagged += usize::from(by_angle);
            }
        }
        assert!(flagged > 100 && flagged < 41 * 41 - 100, "{flagged} cells beyond the cone");
        assert_eq!(Limits::default().min_cos_tilt(), f64::NEG_INFINITY);
    }
}
