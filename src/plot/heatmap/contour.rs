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
            let e: Vec<Option<(f64, f64)>> = (0..4).map(crossing).collect();
            let found: Vec<(f64, f64)> = e.iter().flatten().copied().collect();
            match found.len() {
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
