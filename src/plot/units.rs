//! Display units of the drawn plots: SI values (m, rad) → what a plot
//! shows (mm, deg, µm) and how it labels them.
//!
//! The single home of display units in Rust: the unit facts (1 m = 1e3 mm
//! = 1e6 µm, 1 rad = 180/π deg = 648000/π arcsec) are written here once,
//! in [`Unit::mm`], [`Unit::um`], [`Unit::deg`] and [`Unit::arcsec`], and
//! every plot converts through a
//! [`Unit`]. Which variables are lengths and which angles, and their
//! symbols, come from the core's [`PoseVar`]. Every value a caller passes
//! in or gets back (e.g. [`PlotFrame`](super::PlotFrame), which carries the
//! factors it used) stays SI; the page's own conversions are `www/units.js`.

use std::f64::consts::PI;

use crate::model::PoseVar;

/// What a pose or input variable measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `x`, `y`, `z`: metres, shown in mm.
    Length,
    /// `alpha`, `beta`, `gamma`: radians, shown in degrees.
    Angle,
    /// Anything else: shown as is.
    Other,
}

/// The kind of the variable called `name` (a [`PoseVar`] name; anything
/// else is [`Kind::Other`]).
pub(crate) fn kind_of(name: &str) -> Kind {
    match PoseVar::from_name(name) {
        Some(v) if v.is_angle() => Kind::Angle,
        Some(_) => Kind::Length,
        None => Kind::Other,
    }
}

/// A display unit: shown value = SI value × `factor`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Unit {
    /// SI → display factor.
    pub(crate) factor: f64,
    /// Label, e.g. `mm` (empty for a plain number).
    pub(crate) label: String,
}

impl Unit {
    fn new(factor: f64, label: &str) -> Self {
        Unit { factor, label: label.to_owned() }
    }

    /// Millimetres (from m).
    pub(crate) fn mm() -> Self {
        Unit::new(1e3, "mm")
    }

    /// Micrometres (from m).
    pub(crate) fn um() -> Self {
        Unit::new(1e6, "µm")
    }

    /// Degrees (from rad).
    pub(crate) fn deg() -> Self {
        Unit::new(180.0 / PI, "deg")
    }

    /// Arc-seconds (from rad).
    pub(crate) fn arcsec() -> Self {
        Unit::new(648_000.0 / PI, "″")
    }

    /// No conversion, with a label.
    pub(crate) fn raw(label: &str) -> Self {
        Unit::new(1.0, label)
    }

    /// The unit of a variable of this kind: mm, deg or plain.
    pub(crate) fn of(kind: Kind) -> Self {
        match kind {
            Kind::Length => Unit::mm(),
            Kind::Angle => Unit::deg(),
            Kind::Other => Unit::raw(""),
        }
    }

    /// The unit of a small error (a tolerance) of this kind: µm, ″
    /// (arc-seconds) or plain, as the api's describe states for specs.
    pub(crate) fn fine(kind: Kind) -> Self {
        match kind {
            Kind::Length => Unit::um(),
            Kind::Angle => Unit::arcsec(),
            Kind::Other => Unit::raw(""),
        }
    }

    /// This unit to the power `n` (`mm³` from `mm`; plain for `n` = 0).
    pub(crate) fn pow(&self, n: usize) -> Self {
        let label = if n == 0 || self.label.is_empty() { String::new() } else { format!("{}{}", self.label, power(n)) };
        Unit { factor: self.factor.powi(n as i32), label }
    }

    /// The unit of a product of one variable of each of `kinds`: lengths
    /// first, then angles, other kinds plain (`mm·deg²` for z, α, β).
    pub(crate) fn product_of(kinds: &[Kind]) -> Self {
        let count = |kind: Kind| kinds.iter().filter(|k| **k == kind).count();
        let parts = [Kind::Length, Kind::Angle].map(|kind| Unit::of(kind).pow(count(kind)));
        let labels: Vec<&str> = parts.iter().map(|u| u.label.as_str()).filter(|l| !l.is_empty()).collect();
        Unit { factor: parts.iter().map(|u| u.factor).product(), label: labels.join("·") }
    }

    /// The same unit per second / per second squared (`order` 1 or 2).
    pub(crate) fn per_time(mut self, order: u32) -> Self {
        let suffix = match order {
            0 => "",
            1 => "/s",
            _ => "/s²",
        };
        if self.label.is_empty() {
            self.label = format!("1{suffix}");
        } else {
            self.label.push_str(suffix);
        }
        self
    }

    /// Converts an SI value.
    pub(crate) fn show(&self, si: f64) -> f64 {
        si * self.factor
    }

    /// `" [label]"`, or nothing for a plain number.
    pub(crate) fn bracket(&self) -> String {
        if self.label.is_empty() {
            String::new()
        } else {
            format!(" [{}]", self.label)
        }
    }
}

/// The symbol of a variable in a plot's labels: `x`, `y`, `z` (lower case,
/// as in `δx`), `α`, `β`, `γ`; any other name as it is.
pub(crate) fn symbol(name: &str) -> &str {
    match PoseVar::from_name(name) {
        Some(v) if v.is_angle() => v.symbol(),
        _ => name,
    }
}

/// The paper's short mode name, its variables' [`PoseVar::symbol`]s
/// (`["z", "alpha", "beta"]` → `Zαβ`).
pub(crate) fn mode_name(mode: &[String]) -> String {
    mode.iter().map(|v| PoseVar::from_name(v).map_or(v.as_str(), |p| p.symbol())).collect()
}

/// Superscript for small powers (`²`, `³`); empty for 1.
pub(crate) fn power(n: usize) -> String {
    match n {
        0 | 1 => String::new(),
        2 => "²".to_owned(),
        3 => "³".to_owned(),
        n => format!("^{n}"),
    }
}

/// A compact tick label: at most four significant digits, scientific
/// notation outside 1e-3 ≤ |v| < 1e5, and no `-0`.
pub(crate) fn tick(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".to_owned();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.2e}");
        // 1.50e-5 → 1.5e-5
        return match s.split_once('e') {
            Some((m, e)) => {
                let m = m.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{e}")
            }
            None => s,
        };
    }
    let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_owned() } else { s };
    if s == "-0" {
        "0".to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_compact() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(250.0), "250");
        assert_eq!(tick(-12.5), "-12.5");
        assert_eq!(tick(0.12345), "0.1235");
        assert_eq!(tick(1.5e-5), "1.5e-5");
        assert_eq!(tick(2.0e6), "2e6");
        assert_eq!(tick(-0.00001), "-1e-5");
    }

    #[test]
    fn units_convert() {
        assert_eq!(Unit::of(kind_of("z")).show(0.25), 250.0);
        assert!((Unit::of(kind_of("alpha")).show(PI) - 180.0).abs() < 1e-12);
        assert_eq!(Unit::mm().per_time(2).label, "mm/s²");
        assert_eq!(mode_name(&["z".into(), "alpha".into(), "beta".into()]), "Zαβ");
        assert_eq!(mode_name(&["x".into(), "y".into(), "z".into()]), "XYZ");
        assert_eq!((symbol("x"), symbol("gamma"), symbol("q1")), ("x", "γ", "q1"));
        assert_eq!(kind_of("q1"), Kind::Other);
        // 1° = 3600 arcsec; 1 m = 1e6 µm.
        assert!((Unit::fine(Kind::Angle).show(PI / 180.0) - 3600.0).abs() < 1e-9);
        assert_eq!(Unit::fine(Kind::Length).show(1e-5), 10.0);
    }

    #[test]
    fn powers_and_products() {
        // Hand-derived: 1 m³ = 1e18 µm³; a (z, α, β) box of 1 m·rad² is
        // 1e3 · (180/π)² mm·deg².
        let um3 = Unit::um().pow(3);
        assert_eq!(um3.label, "µm³");
        assert!((um3.factor / 1e18 - 1.0).abs() < 1e-15);
        let zab = Unit::product_of(&[Kind::Length, Kind::Angle, Kind::Angle]);
        assert_eq!(zab.label, "mm·deg²");
        assert!((zab.factor / (1e3 * (180.0 / PI) * (180.0 / PI)) - 1.0).abs() < 1e-15);
        let xyz = Unit::product_of(&[Kind::Length; 3]);
        assert_eq!((xyz.label.as_str(), xyz.factor), ("mm³", 1e9));
        assert_eq!(Unit::product_of(&[Kind::Other]), Unit::raw(""));
        assert_eq!(Unit::deg().pow(0), Unit::raw(""));
    }
}
