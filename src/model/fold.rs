//! Where the XYZ `flat` branch's rays from the centre end, and where they
//! part ([`FoldTable`]): the table a sweep on the closed-form route builds
//! once per sweep to reject cells beyond the fold and to keep its warm
//! starts from carrying a solution across a cut (h ≠ 0, symmetric layout).

use nalgebra::Vector2;

use super::closed_form::tip_xy;
use super::continuation::{follow, MAX_TILT_JUMP, MIN_STEP};
use super::fast::{tilt_step, STEP_TOLERANCE, TILT_LIMIT, TILT_LIMIT_DEG};
use super::pose::Trig;

/// Where the XYZ `flat` branch ends along rays from the centre (h ≠ 0): the
/// fold radius at 720 directions, found once per sweep (the tip's plane
/// motion tip_xy(α, β) does not depend on z). Used only to reject cells
/// that lie clearly beyond the fold without continuing a ray to each of
/// them; every other cell is still decided by [`xyz_tilt`](super::fast::xyz_tilt).
///
/// It also holds the cuts of that rule: on a mirror half-line of the
/// layout the fold may have a cusp, past which the rays on either side of
/// the half-line reach two mirror solutions, so the branch jumps across it
/// (`axis_cusp`). A warm start from a neighbour is used only where it
/// does not carry one side's solution across a cut
/// ([`FoldTable::warm_start`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FoldTable {
    a: f64,
    h: f64,
    radius: Vec<f64>,
    /// Each cut: the half-line's unit direction and the radius from which
    /// it cuts (the cusp's, less the margin). Empty for most robots (the
    /// FUM robot's fold ends the rays before any cusp is passed).
    cuts: Vec<Cut>,
}

/// A cut of the ray rule ([`FoldTable`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cut {
    /// The half-line's unit direction.
    dir: Vector2<f64>,
    /// The table's direction along it (the cuts lie at multiples of 60°).
    index: usize,
    /// Where it starts, m: the cusp's radius less the margin.
    radius: f64,
}

/// Directions of a [`FoldTable`]: a 0.5° step.
const FOLD_DIRECTIONS: usize = 720;
/// Relative margin over the larger of the two bracketing radii. It covers
/// the table's two errors: near a cusp the fold radius falls off linearly
/// with the angle, which at a 0.5° step loses 0.2 % for the FUM robot at
/// h = 0.08 m, and each radius is found to the continuation's resolution
/// (0.1 mm of the 1 m ray, 0.16 % of the cusp radius). Each cell in the
/// margin costs a ray continuation that fails, so it is kept small (3 %
/// made the h = 0.08 m sweep 20 % slower).
const FOLD_MARGIN: f64 = 1.01;

impl FoldTable {
    /// The table for base radius `a` and tool length `h ≠ 0`.
    ///
    /// The symmetric layout is unchanged by a 120° turn that relabels the
    /// legs, so the fold radius has period 120°: one third of the rays are
    /// marched and repeated.
    pub fn new(a: f64, h: f64) -> FoldTable {
        let third: Vec<f64> = (0..FOLD_DIRECTIONS / 3)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / FOLD_DIRECTIONS as f64;
                fold_radius(a, h, Vector2::new(t.cos(), t.sin()))
            })
            .collect();
        let radius = third.repeat(3);
        // A cusp cuts only if the rays beside the half-line go on past it
        // (the FUM robot's fold ends them at its cusps).
        let n = FOLD_DIRECTIONS;
        let mut cuts = Vec::new();
        for (sign, first) in [(1.0, 0), (-1.0, n / 2)] {
            let Some(r) = axis_cusp(a, h, sign) else { continue };
            if radius[first + 1].max(radius[(first + n - 1) % n]) <= FOLD_MARGIN * r {
                continue;
            }
            for k in 0..3 {
                let index = (first + k * n / 3) % n;
                let t = 2.0 * std::f64::consts::PI * index as f64 / n as f64;
                cuts.push(Cut { dir: Vector2::new(t.cos(), t.sin()), index, radius: r / FOLD_MARGIN });
            }
        }
        FoldTable { a, h, radius, cuts }
    }

    /// `warm` (the flat-branch tilt of a point near `target`), if Newton
    /// from it may be used for `target`; `None`: continue `target`'s own
    /// ray. Refused when the segment from the point `warm` solves to
    /// `target` crosses or touches a cut, or when `target` lies within
    /// `band` of one (a warm start extrapolated from cells up to `band`
    /// away). Free for a robot without cuts; else one evaluation of
    /// tip_xy.
    pub fn warm_start(&self, target: Vector2<f64>, warm: Option<Vector2<f64>>, band: f64) -> Option<Vector2<f64>> {
        let w = warm?;
        if self.cuts.is_empty() {
            return Some(w);
        }
        let from = tip_xy(self.a, self.h, &Trig::new(w.x, w.y)).0;
        let blocked = self.cuts.iter().any(|c| {
            let near = c.dir.dot(&target) >= c.radius - band && c.dir.perp(&target).abs() <= band;
            near || crosses(from, target, c.dir, c.radius)
        });
        (!blocked).then_some(w)
    }

    /// True when `target` lies beyond the fold by more than the margin, so
    /// the flat branch certainly has no solution there. Never past a cut
    /// in the two directions on either side of it: the ray along the cut
    /// ends at the cusp, the rays beside it go on.
    pub fn surely_outside(&self, target: Vector2<f64>) -> bool {
        let r = target.norm();
        let t = target.y.atan2(target.x).rem_euclid(2.0 * std::f64::consts::PI);
        let x = t / (2.0 * std::f64::consts::PI) * FOLD_DIRECTIONS as f64;
        let k = (x.floor() as usize) % FOLD_DIRECTIONS;
        let next = (k + 1) % FOLD_DIRECTIONS;
        if self.cuts.iter().any(|c| (c.index == k || c.index == next) && r >= c.radius) {
            return false;
        }
        r > FOLD_MARGIN * self.radius[k].max(self.radius[next])
    }
}

/// Longest ray the fold table follows, m.
const FOLD_RAY: f64 = 1.0;

/// True when the segment from `p` to `q` meets the half-line of unit
/// direction `d` at a radius of at least `r` (touching it counts).
fn crosses(p: Vector2<f64>, q: Vector2<f64>, d: Vector2<f64>, r: f64) -> bool {
    let (cp, cq) = (d.perp(&p), d.perp(&q));
    if cp * cq > 0.0 {
        return false;
    }
    if cp == cq {
        // Both on the line: the segment lies along it.
        return d.dot(&p).max(d.dot(&q)) >= r;
    }
    let t = cp / (cp - cq);
    d.dot(&(p + (q - p) * t)) >= r
}

/// The cusp of the fold on the half-line x = `sign` · r, y = 0 (`sign` ±1)
/// of the symmetric layout, if the flat branch passes it: its radius, m.
///
/// The tip's plane motion is symmetric under y → −y with α → −α (and so
/// about every half-line at a multiple of 60°, turned by 120°), so on this
/// half-line the flat branch is the symmetric solution (0, β(r)) of
/// tip_x(0, β) = `sign` · r, where det ∂tip/∂(α, β) = −(∂x/∂β)(∂y/∂α).
/// Followed outward, β(r) ends where its own problem folds (∂x/∂β = 0:
/// the branch ends there, as off the half-line) or where ∂y/∂α changes
/// sign first: there det changes sign, the fold has a cusp, and past it
/// the rays on either side of the half-line continue onto the two mirror
/// solutions (±α, β) that leave the symmetric one. `None` when β(r) folds
/// (or reaches the tilt limit or [`FOLD_RAY`]) first.
fn axis_cusp(a: f64, h: f64, sign: f64) -> Option<f64> {
    // At the flat pose ∂x/∂β = h and ∂y/∂α = −h (the tool's offset).
    let end = |keep_det: bool| {
        let step = |s: f64, beta: &f64| -> Option<f64> {
            let target = sign * FOLD_RAY * s;
            let b = solve_symmetric(a, h, target, *beta)?;
            let (_, j) = tip_xy(a, h, &Trig::new(0.0, b));
            let same_sheet = (b - beta).abs() < MAX_TILT_JUMP && j[(0, 1)] * h > 0.0;
            (same_sheet && (!keep_det || j[(1, 0)] * h < 0.0)).then_some(b)
        };
        match follow(0.0, 0.0, step) {
            Ok(_) => FOLD_RAY,
            Err(s) => FOLD_RAY * s,
        }
    };
    let (folds, cusp) = (end(false), end(true));
    // Two ends within the continuation's resolution are one fold.
    (cusp < folds - 2.0 * MIN_STEP * FOLD_RAY).then_some(cusp)
}

/// Newton on tip_x(0, β) = `target` from `start` with the rules of
/// [`solve_tilt`](super::fast::solve_tilt) (residual below 1e-14 m or a step below
/// [`STEP_TOLERANCE`], the residual shrinking at every step, steps of at
/// most 0.2 rad, |β| < [`TILT_LIMIT_DEG`]).
fn solve_symmetric(a: f64, h: f64, target: f64, start: f64) -> Option<f64> {
    let (mut b, mut last) = (start, f64::INFINITY);
    for _ in 0..16 {
        let (f, j) = tip_xy(a, h, &Trig::new(0.0, b));
        let r = f.x - target;
        if r.abs() < 1e-14 {
            return Some(b);
        }
        if r.abs() >= last || j[(0, 1)] == 0.0 {
            return None;
        }
        last = r.abs();
        let step = r / j[(0, 1)];
        b -= step.clamp(-0.2, 0.2);
        if b.abs() > TILT_LIMIT {
            return None;
        }
        if step.abs() < STEP_TOLERANCE {
            return Some(b);
        }
    }
    None
}

/// Follows the flat branch outward along `dir` until it ends (a fold, or
/// the tilt limit) and returns that radius, at most [`FOLD_RAY`]: the same
/// continuation and step test as a cell's ray, to the continuation's
/// resolution (0.1 mm here, inside the table's 1 % margin). A ray that
/// ends within [`TILT_LIMIT_BAND`] of the tilt limit counts as unbounded:
/// where Newton's iterates leave |α|, |β| < [`TILT_LIMIT_DEG`] depends on the path's
/// steps, so a cell's own ray may get farther than this one.
fn fold_radius(a: f64, h: f64, dir: Vector2<f64>) -> f64 {
    let mut last = Vector2::zeros();
    let end = follow(Vector2::zeros(), 0.0, |s, x| {
        let y = tilt_step(a, h, dir * (FOLD_RAY * s), x)?;
        last = y;
        Some(y)
    });
    match end {
        Err(s) if last.amax() < (TILT_LIMIT_DEG - TILT_LIMIT_BAND).to_radians() => FOLD_RAY * s,
        _ => FOLD_RAY,
    }
}

/// How close to the tilt limit [`TILT_LIMIT_DEG`] (in degrees) the end of a
/// [`fold_radius`] ray counts as the limit's rather than a fold's.
const TILT_LIMIT_BAND: f64 = 5.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fast::xyz_tilt;
    use crate::model::{Branch, Geometry};

    #[test]
    fn fold_table_brackets_the_cusps_and_rejects_only_outside() {
        let (a, h) = (0.181, 0.08);
        let table = FoldTable::new(a, h);
        // MODEL §7: the cusps of the h = 0.08 m fold lie at r ≈ 0.0645 m.
        let max = table.radius.iter().copied().fold(0.0, f64::max);
        assert!((max - 0.0645).abs() < 1e-3, "largest fold radius {max}");
        // No point a cell's own ray continuation reaches is rejected, and
        // points well beyond the fold are; checked across each direction's
        // fold radius, between the table's directions.
        let g = Geometry::fum(h);
        for k in 0..360 {
            let t = (k as f64).to_radians() + 0.0013;
            let dir = Vector2::new(t.cos(), t.sin());
            let r = fold_radius(a, h, dir);
            for f in [0.9, 0.97, 0.995, 1.005, 1.03] {
                let p = dir * (r * f);
                if xyz_tilt(&g, p, Branch::Flat, None).is_some() {
                    assert!(!table.surely_outside(p), "direction {k}°, {f} of the fold radius");
                }
            }
            assert!(xyz_tilt(&g, dir * (r * 0.99), Branch::Flat, None).is_some(), "direction {k}°");
            assert!(table.surely_outside(dir * (r * 1.05 + 1e-3)), "direction {k}°");
        }
    }

    #[test]
    fn cuts_lie_where_the_rays_on_either_side_part() {
        // The FUM robot at h = 0.08 m: its rays end at the fold's cusps.
        assert!(FoldTable::new(0.181, 0.08).cuts.is_empty());
        // A tool longer than the base radius: cuts opposite the legs.
        let (a, h) = (0.12, 0.2);
        let g = Geometry::new(a, crate::model::FUM_LEG_ANGLES, crate::model::FUM_LEG_ANGLES, h).unwrap();
        let table = FoldTable::new(a, h);
        let mut angles: Vec<f64> =
            table.cuts.iter().map(|c| c.dir.y.atan2(c.dir.x).to_degrees().rem_euclid(360.0)).collect();
        angles.sort_by(f64::total_cmp);
        assert!(angles.len() == 3 && angles.iter().zip([60.0, 180.0, 300.0]).all(|(x, y)| (x - y).abs() < 1e-9));
        // The rays 0.06° either side of each cut (their own continuations)
        // agree within 0.06 rad 3 % before its cusp and part by more than
        // 0.25 rad 3 % past it.
        for c in &table.cuts {
            let (cusp, t) = (c.radius * FOLD_MARGIN, c.dir.y.atan2(c.dir.x));
            let gap = |f: f64| {
                let side =
                    |e: f64| xyz_tilt(&g, Vector2::new((t + e).cos(), (t + e).sin()) * (cusp * f), Branch::Flat, None);
                (side(1e-3).unwrap() - side(-1e-3).unwrap()).amax()
            };
            assert!(gap(0.97) < 0.06 && gap(1.03) > 0.25, "{c:?}: {} before, {} past", gap(0.97), gap(1.03));
        }
    }

    #[test]
    fn a_segment_crosses_a_half_line_only_past_its_start() {
        let (d, r) = (Vector2::new(1.0, 0.0), 0.5);
        let p = |x: f64, y: f64| Vector2::new(x, y);
        assert!(crosses(p(0.6, -0.1), p(0.6, 0.1), d, r));
        assert!(!crosses(p(0.4, -0.1), p(0.4, 0.1), d, r), "before the start");
        assert!(!crosses(p(-0.6, -0.1), p(-0.6, 0.1), d, r), "the other half of the line");
        assert!(!crosses(p(0.6, 0.1), p(0.7, 0.2), d, r), "one side");
        assert!(crosses(p(0.6, 0.1), p(0.7, 0.0), d, r), "touching counts");
        assert!(crosses(p(0.4, 0.0), p(0.6, 0.0), d, r), "along the line");
        assert!(crosses(p(0.3, -0.1), p(0.7, 0.1), d, r), "through the start");
    }
}
