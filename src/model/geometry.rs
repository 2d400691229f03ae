//! The robot's geometry (MODEL.md §1), validated on construction.

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::error::Error;
use super::parts::{
    actuator_direction, branch_direction, branch_offset_frame, leg_frame, Deviations, ACTUATOR_DIRECTION, BASE_POINT,
    BRANCH_DIRECTION, BRANCH_OFFSET, GROUPS, JOINT_OFFSET, PER_LEG, TOOL,
};

/// Geometry of a 3-PSP robot: the design (a, θ_i, φ_i, h) and, for a built
/// machine, the deviations of its 39 part parameters from it (MODEL.md §12,
/// [`Deviations`]). Build it with [`Geometry::new`] and
/// [`Geometry::built`], which check every parameter; the fields are
/// read-only afterwards.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    a: f64,
    leg_angles: [f64; 3],
    branch_angles: [f64; 3],
    h: f64,
    deviations: Deviations,
    /// Rod base points A_i in {B}.
    base: [Vector3<f64>; 3],
    /// Actuator directions d_i in {B}, with their derivatives in the two
    /// tilt parameters.
    actuator_dirs: [(Vector3<f64>, [Vector3<f64>; 2]); 3],
    /// Joint-centre offsets o_i in {B}.
    joint_offsets: [Vector3<f64>; 3],
    /// Branch directions u_i in {T}, with their derivatives in the two
    /// angle parameters.
    branch_dirs: [(Vector3<f64>, [Vector3<f64>; 2]); 3],
    /// Branch offsets c_i in {T}.
    branch_offsets: [Vector3<f64>; 3],
    /// Tool offset p_T in {T}.
    tool: Vector3<f64>,
    /// Per leg, its frame in {B}: radial, tangential, axial.
    leg_frames: [[Vector3<f64>; 3]; 3],
    /// Per leg, its branch offset's frame in {T}: in-plane, normal.
    offset_frames: [[Vector3<f64>; 2]; 3],
    /// The 0/120/240° layout with branches along the legs.
    symmetric_layout: bool,
}

/// The largest deviation [`Geometry::built`] accepts: lengths up to a / 10,
/// angles up to 0.1 rad (5.7°). Beyond them the machine is another design,
/// not a built one, and first-order budgets mean little.
pub const MAX_DEVIATION: [f64; 2] = [0.1, 0.1];

/// The paper's FUM robot: base radius a = 0.181 m.
pub const FUM_A: f64 = 0.181;
/// The paper's leg angles 0°, 120°, 240°.
pub const FUM_LEG_ANGLES: [f64; 3] = [0.0, 2.0 * PI / 3.0, 4.0 * PI / 3.0];

/// The base radii accepted, m: from a 1 mm micro-robot to a 100 m
/// structure. Outside them the loop equations mix lengths that differ by
/// many orders of magnitude from the limits' defaults, and no physical
/// machine is meant.
pub const BASE_RADIUS_RANGE: [f64; 2] = [1e-3, 100.0];

/// Largest |leg or branch angle| accepted, rad (±4π: two turns either way).
pub const MAX_ANGLE: f64 = 4.0 * PI;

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
            return Err(out_of_range(
                "a",
                a,
                ([a_min, a_max], [false, false], false),
                format!("base radius must be > 0, a length from {a_min} m to {a_max} m; got {a}"),
            ));
        }
        check_angles("legAngles", &leg_angles)?;
        check_angles("branchAngles", &branch_angles)?;
        if !h.is_finite() || h.abs() >= 10.0 * a {
            return Err(out_of_range(
                "h",
                h,
                ([-10.0 * a, 10.0 * a], [true, true], false),
                format!("tool length must be finite with |h| < 10 a = {} m, got {h}", 10.0 * a),
            ));
        }
        let same = |x: f64, y: f64| wrap(x - y).abs() < 1e-12;
        let symmetric_layout =
            (0..3).all(|i| same(leg_angles[i], FUM_LEG_ANGLES[i]) && same(branch_angles[i], FUM_LEG_ANGLES[i]));
        let nominal = Geometry {
            a,
            leg_angles,
            branch_angles,
            h,
            deviations: Deviations::zeros(),
            base: [Vector3::zeros(); 3],
            actuator_dirs: [(Vector3::z(), [Vector3::zeros(); 2]); 3],
            joint_offsets: [Vector3::zeros(); 3],
            branch_dirs: [(Vector3::zeros(), [Vector3::zeros(); 2]); 3],
            branch_offsets: [Vector3::zeros(); 3],
            tool: Vector3::zeros(),
            leg_frames: [[Vector3::zeros(); 3]; 3],
            offset_frames: [[Vector3::zeros(); 2]; 3],
            symmetric_layout,
        };
        Ok(nominal.with(Deviations::zeros()))
    }

    /// The machine of this design built with part deviations `deviations`
    /// (the 39 parameters of [`Deviations`], m and rad), replacing
    /// any this geometry has. Zero deviations give the design back, bit for
    /// bit.
    ///
    /// # Errors
    /// [`Error::InvalidGeometry`] on `deviations`, naming the parameter, when
    /// one is not finite or exceeds [`MAX_DEVIATION`].
    pub fn built(&self, deviations: &Deviations) -> Result<Geometry, Error> {
        let [length, angle] = MAX_DEVIATION;
        for (p, &x) in deviations.iter().enumerate() {
            let g = &GROUPS[super::parts::source_group(3 + p)];
            let limit = if g.angle { angle } else { length * self.a };
            if !(x.is_finite() && x.abs() <= limit) {
                let leg = super::parts::source_leg(3 + p).map(|i| format!(" of leg {}", i + 1)).unwrap_or_default();
                let unit = if g.angle { "rad" } else { "m" };
                return Err(out_of_range(
                    "deviations",
                    x,
                    ([-limit, limit], [false, false], g.angle),
                    format!("{}{leg} must be finite and at most {limit} {unit} in size, got {x}", g.name),
                ));
            }
        }
        Ok(self.with(*deviations))
    }

    /// This design with `d` (unchecked), every derived vector recomputed.
    fn with(mut self, d: Deviations) -> Geometry {
        for i in 0..3 {
            let p = &d.as_slice()[PER_LEG * i..PER_LEG * (i + 1)];
            let frame = leg_frame(self.leg_angles[i]);
            let [r, t, z] = frame;
            let (s, c) = self.leg_angles[i].sin_cos();
            let at = |k: usize| r * p[k] + t * p[k + 1] + z * p[k + 2];
            self.base[i] = Vector3::new(self.a * c, self.a * s, 0.0) + at(BASE_POINT);
            self.actuator_dirs[i] = actuator_direction(&frame, p[ACTUATOR_DIRECTION], p[ACTUATOR_DIRECTION + 1]);
            self.joint_offsets[i] = at(JOINT_OFFSET);
            let phi = self.branch_angles[i];
            self.branch_dirs[i] = branch_direction(phi, p[BRANCH_DIRECTION], p[BRANCH_DIRECTION + 1]);
            let [w, n] = branch_offset_frame(phi);
            self.branch_offsets[i] = w * p[BRANCH_OFFSET] + n * p[BRANCH_OFFSET + 1];
            (self.leg_frames[i], self.offset_frames[i]) = (frame, [w, n]);
        }
        self.tool = Vector3::new(d[TOOL], d[TOOL + 1], self.h + d[TOOL + 2]);
        self.deviations = d;
        self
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
    /// The part deviations from the design (zero for the design itself).
    pub fn deviations(&self) -> &Deviations {
        &self.deviations
    }
    /// Tool offset p_T in {T}: (0, 0, h) by design.
    pub fn tool(&self) -> Vector3<f64> {
        self.tool
    }
    /// Rod base point A_i in {B}.
    pub fn base_point(&self, i: usize) -> Vector3<f64> {
        self.base[i]
    }
    /// Actuator direction d_i in {B} (unit; z_B by design).
    pub fn actuator_dir(&self, i: usize) -> Vector3<f64> {
        self.actuator_dirs[i].0
    }
    /// ∂d_i/∂(radial tilt, tangential tilt).
    pub fn actuator_dir_derivatives(&self, i: usize) -> [Vector3<f64>; 2] {
        self.actuator_dirs[i].1
    }
    /// Joint-centre offset o_i in {B} (zero by design).
    pub fn joint_offset(&self, i: usize) -> Vector3<f64> {
        self.joint_offsets[i]
    }
    /// Branch direction u_i in {T} (unit).
    pub fn branch_dir(&self, i: usize) -> Vector3<f64> {
        self.branch_dirs[i].0
    }
    /// ∂u_i/∂(in-plane angle, tilt).
    pub fn branch_dir_derivatives(&self, i: usize) -> [Vector3<f64>; 2] {
        self.branch_dirs[i].1
    }
    /// Leg i's frame in {B}: radial r̂_i, tangential t̂_i, axial z_B
    /// ([`Deviations`]).
    pub fn leg_frame(&self, i: usize) -> [Vector3<f64>; 3] {
        self.leg_frames[i]
    }
    /// Leg i's branch-offset frame in {T}: in-plane ŵ_i, normal z_T.
    pub fn branch_offset_frame(&self, i: usize) -> [Vector3<f64>; 2] {
        self.offset_frames[i]
    }
    /// Branch offset c_i in {T} (zero by design).
    pub fn branch_offset(&self, i: usize) -> Vector3<f64> {
        self.branch_offsets[i]
    }
    /// True for the design itself (every deviation zero).
    pub fn is_nominal(&self) -> bool {
        self.deviations.iter().all(|&x| x == 0.0)
    }
    /// True for the 0/120/240° layout with branches along the legs, built
    /// without deviations: where the closed forms of MODEL.md §3 hold.
    pub fn is_symmetric(&self) -> bool {
        self.symmetric_layout && self.is_nominal()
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

/// A parameter `field` = `value` outside `(range, open ends, is an angle)`.
pub(crate) fn out_of_range(
    field: &'static str,
    value: f64,
    bounds: ([f64; 2], [bool; 2], bool),
    reason: String,
) -> Error {
    let (range, open, angle) = bounds;
    Error::OutOfRange { field, value, range, open, angle, reason }
}

fn check_angles(field: &'static str, angles: &[f64; 3]) -> Result<(), Error> {
    if let Some(t) = angles.iter().find(|t| !t.is_finite() || t.abs() > MAX_ANGLE) {
        return Err(out_of_range(
            field,
            *t,
            ([-MAX_ANGLE, MAX_ANGLE], [false, false], true),
            format!("angles must be finite radians within ±4π, got {t}"),
        ));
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
            Err(Error::InvalidGeometry { field, .. } | Error::OutOfRange { field, .. }) => assert_eq!(field, f),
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

    #[test]
    fn zero_deviations_are_the_design_bit_for_bit() {
        // The design's vectors as the paper writes them (MODEL.md §1).
        let g = Geometry::fum(0.08);
        for (i, &t) in FUM_LEG_ANGLES.iter().enumerate() {
            assert_eq!(g.base_point(i), Vector3::new(FUM_A * t.cos(), FUM_A * t.sin(), 0.0));
            assert_eq!(g.branch_dir(i), Vector3::new(t.cos(), t.sin(), 0.0));
            assert_eq!(g.actuator_dir(i), Vector3::z());
            assert_eq!((g.joint_offset(i), g.branch_offset(i)), (Vector3::zeros(), Vector3::zeros()));
        }
        assert_eq!(g.tool(), Vector3::new(0.0, 0.0, 0.08));
        assert_eq!(g.built(&Deviations::zeros()).unwrap(), g);
        let mut d = Deviations::zeros();
        d[TOOL + 2] = 1e-6;
        let b = g.built(&d).unwrap();
        assert!(!b.is_symmetric() && !b.is_nominal() && b.tool().z == 0.08 + 1e-6);
    }

    #[test]
    fn deviations_set_the_vectors_in_the_leg_frames() {
        // Leg 2 (θ = 120°): 1 mm radially moves A_2 along (cos θ, sin θ, 0);
        // an axial joint offset of 2 mm is o_2 = 2 mm z_B; a branch-offset
        // normal of 3 mm is c_2 = 3 mm z_T.
        let g = Geometry::fum(0.0);
        let mut d = Deviations::zeros();
        d[PER_LEG + BASE_POINT] = 1e-3;
        d[PER_LEG + JOINT_OFFSET + 2] = 2e-3;
        d[PER_LEG + BRANCH_OFFSET + 1] = 3e-3;
        let b = g.built(&d).unwrap();
        let t = FUM_LEG_ANGLES[1];
        assert!((b.base_point(1) - (FUM_A + 1e-3) * Vector3::new(t.cos(), t.sin(), 0.0)).amax() < 1e-16);
        assert_eq!(
            (b.joint_offset(1), b.branch_offset(1)),
            (Vector3::new(0.0, 0.0, 2e-3), Vector3::new(0.0, 0.0, 3e-3))
        );
        d[5] = f64::NAN;
        let e = g.built(&d).unwrap_err().to_string();
        assert!(e.contains("deviations") && e.contains("jointOffset.radial of leg 1"), "{e}");
        d[5] = 0.5;
        assert!(g.built(&d).is_err(), "50 cm is no deviation of a 18 cm robot");
    }
}
