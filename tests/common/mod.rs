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

/// An SVG colour attribute for `c`: `#RRGGBB`.
pub(crate) fn hex(c: [u8; 3]) -> String {
    format!("#{:02X}{:02X}{:02X}", c[0], c[1], c[2])
}

/// The value of attribute `name` in an SVG element's text.
pub(crate) fn attr(element: &str, name: &str) -> f64 {
    let key = format!(" {name}=\"");
    let at = element.find(&key).unwrap_or_else(|| panic!("no {name} in {element}")) + key.len();
    element[at..].split('"').next().unwrap().parse().unwrap()
}

/// The x pixel of every vertical line (a two-point polyline) of colour `c`.
pub(crate) fn vertical_lines(svg: &str, c: [u8; 3]) -> Vec<f64> {
    let stroke = format!("stroke=\"{}\"", hex(c));
    svg.split('<')
        .filter(|e| e.starts_with("polyline") && e.contains(&stroke))
        .filter_map(|e| {
            let at = e.find("points=\"").unwrap() + "points=\"".len();
            let pts: Vec<(f64, f64)> = e[at..]
                .split('"')
                .next()
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            (pts.len() == 2 && pts[0].0 == pts[1].0 && pts[0].1 != pts[1].1).then_some(pts[0].0)
        })
        .collect()
}
