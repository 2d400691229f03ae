//! Contours of a heatmap's grids by marching squares between cell centres:
//! det = 0 (the mode's IKS locus) and a field at a level (a threshold).

use super::colour::unreachable;
use super::frame::axis_value;
use super::grid::CellGrid;

/// Line segments (SI (u, v) pairs) of the det = 0 contour between cell
/// centres, by marching squares with linear interpolation. Only squares
/// whose four corners have status 0, 1 or 6 and a finite det take part; det = 0
/// counts as positive, so a zero grid line is drawn once.
/// No segments for a grid without det.
pub(super) fn det_contour(grid: &CellGrid<'_>) -> Vec<[(f64, f64); 2]> {
    grid.det.map(|det| level_contour(grid, det, 0.0)).unwrap_or_default()
}

/// Line segments of the contour `grid = level`, as [`det_contour`] finds
/// det = 0 (a cell at the level counts as above it).
pub(super) fn level_contour(sweep: &CellGrid<'_>, grid: &[Option<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let (nu, nv) = (sweep.u.count, sweep.v.count);
    let det = |iu: usize, iv: usize| -> Option<f64> {
        let i = iv * nu + iu;
        if unreachable(sweep.status.get(i).copied().unwrap_or(2)) {
            return None;
        }
        grid.get(i).copied().flatten().filter(|d| d.is_finite()).map(|d| d - level)
    };
    let mut segments = Vec::new();
    for iv in 0..nv.saturating_sub(1) {
        for iu in 0..nu.saturating_sub(1) {
            let corners = [(iu, iv), (iu + 1, iv), (iu + 1, iv + 1), (iu, iv + 1)];
            let mut d = [0.0; 4];
            let mut ok = true;
            for (k, (a, b)) in corners.iter().enumerate() {
                match det(*a, *b) {
                    Some(x) => d[k] = x,
                    None => ok = false,
                }
            }
            if !ok {
                continue;
            }
            let at = |k: usize| {
                let (a, b) = corners[k];
                (axis_value(&sweep.u, a), axis_value(&sweep.v, b))
            };
            // Crossing on edge k (corner k → corner k+1), if any.
            let crossing = |k: usize| -> Option<(f64, f64)> {
                let (a, b) = (d[k], d[(k + 1) % 4]);
                if (a >= 0.0) == (b >= 0.0) {
                    return None;
                }
                let t = a / (a - b);
                let (pa, pb) = (at(k), at((k + 1) % 4));
                Some((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)))
            };
            // On the stack: a map's 40 000 squares are drawn on every redraw.
            let e: [Option<(f64, f64)>; 4] = std::array::from_fn(crossing);
            let mut found = [(0.0, 0.0); 4];
            let mut n = 0;
            for p in e.iter().flatten() {
                found[n] = *p;
                n += 1;
            }
            match n {
                2 => segments.push([found[0], found[1]]),
                4 => {
                    // Saddle: the centre's sign decides which corners join.
                    let centre = d.iter().sum::<f64>() / 4.0;
                    let pairs = if (centre >= 0.0) == (d[0] >= 0.0) { [(0, 1), (2, 3)] } else { [(3, 0), (1, 2)] };
                    for (a, b) in pairs {
                        if let (Some(p), Some(q)) = (e[a], e[b]) {
                            segments.push([p, q]);
                        }
                    }
                }
                _ => {}
            }
        }
    }
    segments
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::AxisInput;
    use crate::plot::units::Kind;

    /// A grid over u, v ∈ {0, 1, …, count − 1} (step 1) with a status per
    /// cell, `status` (row v = 0 first); the values are the test's own.
    fn grid<'a>(count: usize, status: &'a [u8]) -> CellGrid<'a> {
        let axis = AxisInput { min: 0.0, max: (count - 1) as f64, count };
        CellGrid {
            names: ["u".into(), "v".into()],
            kinds: [Kind::Length, Kind::Length],
            u: axis,
            v: axis,
            status,
            det: None,
            context: String::new(),
        }
    }

    #[test]
    fn a_straight_crossing_is_one_segment_per_square_at_the_interpolated_point() {
        // values = u − 0.5 on a 3 × 3 grid: the level 0 at u = 0.5, by hand.
        let values: Vec<Option<f64>> = (0..9).map(|i| Some((i % 3) as f64 - 0.5)).collect();
        let status = [0u8; 9];
        let segments = level_contour(&grid(3, &status), &values, 0.0);
        assert_eq!(segments, vec![[(0.5, 0.0), (0.5, 1.0)], [(0.5, 1.0), (0.5, 2.0)]]);
        // At level 1 the crossing moves to u = 1.5.
        let segments = level_contour(&grid(3, &status), &values, 1.0);
        assert_eq!(segments, vec![[(1.5, 0.0), (1.5, 1.0)], [(1.5, 1.0), (1.5, 2.0)]]);
    }

    #[test]
    fn a_corner_at_the_level_counts_as_above_it() {
        // One corner at the level, three below: it is above, so the two
        // edges from it are crossed at it (t = 0 and t = 1): a segment of
        // length 0 at (0, 0). Were it below, no corner would be above.
        let values = [Some(0.0), Some(-1.0), Some(-1.0), Some(-1.0)];
        let status = [0u8; 4];
        assert_eq!(level_contour(&grid(2, &status), &values, 0.0), vec![[(0.0, 0.0), (0.0, 0.0)]]);
    }

    #[test]
    fn a_saddle_joins_the_corners_by_the_centres_sign_and_unreachable_corners_draw_nothing() {
        // Corners (0,0) = 1, (1,0) = −1, (0,1) = −1, (1,1) = 1: centre 0,
        // which counts as the sign of corner (0,0), so edges 0–1 and 2–3
        // join (corners in the order (0,0), (1,0), (1,1), (0,1)).
        let values = [Some(1.0), Some(-1.0), Some(-1.0), Some(1.0)];
        let status = [0u8; 4];
        let segments = level_contour(&grid(2, &status), &values, 0.0);
        assert_eq!(segments, vec![[(0.5, 0.0), (1.0, 0.5)], [(0.5, 1.0), (0.0, 0.5)]]);
        // With (1,1) = 0.9 the centre is −0.025: edges 3–0 and 1–2 join,
        // edge 1 crossed at v = 1/1.9 and edge 2 at u = 1/1.9 (by hand).
        let values = [Some(1.0), Some(-1.0), Some(-1.0), Some(0.9)];
        let segments = level_contour(&grid(2, &status), &values, 0.0);
        let expected = [[(0.0, 0.5), (0.5, 0.0)], [(1.0, 1.0 / 1.9), (1.0 / 1.9, 1.0)]];
        assert_eq!(segments.len(), 2);
        for (got, want) in segments.iter().zip(&expected) {
            for (p, q) in got.iter().zip(want) {
                assert!((p.0 - q.0).abs() < 1e-15 && (p.1 - q.1).abs() < 1e-15, "{got:?} against {want:?}");
            }
        }
        // An unreachable corner (status 2) leaves its square out.
        let status = [0, 2, 0, 0];
        assert!(level_contour(&grid(2, &status), &values, 0.0).is_empty());
    }
}
