//! Helpers shared by the integration tests (each test crate includes this
//! module with `mod common;` and uses what it needs).
#![allow(dead_code)]

use nalgebra::{Matrix3, Vector3};
use psp3::model::Geometry;

/// Degrees → radians.
pub(crate) fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// A non-symmetric robot: legs at 0°, 110°, 235°, branches at 20°, 100°,
/// 250° (different from the legs), a = 0.2 m, tool length `h`.
pub(crate) fn skew_geometry(h: f64) -> Geometry {
    Geometry::new(0.2, [0.0, deg(110.0), deg(235.0)], [deg(20.0), deg(100.0), deg(250.0)], h).unwrap()
}

/// A second non-symmetric robot, the one of issue 9: legs at 0°, 110°,
/// 250° with the branches along them, a = 0.181 m, tool length `h`.
pub(crate) fn issue9_geometry(h: f64) -> Geometry {
    let legs = [0.0, deg(110.0), deg(250.0)];
    Geometry::new(0.181, legs, legs, h).unwrap()
}

/// The axial vector of the skew part of `m`.
pub(crate) fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) / 2.0
}
