//! Which branches a mode has on a geometry, and how they are computed: the
//! one place that decides between the closed forms and the generic route.

use super::branch::Branch;
use super::geometry::Geometry;
use super::mode::Mode;

/// How the continued branches of a mode are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Route {
    /// The closed forms of MODEL.md §3 (symmetric layout, XYZ or Zαβ).
    ClosedForm,
    /// Newton on the 9 loop equations, continued along the path.
    Generic,
}

/// The route for `mode` on `g`: the closed forms where they hold (the
/// symmetric layout, and a mode whose inputs are {x, y, z} or {z, α, β} in
/// any order), else the generic route. The one place this is decided.
pub fn route(g: &Geometry, mode: Mode) -> Route {
    if g.is_symmetric() && (mode.is_xyz() || mode.is_zab()) {
        Route::ClosedForm
    } else {
        Route::Generic
    }
}

/// The branches defined by continuation from the flat pose for `mode` on
/// `g` (module docs); empty for the other modes.
pub fn continued_branches(g: &Geometry, mode: Mode) -> &'static [Branch] {
    if mode.is_zab() {
        &[Branch::Principal]
    } else if mode.is_xyz() && g.h() == 0.0 {
        &[Branch::Principal, Branch::Mirror]
    } else if mode.is_xyz() {
        &[Branch::Flat]
    } else {
        &[]
    }
}

/// The branch used when a request names none: the first continued branch,
/// else [`Branch::Newton`].
pub fn default_branch(g: &Geometry, mode: Mode) -> Branch {
    continued_branches(g, mode).first().copied().unwrap_or(Branch::Newton)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_layout_has_the_same_continued_branches() {
        let skew = Geometry::new(0.2, [0.0, 1.9, 4.4], [0.1, 2.0, 4.2], 0.05).unwrap();
        for g in [Geometry::fum(0.0), Geometry::fum(0.08), skew] {
            assert_eq!(default_branch(&g, Mode::ZAB), Branch::Principal);
            let xyz = if g.h() == 0.0 { Branch::Principal } else { Branch::Flat };
            assert_eq!(default_branch(&g, Mode::XYZ), xyz);
        }
        assert_eq!(route(&skew, Mode::XYZ), Route::Generic);
        assert_eq!(route(&Geometry::fum(0.08), Mode::XYZ), Route::ClosedForm);
    }
}
