//! The robot's geometry (MODEL.md §1) and workspace limits (§9).

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::error::Error;

/// Geometry of a 3-PSP robot. Build it with [`Geometry::new`], which checks
/// every parameter; the fields are read-only afterwards.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    a: f64,
    leg_angles: [f64; 3],
    branch_angles: [f64; 3],
    h: f64,
    /// Rod base points A_i (z = 0) in {B}.
    base: [Vector3<f64>; 3],
    /// Branch directions u_i in {T}.
    branch_dirs: [Vector3<f64>; 3],
    symmetric: bool,
}

/// The paper's FUM robot: base radius a = 0.181 m.
pub const FUM_A: f64 = 0.181;
/// The paper's leg angles 0°, 120°, 240°.
pub const FUM_LEG_ANGLES: [f64; 3] = [0.0, 2.0 * PI / 3.0, 4.0 * PI / 3.0];

/// Smallest angular separation between two legs (or two branches) accepted.
const MIN_SEPARATION: f64 = 1e-3;

impl Geometry {
    /// A robot with base radius `a` (m), leg angles θ_i, branch angles φ_i
    /// of the moving star in {T} (rad) and tool length `h` (m) along the MS
    /// normal.
    ///
    /// # Errors
    /// [`Error::InvalidGeometry`] naming the parameter when a value is not
    /// finite, `a ≤ 0`, two legs or two branches coincide (closer than
    /// 1e-3 rad), or |h| ≥ 10 a.
    pub fn new(a: f64, leg_angles: [f64; 3], branch_angles: [f64; 3], h: f64) -> Result<Geometry, Error> {
        if !a.is_finite() || a <= 0.0 {
            return Err(invalid("a", format!("base radius must be a finite length > 0 m, got {a}")));
        }
        check_angles("legAngles", &leg_angles)?;
        check_angles("branchAngles", &branch_angles)?;
        if !h.is_finite() || h.abs() >= 10.0 * a {
            return Err(invalid("h", format!("tool length must be finite with |h| < 10 a = {} m, got {h}", 10.0 * a)));
        }
        let base = leg_angles.map(|t| Vector3::new(a * t.cos(), a * t.sin(), 0.0));
        let branch_dirs = branch_angles.map(|t| Vector3::new(t.cos(), t.sin(), 0.0));
        let same = |x: f64, y: f64| wrap(x - y).abs() < 1e-12;
        let symmetric =
            (0..3).all(|i| same(leg_angles[i], FUM_LEG_ANGLES[i]) && same(branch_angles[i], FUM_LEG_ANGLES[i]));
        Ok(Geometry { a, leg_angles, branch_angles, h, base, branch_dirs, symmetric })
    }

    /// The FUM robot of the paper with tool length `h`.
    pub fn fum(h: f64) -> Geometry {
        Geometry::new(FUM_A, FUM_LEG_ANGLES, FUM_LEG_ANGLES, h).expect("the FUM geometry is valid")
    }

    /// Base radius a, m.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// Leg angles θ_i, rad.
    pub fn leg_angles(&self) -> [f64; 3] {
        self.leg_angles
    }
    /// Branch angles φ_i in {T}, rad.
    pub fn branch_angles(&self) -> [f64; 3] {
        self.branch_angles
    }
    /// Tool length h, m.
    pub fn h(&self) -> f64 {
        self.h
    }
    /// Tool vector h_T = (0, 0, h) in {T}.
    pub fn tool(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.h)
    }
    /// Rod base point A_i in {B}.
    pub fn base_point(&self, i: usize) -> Vector3<f64> {
        self.base[i]
    }
    /// Branch direction u_i in {T}.
    pub fn branch_dir(&self, i: usize) -> Vector3<f64> {
        self.branch_dirs[i]
    }
    /// True for the 0/120/240° layout with branches along the legs, where
    /// the closed forms of MODEL.md §3 hold.
    pub fn is_symmetric(&self) -> bool {
        self.symmetric
    }
    /// The same robot with another tool length.
    pub fn with_h(&self, h: f64) -> Result<Geometry, Error> {
        Geometry::new(self.a, self.leg_angles, self.branch_angles, h)
    }
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry::fum(0.0)
    }
}

/// Angle wrapped into (−π, π].
pub(crate) fn wrap(t: f64) -> f64 {
    let w = t.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

fn invalid(field: &'static str, reason: String) -> Error {
    Error::InvalidGeometry { field, reason }
}

fn check_angles(field: &'static str, angles: &[f64; 3]) -> Result<(), Error> {
    if let Some(t) = angles.iter().find(|t| !t.is_finite() || t.abs() > 4.0 * PI) {
        return Err(invalid(field, format!("angles must be finite radians within ±4π, got {t}")));
    }
    for i in 0..3 {
        for j in i + 1..3 {
            let d = wrap(angles[i] - angles[j]).abs();
            if d < MIN_SEPARATION {
                return Err(invalid(
                    field,
                    format!(
                        "entries {} and {} coincide ({:.3e} rad apart; at least {MIN_SEPARATION} rad needed)",
                        i + 1,
                        j + 1,
                        d
                    ),
                ));
            }
        }
    }
    // The three directions must not all lie in one half-plane, or the
    // moving star cannot balance the rods' lines (the 9×9 system is singular).
    let mut sorted = angles.map(|t| t.rem_euclid(2.0 * PI));
    sorted.sort_by(f64::total_cmp);
    let gaps = [sorted[1] - sorted[0], sorted[2] - sorted[1], 2.0 * PI - (sorted[2] - sorted[0])];
    if gaps.iter().any(|&g| g >= PI - MIN_SEPARATION) {
        return Err(invalid(
            field,
            "the three directions lie within a half-plane; every gap between neighbours must be < 180°".into(),
        ));
    }
    Ok(())
}

/// Workspace limits (MODEL.md §9). Build with [`Limits::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    stroke: [f64; 2],
    branch_length: [f64; 2],
    max_tilt: f64,
}

impl Limits {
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
            Some(t) => return Err(invalid("maxTilt", format!("need a cone angle in (0, π/2] rad, got {t}"))),
        };
        Ok(Limits { stroke, branch_length, max_tilt })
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_geometry_by_name() {
        let bad = |r: Result<Geometry, Error>, f: &str| match r {
            Err(Error::InvalidGeometry { field, .. }) => assert_eq!(field, f),
            other => panic!("expected an error on {f}, got {other:?}"),
        };
        bad(Geometry::new(0.0, FUM_LEG_ANGLES, FUM_LEG_ANGLES, 0.0), "a");
        bad(Geometry::new(f64::NAN, FUM_LEG_ANGLES, FUM_LEG_ANGLES, 0.0), "a");
        bad(Geometry::new(0.2, [0.0, 0.0, 2.0], FUM_LEG_ANGLES, 0.0), "legAngles");
        bad(Geometry::new(0.2, [0.0, 0.5, 1.0], FUM_LEG_ANGLES, 0.0), "legAngles");
        bad(Geometry::new(0.2, FUM_LEG_ANGLES, [0.0, 2.0 * PI, 3.0], 0.0), "branchAngles");
        bad(Geometry::new(0.2, FUM_LEG_ANGLES, FUM_LEG_ANGLES, f64::INFINITY), "h");
        assert!(Geometry::fum(0.08).is_symmetric());
        assert!(!Geometry::new(0.2, [0.0, 2.0, 4.0], [0.0, 2.0, 4.0], 0.0).unwrap().is_symmetric());
    }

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
            Err(Error::InvalidGeometry { field: "maxTilt", .. })
        ));
    }
}
