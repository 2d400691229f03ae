//! A heatmap's colour bar: the ramp, its ticks (nice linear steps, or log
//! decades), the ends a robust range clips (a triangle and a `≤` / `≥`
//! label), and a constant field's single colour with its value.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use super::super::units::{self, Unit};
use super::super::{centred_note, rgb, PlotError, Scale};
use super::colour::{ColourScale, Fit};
use super::{blit, PlotFrame};

/// Font size of the tick labels, CSS pixels.
const TICK_FONT: f64 = 12.0;
/// Font size of the bar's description, CSS pixels.
const DESC_FONT: f64 = 13.0;
/// Left margin of the strip, CSS pixels.
const MARGIN: f64 = 8.0;
/// Width of the strip, CSS pixels.
const STRIP: f64 = 14.0;
/// Gap between the strip and the tick labels, CSS pixels.
const GAP: f64 = 7.0;

/// A tick of the bar: its axis value (log10 of the value on a log scale)
/// and label.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Tick {
    /// Where, on the bar's axis.
    pub(super) axis: f64,
    /// What it says (`0.001`, `2e-5`, `≥ 3.5`).
    pub(super) label: String,
}

/// Nice linear tick values in `lo..=hi`: multiples of a step 1, 2 or 5 ×
/// 10^k, the smallest step giving at most `max` ticks (at least 2).
pub(super) fn linear_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let max = max.max(2);
    let raw = (hi - lo) / max as f64;
    let decade = 10_f64.powf(raw.log10().floor());
    for step in [1.0, 2.0, 5.0, 10.0, 20.0].map(|m| m * decade) {
        let first = (lo / step).ceil() as i64;
        let last = (hi / step).floor() as i64;
        if last - first < max as i64 {
            // Values near zero print as 0, not 1e-17.
            return (first..=last)
                .map(|k| k as f64 * step)
                .map(|x| if x.abs() < step * 1e-9 { 0.0 } else { x })
                .collect();
        }
    }
    vec![lo, hi]
}

/// Log tick positions (log10 values) in `lo..=hi`: over at most two
/// decades 1·, 2· and 5·10^k (the decades alone when those are more than
/// `max`); over more, the decades 10^k, every m-th when more than `max`
/// would; nice linear values (mapped to log10) when fewer than two of
/// those fall inside.
pub(super) fn log_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let max = max.max(2);
    let (k0, k1) = ((lo - 1e-9).ceil() as i64, (hi + 1e-9).floor() as i64);
    let inside = |y: &f64| (lo - 1e-9..=hi + 1e-9).contains(y);
    let decades: Vec<f64> = (k0..=k1).map(|k| k as f64).collect();
    let out: Vec<f64> = if hi - lo <= 2.0 + 1e-9 {
        let ys: Vec<f64> = ((lo.floor() as i64)..=k1.max(k0))
            .flat_map(|k| [1.0_f64, 2.0, 5.0].map(|m| k as f64 + m.log10()))
            .filter(inside)
            .collect();
        if ys.len() > max {
            decades
        } else {
            ys
        }
    } else {
        let every = decades.len().div_ceil(max).max(1) as i64;
        (k0..=k1).filter(|k| k.rem_euclid(every) == 0).map(|k| k as f64).collect()
    };
    if out.len() >= 2 {
        return out;
    }
    let (a, b) = (10_f64.powf(lo), 10_f64.powf(hi));
    linear_ticks(a, b, max).into_iter().filter(|x| *x > 0.0).map(f64::log10).filter(inside).collect()
}

/// The ticks of `fit`'s bar over `height` device pixels: as many as fit
/// without their labels touching, the label of a log tick its value
/// ([`units::log_tick`]: `0.001`, `10⁻⁶`, `2·10⁻⁵`); an end the range clips carries a tick `≤ lo` /
/// `≥ hi`, and no other tick comes closer to it than a label's height.
pub(super) fn bar_ticks(fit: &Fit, height: f64, s: Scale) -> Vec<Tick> {
    let font = f64::from(s.px(TICK_FONT));
    let max = ((height / (2.0 * font)).floor() as usize).clamp(2, 10);
    let (lo, hi) = fit.scale.axis();
    let log = fit.scale.is_log();
    let label = |y: f64| if log { units::log_tick(y) } else { units::tick(y) };
    if let ColourScale::Flat { value, .. } = fit.scale {
        return vec![Tick { axis: value, label: units::tick(value) }];
    }
    let ys = if log { log_ticks(lo, hi, max) } else { linear_ticks(lo, hi, max) };
    let per_pixel = (hi - lo) / height.max(1.0);
    let room = 1.5 * font * per_pixel;
    let mut ticks: Vec<Tick> = ys
        .into_iter()
        .filter(|y| !((fit.clipped_low && *y < lo + room) || (fit.clipped_high && *y > hi - room)))
        .map(|y| Tick { axis: y, label: label(y) })
        .collect();
    if fit.clipped_low {
        ticks.insert(0, Tick { axis: lo, label: format!("≤ {}", label(lo)) });
    }
    if fit.clipped_high {
        ticks.push(Tick { axis: hi, label: format!("≥ {}", label(hi)) });
    }
    ticks
}

/// Width in device pixels the bar needs for `ticks` and its description.
pub(super) fn bar_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ticks: &[Tick],
    s: Scale,
) -> Result<u32, PlotError> {
    let font = s.font(TICK_FONT);
    let mut widest = 0;
    for t in ticks {
        widest = widest.max(area.estimate_text_size(&t.label, &font)?.0);
    }
    let fixed = s.px(MARGIN + STRIP + GAP + 8.0 + DESC_FONT + 6.0);
    Ok((widest + fixed).clamp(s.px(56.0), s.px(160.0)))
}

/// Draws the colour bar of `fit` in `bar_area` beside the plot area of
/// `frame`: the strip spans the plot area's rows; `description` runs along
/// its right edge. `None`: "no data".
pub(super) fn draw_colour_bar<DB: DrawingBackend>(
    bar_area: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    fit: Option<&Fit>,
    ticks: &[Tick],
    description: &str,
    s: Scale,
) -> Result<(), PlotError> {
    let Some(fit) = fit else {
        return centred_note(bar_area, "no data", s);
    };
    let (_, by) = bar_area.get_pixel_range();
    let (w, _) = bar_area.dim_in_pixel();
    let (top, bottom) = (frame.top - by.start, frame.bottom - by.start);
    let (x0, x1) = (s.ipx(MARGIN), s.ipx(MARGIN + STRIP));
    let h = (bottom - top + 1).max(1) as usize;
    let (lo, hi) = fit.scale.axis();
    let at = |j: usize| hi + (j as f64 / (h.max(2) - 1) as f64) * (lo - hi);
    let strip = bar_area.clone().shrink((x0, top), ((x1 - x0) as u32, h as u32));
    blit(&strip, ((x1 - x0) as usize, h), |_, j| Some(fit.scale.colour_at_axis(at(j))))?;
    bar_area.draw(&Rectangle::new([(x0, top), (x1, bottom)], BLACK.stroke_width(1)))?;

    // Clipped ends: a triangle beyond the end, in the end's colour.
    let tri = s.ipx(8.0);
    let mid = (x0 + x1) / 2;
    for (clipped, y, dir, axis) in [(fit.clipped_high, top, -1, hi), (fit.clipped_low, bottom, 1, lo)] {
        if clipped {
            let pts = vec![(x0, y), (x1, y), (mid, y + dir * tri)];
            bar_area.draw(&Polygon::new(pts.clone(), rgb(fit.scale.colour_at_axis(axis)).filled()))?;
            bar_area.draw(&PathElement::new([pts.clone(), vec![pts[0]]].concat(), BLACK.stroke_width(1)))?;
        }
    }

    let span = if hi > lo { hi - lo } else { 1.0 };
    let font = s.font(TICK_FONT).pos(Pos::new(HPos::Left, VPos::Center));
    for t in ticks {
        let y = match fit.scale {
            ColourScale::Flat { .. } => (top + bottom) / 2,
            _ => top + ((hi - t.axis) / span * f64::from(bottom - top)).round() as i32,
        };
        bar_area.draw(&PathElement::new(vec![(x1, y), (x1 + s.ipx(4.0), y)], BLACK.stroke_width(1)))?;
        bar_area.draw(&Text::new(t.label.clone(), (x1 + s.ipx(GAP), y), font.clone()))?;
    }
    let desc = s.font(DESC_FONT).transform(FontTransform::Rotate270).pos(Pos::new(HPos::Center, VPos::Center));
    let x = w as i32 - s.ipx(4.0 + DESC_FONT / 2.0);
    bar_area.draw(&Text::new(description.to_owned(), (x, (top + bottom) / 2), desc))?;
    Ok(())
}

/// The bar's description: `log scale: max |δx| [mm]`, or for a constant
/// field `constant: 1 mm`.
pub(super) fn description(fit: Option<&Fit>, quantity: &str, unit: &Unit) -> String {
    match fit.map(|f| f.scale) {
        Some(ColourScale::Flat { value, .. }) => format!("constant: {}{}", units::tick(value), unit.suffix()),
        Some(scale) if scale.is_log() => format!("log scale: {quantity}{}", unit.bracket()),
        _ => format!("{quantity}{}", unit.bracket()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_are_nice() {
        assert_eq!(linear_ticks(0.0, 10.0, 6), [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(linear_ticks(-0.3, 0.3, 4), [-0.2, 0.0, 0.2]);
        assert_eq!(linear_ticks(1.0, 1.0, 4), [1.0]);
    }

    #[test]
    fn log_ticks_are_decades() {
        let round = |v: Vec<f64>| v.into_iter().map(|y| (10_f64.powf(y) * 1e6).round() / 1e6).collect::<Vec<_>>();
        // 1e-6 … 1: seven decades, every one fits in 8.
        assert_eq!(round(log_ticks(-6.0, 0.0, 8)).len(), 7);
        // Fourteen decades in at most 5: every third.
        let ys = log_ticks(-12.2, 2.5, 5);
        assert!(ys.len() <= 5 && ys.iter().all(|y| y.fract() == 0.0 && (*y as i64).rem_euclid(3) == 0), "{ys:?}");
        // 0.001 … 0.1: few decades, so 2· and 5· as well.
        assert_eq!(round(log_ticks(-3.0, -1.0, 10)), [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1]);
        // Inside one decade: nice linear values.
        assert_eq!(round(log_ticks(2f64.log10(), 4f64.log10(), 5)), [2.0, 2.5, 3.0, 3.5, 4.0]);
    }
}
