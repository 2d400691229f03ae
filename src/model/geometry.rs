//! The robot's geometry (MODEL.md §1), validated on construction.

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

/// The base radii accepted, m: from a 1 mm micro-robot to a 100 m
/// structure. Outside them the loop equations mix lengths that differ by
/// many orders of magnitude from the limits' defaults, and no physical
/// machine is meant.
pub const BASE_RADIUS_RANGE: [f64; 2] = [1e-3, 100.0];

/// Smallest angular separation between two legs (or two branches) accepted.
const MIN_SEPARATION: f64 = 1e-3;

impl Geometry {
    /// A robot with base radius `a` (m), leg angles θ_i, branch angles φ_i
    /// of the moving star in {T} (rad) and tool length `h` (m) along the MS
    /// normal.
    ///
    /// # Errors
    /// [`Error::InvalidGeometry`] naming the parameter when a value is not
    /// finite, `a` is outside [`BASE_RADIUS_RANGE`], two legs or two
    /// branches coincide (closer than 1e-3 rad) or lie within a half-plane,
    /// or |h| ≥ 10 a.
    pub fn new(a: f64, leg_angles: [f64; 3], branch_angles: [f64; 3], h: f64) -> Result<Geometry, Error> {
        let [a_min, a_max] = BASE_RADIUS_RANGE;
        if !(a >= a_min && a <= a_max) {
            return Err(invalid(
                "a",
                format!("base radius must be > 0, a length from {a_min} m to {a_max} m; got {a}"),
            ));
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

pub(crate) fn invalid(field: &'static str, reason: String) -> Error {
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
        bad(Geometry::new(1e-300, FUM_LEG_ANGLES, FUM_LEG_ANGLES, 0.0), "a");
        bad(Geometry::new(1e300, FUM_LEG_ANGLES, FUM_LEG_ANGLES, 0.0), "a");
        assert!(Geometry::new(1e-3, FUM_LEG_ANGLES, FUM_LEG_ANGLES, 0.0).is_ok());
        assert!(Geometry::new(100.0, FUM_LEG_ANGLES, FUM_LEG_ANGLES, 0.0).is_ok());
        bad(Geometry::new(0.2, [0.0, 0.0, 2.0], FUM_LEG_ANGLES, 0.0), "legAngles");
        bad(Geometry::new(0.2, [0.0, 0.5, 1.0], FUM_LEG_ANGLES, 0.0), "legAngles");
        bad(Geometry::new(0.2, FUM_LEG_ANGLES, [0.0, 2.0 * PI, 3.0], 0.0), "branchAngles");
        bad(Geometry::new(0.2, FUM_LEG_ANGLES, FUM_LEG_ANGLES, f64::INFINITY), "h");
        assert!(Geometry::fum(0.08).is_symmetric());
        assert!(!Geometry::new(0.2, [0.0, 2.0, 4.0], [0.0, 2.0, 4.0], 0.0).unwrap().is_symmetric());
    }
}
