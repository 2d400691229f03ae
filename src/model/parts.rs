//! The geometric error sources of a built machine (MODEL.md §12): the 39
//! parameters of its parts, how they are named and grouped, and the
//! vectors of the loop equations they set.
//!
//! Per leg i (12 parameters, in this order), in the leg's frame
//! (radial r̂_i = (cos θ_i, sin θ_i, 0), tangential t̂_i = z_B × r̂_i,
//! axial z_B) or the branch's frame in {T} (in-plane ŵ_i = z_T × u_i of the
//! nominal branch, normal z_T):
//!
//! | index | part | components | unit |
//! |---|---|---|---|
//! | 0–2 | base point A_i (its axial part is the actuator's zero) | radial, tangential, axial | m |
//! | 3–4 | actuator direction d_i, tilt towards | radial, tangential | rad |
//! | 5–7 | joint-centre offset o_i on the slider | radial, tangential, axial | m |
//! | 8–9 | branch direction u_i in {T} | in-plane angle, out-of-plane tilt | rad |
//! | 10–11 | branch offset c_i ⟂ u_i in {T} | in-plane, normal | m |
//!
//! then the tool offset p_T in {T} (indices 36–38: x, y, z; m). The
//! nominal machine has every parameter 0: A_i = a r̂_i, d_i = z_B, o_i = 0,
//! u_i = (cos φ_i, sin φ_i, 0), c_i = 0, p_T = (0, 0, h).
//!
//! The error sources of a budget are the three actuators' position errors
//! (sources 0–2) and these 39 (sources 3–41); they form the 16 [`GROUPS`]
//! ("the same tolerance for all legs").

use nalgebra::{SVector, Vector3};

/// Number of geometric parameters.
pub const PARAMETER_COUNT: usize = 39;
/// Parameters per leg.
pub const PER_LEG: usize = 12;
/// Index of the first tool-offset parameter.
pub const TOOL: usize = 3 * PER_LEG;
/// Number of error sources: 3 actuators and the 39 parameters.
pub const SOURCE_COUNT: usize = 3 + PARAMETER_COUNT;

/// Within-leg index of the base point's radial component.
pub const BASE_POINT: usize = 0;
/// Within-leg index of the actuator direction's radial tilt.
pub const ACTUATOR_DIRECTION: usize = 3;
/// Within-leg index of the joint offset's radial component.
pub const JOINT_OFFSET: usize = 5;
/// Within-leg index of the branch direction's in-plane angle.
pub const BRANCH_DIRECTION: usize = 8;
/// Within-leg index of the branch offset's in-plane component.
pub const BRANCH_OFFSET: usize = 10;

/// The 39 parameters' deviations from the nominal machine (module docs'
/// order; m or rad).
pub type Deviations = SVector<f64, PARAMETER_COUNT>;
/// One value per error source: the 3 actuators (m), then the 39
/// parameters.
pub type SourceVector = SVector<f64, SOURCE_COUNT>;

/// A group of error sources that share a tolerance by default: one
/// component of one part, on every leg (or the tool's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Group {
    /// The JSON name, `part.component` (`actuator` for the actuators).
    pub name: &'static str,
    /// In words, for a table or a chart.
    pub label: &'static str,
    /// True for angles (rad), false for lengths (m).
    pub angle: bool,
    /// True when the group has one source per leg.
    pub per_leg: bool,
}

const fn group(name: &'static str, label: &'static str, angle: bool, per_leg: bool) -> Group {
    Group { name, label, angle, per_leg }
}

/// The 16 groups: the actuators, the 12 per-leg components in the module
/// docs' order, the tool's 3.
pub const GROUPS: [Group; 16] = [
    group("actuator", "actuator position", false, true),
    group("basePoint.radial", "base point, radial", false, true),
    group("basePoint.tangential", "base point, tangential", false, true),
    group("basePoint.axial", "base point, axial (actuator zero)", false, true),
    group("actuatorDirection.radial", "actuator direction, radial tilt", true, true),
    group("actuatorDirection.tangential", "actuator direction, tangential tilt", true, true),
    group("jointOffset.radial", "joint offset, radial", false, true),
    group("jointOffset.tangential", "joint offset, tangential", false, true),
    group("jointOffset.axial", "joint offset, axial", false, true),
    group("branchDirection.inPlane", "branch direction, in-plane angle", true, true),
    group("branchDirection.tilt", "branch direction, out-of-plane tilt", true, true),
    group("branchOffset.inPlane", "branch offset, in-plane", false, true),
    group("branchOffset.normal", "branch offset, normal", false, true),
    group("tool.x", "tool offset, x_T", false, false),
    group("tool.y", "tool offset, y_T", false, false),
    group("tool.z", "tool offset, z_T", false, false),
];

/// The group of error source `k` (< [`SOURCE_COUNT`]), as an index into
/// [`GROUPS`].
pub const fn source_group(k: usize) -> usize {
    match k {
        0..3 => 0,
        _ if k - 3 < TOOL => 1 + (k - 3) % PER_LEG,
        _ => 1 + PER_LEG + (k - 3 - TOOL),
    }
}

/// The 0-based leg of error source `k`, `None` for the tool.
pub fn source_leg(k: usize) -> Option<usize> {
    match k {
        0..3 => Some(k),
        _ if k - 3 < TOOL => Some((k - 3) / PER_LEG),
        _ => None,
    }
}

/// The sources of group `g` (an index into [`GROUPS`]), in source order.
pub fn group_sources(g: usize) -> impl Iterator<Item = usize> {
    (0..SOURCE_COUNT).filter(move |&k| source_group(k) == g)
}

/// A leg's frame in {B}: radial r̂, tangential t̂ = z_B × r̂, axial z_B.
pub(crate) fn leg_frame(theta: f64) -> [Vector3<f64>; 3] {
    let (s, c) = theta.sin_cos();
    [Vector3::new(c, s, 0.0), Vector3::new(-s, c, 0.0), Vector3::z()]
}

/// The actuator direction tilted by `radial` towards r̂ and `tangential`
/// towards t̂ of `frame` (rad), d = sin φr cos φt r̂ + sin φt t̂ + cos φr
/// cos φt z_B (a unit vector), with its partial derivatives.
pub(crate) fn actuator_direction(
    frame: &[Vector3<f64>; 3],
    radial: f64,
    tangential: f64,
) -> (Vector3<f64>, [Vector3<f64>; 2]) {
    let (sr, cr) = radial.sin_cos();
    let (st, ct) = tangential.sin_cos();
    let [r, t, z] = frame;
    let d = r * (sr * ct) + t * st + z * (cr * ct);
    let d_radial = r * (cr * ct) - z * (sr * ct);
    let d_tangential = -r * (sr * st) + t * ct - z * (cr * st);
    (d, [d_radial, d_tangential])
}

/// The branch direction in {T} at nominal angle `phi` turned by `in_plane`
/// about z_T and tilted by `tilt` out of the plane (rad),
/// u = (cos τ cos(φ + ψ), cos τ sin(φ + ψ), sin τ), with its partial
/// derivatives.
pub(crate) fn branch_direction(phi: f64, in_plane: f64, tilt: f64) -> (Vector3<f64>, [Vector3<f64>; 2]) {
    let (s, c) = (phi + in_plane).sin_cos();
    let (st, ct) = tilt.sin_cos();
    let u = Vector3::new(ct * c, ct * s, st);
    (u, [Vector3::new(-ct * s, ct * c, 0.0), Vector3::new(-st * c, -st * s, ct)])
}

/// The branch offset's frame in {T} for nominal branch angle `phi`:
/// in-plane ŵ = z_T × u (nominal), normal z_T.
pub(crate) fn branch_offset_frame(phi: f64) -> [Vector3<f64>; 2] {
    let (s, c) = phi.sin_cos();
    [Vector3::new(-s, c, 0.0), Vector3::z()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_cover_the_sources_in_order() {
        let counts: Vec<usize> = (0..GROUPS.len()).map(|g| group_sources(g).count()).collect();
        assert_eq!(counts, [3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 1, 1, 1]);
        assert_eq!((source_group(3 + BASE_POINT), source_group(3 + PER_LEG + BRANCH_OFFSET + 1)), (1, 12));
        assert_eq!((source_group(3 + TOOL), source_leg(3 + TOOL), source_leg(3 + PER_LEG)), (13, None, Some(1)));
        for (g, group) in GROUPS.iter().enumerate() {
            assert_eq!(group.per_leg, g < 13, "{}", group.name);
            let angle = matches!(group.name.split('.').next(), Some("actuatorDirection" | "branchDirection"));
            assert_eq!(group.angle, angle, "{}", group.name);
        }
    }

    #[test]
    fn directions_are_unit_with_their_derivatives() {
        let frame = leg_frame(2.0);
        for (a, b) in [(0.0, 0.0), (0.03, -0.02), (-0.4, 0.7)] {
            let h = 1e-6;
            let (d, dd) = actuator_direction(&frame, a, b);
            let (u, du) = branch_direction(2.0, a, b);
            assert!((d.norm() - 1.0).abs() < 1e-15 && (u.norm() - 1.0).abs() < 1e-15);
            let fd = |f: &dyn Fn(f64, f64) -> Vector3<f64>, k: usize| {
                let (p, m) = if k == 0 { (f(a + h, b), f(a - h, b)) } else { (f(a, b + h), f(a, b - h)) };
                (p - m) / (2.0 * h)
            };
            for k in 0..2 {
                assert!((fd(&|x, y| actuator_direction(&frame, x, y).0, k) - dd[k]).amax() < 1e-9);
                assert!((fd(&|x, y| branch_direction(2.0, x, y).0, k) - du[k]).amax() < 1e-9);
            }
        }
        // Nominal: exactly z_B and the in-plane branch.
        assert_eq!(actuator_direction(&frame, 0.0, 0.0).0, Vector3::z());
        assert_eq!(branch_direction(2.0, 0.0, 0.0).0, Vector3::new(2.0f64.cos(), 2.0f64.sin(), 0.0));
    }
}
