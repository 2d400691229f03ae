//! Heatmap colours: the category colours per cell status, the colour ramps
//! and the scale that maps a shown value to a colour.

/// Colour of cells with status 2..=5 (no solution or a limit violated) and
/// any status this plot does not know.
pub const UNREACHABLE_RGB: [u8; 3] = [150, 150, 150];
/// Colour of cells with status 1 (IKS of the mode) and of the det = 0
/// contour.
pub const SINGULAR_RGB: [u8; 3] = [0, 0, 0];
/// Colour of cells with status 6 (direct singularity: JDJM undefined).
pub const DIRECT_SINGULAR_RGB: [u8; 3] = [190, 0, 190];
/// Colour of status-0 cells where the field is `null`.
pub const NO_VALUE_RGB: [u8; 3] = [96, 96, 96];
/// Fill of the maximax/minimax marker (a circle with a white ring).
pub const EXTREME_RGB: [u8; 3] = [255, 40, 40];
/// Colour of the current-pose marker's ring (a hollow square between black
/// borders, so the cell under it stays visible).
pub const POSE_RGB: [u8; 3] = [255, 255, 255];

/// Colour of a cell whose value reaches the threshold (pass/fail view).
pub const PASS_RGB: [u8; 3] = [120, 200, 120];
/// Colour of a cell whose value is below the threshold (pass/fail view).
pub const FAIL_RGB: [u8; 3] = [235, 110, 90];
/// Colour of the threshold contour.
pub const THRESHOLD_RGB: [u8; 3] = [0, 70, 200];

/// The pass/fail colour of a cell, as [`cell_colour`] but for a status-0
/// cell by whether its value (SI) reaches `threshold`.
pub(super) fn pass_fail_colour(status: u8, value: Option<f64>, threshold: f64) -> [u8; 3] {
    match (status, value.filter(|x| x.is_finite())) {
        (0, Some(x)) if x >= threshold => PASS_RGB,
        (0, Some(_)) => FAIL_RGB,
        _ => cell_colour(status, None, None),
    }
}

/// The colour of a cell: by its status, and for a status-0 cell by its
/// value (shown units) on `scale`.
pub(super) fn cell_colour(status: u8, value: Option<f64>, scale: Option<&ColourScale>) -> [u8; 3] {
    match status {
        0 => match (value.filter(|x| x.is_finite()), scale) {
            (Some(x), Some(scale)) => scale.colour(x),
            _ => NO_VALUE_RGB,
        },
        1 => SINGULAR_RGB,
        6 => DIRECT_SINGULAR_RGB,
        _ => UNREACHABLE_RGB,
    }
}

/// Whether a cell status is one of the unreachable ones (2..=5, or a
/// status this plot does not know).
pub(super) fn unreachable(status: u8) -> bool {
    !matches!(status, 0 | 1 | 6)
}

const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// Blue (negative) – white (zero) – red (positive), ColorBrewer RdBu.
const DIVERGING: [[u8; 3]; 5] = [[33, 102, 172], [103, 169, 207], [247, 247, 247], [239, 138, 98], [178, 24, 43]];

/// Piecewise-linear colour ramp at `t` in 0..=1 (clamped; NaN → 0).
fn ramp(stops: &[[u8; 3]], t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (stops.len() - 1) as f64;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f64;
    // Rounded half up by adding ½ (the mix is ≥ 0): `round` is a library
    // call in wasm, three per cell of every map.
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a)) + 0.5) as u8;
    let (a, b) = (stops[i], stops[i + 1]);
    [mix(a[0], b[0]), mix(a[1], b[1]), mix(a[2], b[2])]
}

/// Value (shown units) → colour.
#[derive(Debug, Clone, Copy)]
pub(super) enum ColourScale {
    /// Symmetric about zero: −m..m.
    Diverging { m: f64 },
    /// lo..hi.
    Linear { lo: f64, hi: f64 },
    /// log10 range lo..hi.
    Log { lo: f64, hi: f64 },
    /// One value: every cell one colour (the bar's axis is padded about it).
    Flat { value: f64, diverging: bool },
}

/// A fitted colour scale and what it leaves out.
#[derive(Debug, Clone, Copy)]
pub(super) struct Fit {
    /// The scale.
    pub(super) scale: ColourScale,
    /// Some value lies below the scale's lowest end (robust range).
    pub(super) clipped_low: bool,
    /// Some value lies above its highest end.
    pub(super) clipped_high: bool,
}

/// The common value of `values` (SI) if they are all equal to within a
/// relative 1e-12 or an absolute 1e-300, and there is at least one finite
/// value; non-finite values are ignored.
pub(super) fn constant_value(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in values.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return None;
    }
    let spread = hi - lo;
    (spread <= 1e-300 || spread <= 1e-12 * lo.abs().max(hi.abs())).then_some(lo + spread / 2.0)
}

/// The p-quantile (0 ≤ p ≤ 1) of `values` (not empty, in any order; they
/// are reordered): linear interpolation between the order statistics
/// x₍ᵢ₎ and x₍ᵢ₊₁₎, i = ⌊h⌋ at h = (n − 1) p, found by selection rather
/// than a sort (a map's 40 401 values are fitted at every draw).
pub(super) fn quantile(values: &mut [f64], p: f64) -> f64 {
    let h = (values.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let i = h.floor() as usize;
    let (_, x, above) = values.select_nth_unstable_by(i, f64::total_cmp);
    let x = *x;
    match above.iter().copied().min_by(f64::total_cmp) {
        Some(next) => x + (h - i as f64) * (next - x),
        None => x,
    }
}

/// The least and the greatest of `values` (not empty) by
/// [`f64::total_cmp`] (−0 below +0, as a sort puts them).
fn min_max(values: &[f64]) -> (f64, f64) {
    let min = values.iter().copied().min_by(f64::total_cmp);
    let max = values.iter().copied().max_by(f64::total_cmp);
    (min.unwrap_or(f64::NAN), max.unwrap_or(f64::NAN))
}

/// The lower and upper robust ends: the 2nd and 98th percentiles.
const ROBUST: (f64, f64) = (0.02, 0.98);

/// `lo..hi` if it is a range, else padded about `lo` (by 10 % of it, or 1
/// at zero).
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if hi > lo {
        (lo, hi)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - pad, hi + pad)
    }
}

impl ColourScale {
    /// Fits a scale to the values (shown units); `None` if there is no
    /// finite value. `robust`: the ends are the 2nd and 98th percentiles
    /// (see [`ValueRange::Robust`](super::ValueRange::Robust)).
    pub(super) fn fit(values: impl Iterator<Item = f64>, diverging: bool, log: bool, robust: bool) -> Option<Fit> {
        let mut values: Vec<f64> = values.filter(|x| x.is_finite()).collect();
        if values.is_empty() {
            return None;
        }
        let (min, max) = min_max(&values);
        let ends = |v: &mut [f64]| {
            if robust {
                (quantile(v, ROBUST.0), quantile(v, ROBUST.1))
            } else {
                min_max(v)
            }
        };
        if diverging {
            let mut abs: Vec<f64> = values.iter().map(|x| x.abs()).collect();
            let m = ends(&mut abs).1;
            let m = if m > 0.0 { m } else { 1.0 };
            return Some(Fit { scale: ColourScale::Diverging { m }, clipped_low: min < -m, clipped_high: max > m });
        }
        if log {
            let mut logs: Vec<f64> = values.iter().filter(|x| **x > 0.0).map(|x| x.log10()).collect();
            if !logs.is_empty() {
                let (lmin, lmax) = min_max(&logs);
                let (lo, hi) = ends(&mut logs);
                let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, hi + 0.5) };
                return Some(Fit {
                    scale: ColourScale::Log { lo, hi },
                    clipped_low: lmin < lo,
                    clipped_high: lmax > hi,
                });
            }
        }
        let (lo, hi) = ends(&mut values);
        let (lo, hi) = padded(lo, hi);
        Some(Fit { scale: ColourScale::Linear { lo, hi }, clipped_low: min < lo, clipped_high: max > hi })
    }

    /// The colour-bar axis range (log10 of the value for a log scale).
    pub(super) fn axis(&self) -> (f64, f64) {
        match *self {
            ColourScale::Diverging { m } => (-m, m),
            ColourScale::Linear { lo, hi } | ColourScale::Log { lo, hi } => (lo, hi),
            ColourScale::Flat { value, .. } => padded(value, value),
        }
    }

    /// Colour at a colour-bar axis value.
    pub(super) fn colour_at_axis(&self, y: f64) -> [u8; 3] {
        let (lo, hi) = self.axis();
        let t = (y - lo) / (hi - lo);
        match *self {
            ColourScale::Diverging { .. } => ramp(&DIVERGING, t),
            ColourScale::Flat { value, diverging: true } => ramp(&DIVERGING, 0.5 + 0.25 * value.signum()),
            ColourScale::Flat { .. } => ramp(&VIRIDIS, 0.5),
            _ => ramp(&VIRIDIS, t),
        }
    }

    /// Colour of a shown value.
    pub(super) fn colour(&self, x: f64) -> [u8; 3] {
        match self {
            ColourScale::Log { lo, .. } => {
                let y = if x > 0.0 { x.log10() } else { *lo };
                self.colour_at_axis(y)
            }
            _ => self.colour_at_axis(x),
        }
    }

    pub(super) fn is_log(&self) -> bool {
        matches!(self, ColourScale::Log { .. })
    }

    /// The range in shown values (not log10): (lowest, highest).
    pub(super) fn value_range(&self) -> (f64, f64) {
        match *self {
            ColourScale::Log { lo, hi } => (10_f64.powf(lo), 10_f64.powf(hi)),
            ColourScale::Flat { value, .. } => (value, value),
            _ => self.axis(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_hits_its_stops() {
        assert_eq!(ramp(&VIRIDIS, 0.0), VIRIDIS[0]);
        assert_eq!(ramp(&VIRIDIS, 1.0), VIRIDIS[8]);
        assert_eq!(ramp(&DIVERGING, 0.5), [247, 247, 247]);
        assert_eq!(ramp(&VIRIDIS, f64::NAN), VIRIDIS[0]);
    }

    #[test]
    fn sentinel_colours_are_not_on_the_ramps() {
        for k in 0..=1000 {
            let t = f64::from(k) / 1000.0;
            for c in [ramp(&VIRIDIS, t), ramp(&DIVERGING, t)] {
                for s in [UNREACHABLE_RGB, SINGULAR_RGB, NO_VALUE_RGB, DIRECT_SINGULAR_RGB, PASS_RGB, FAIL_RGB] {
                    assert_ne!(c, s, "t = {t}");
                }
            }
        }
    }

    #[test]
    fn zero_range_scale_is_padded() {
        let s = ColourScale::fit([2.0, 2.0].into_iter(), false, false, false).map(|f| f.scale);
        let Some(ColourScale::Linear { lo, hi }) = s else { panic!("{s:?}") };
        assert!(lo < 2.0 && hi > 2.0);
        assert!(ColourScale::fit(std::iter::empty(), false, false, false).is_none());
    }

    #[test]
    fn quantiles_and_constants_by_hand() {
        // 0, 1, …, 10: h = 10 p, so q(0.02) = 0.2 and q(0.98) = 9.8.
        // In any order: selection finds the order statistics.
        let mut xs: Vec<f64> = (0..=10).map(|k| f64::from((7 * k) % 11)).collect();
        assert!((quantile(&mut xs, 0.02) - 0.2).abs() < 1e-12);
        assert!((quantile(&mut xs, 0.98) - 9.8).abs() < 1e-12);
        assert!((quantile(&mut xs, 0.55) - 5.5).abs() < 1e-12);
        assert_eq!((quantile(&mut xs, 0.0), quantile(&mut xs, 1.0), quantile(&mut [3.0], 0.5)), (0.0, 10.0, 3.0));
        assert_eq!(min_max(&[0.0, 2.0, -0.0, -1.5, 7.0]), (-1.5, 7.0));
        assert!(min_max(&[0.0, -0.0]).0.is_sign_negative());
        let c = constant_value([1e-3, 1e-3 * (1.0 + 1e-13), f64::NAN].into_iter()).unwrap();
        assert!((c / 1e-3 - 1.0).abs() < 1e-12);
        assert_eq!(constant_value([1e-3, 1.001e-3].into_iter()), None);
        assert_eq!(constant_value([0.0, 1e-301].into_iter()), Some(5e-302));
        assert_eq!(constant_value(std::iter::empty()), None);
    }
}
