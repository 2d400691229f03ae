//! Display units of the drawn plots: SI values (m, rad) → what a plot
//! shows (mm, °, µm, ″, …) and how it labels them.
//!
//! Every plot converts through a [`Unit`], built from the factors of
//! [`api::units`](crate::api::units), the one home of unit facts (no factor
//! is written here). A plot's `units` option ([`DisplayUnits`]) chooses a
//! unit per kind; a kind it leaves out keeps the plot's defaults
//! (coordinates in mm and °, small errors in µm and ″). Which variables are
//! lengths and which angles, and their symbols, come from the core's
//! [`PoseVar`]. Every value a caller passes in or gets back (e.g.
//! [`PlotFrame`](super::PlotFrame), which carries the factors it used)
//! stays SI; the page's own conversions are `www/units.js`.

use serde::de::Visitor;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

pub(crate) use crate::api::units::power;
use crate::api::units::{DisplayUnit, Quantity};
use crate::model::PoseVar;

/// What a pose or input variable measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `x`, `y`, `z`: metres, shown in mm by default.
    Length,
    /// `alpha`, `beta`, `gamma`: radians, shown in degrees by default.
    Angle,
    /// Anything else: shown as is.
    Other,
}

impl Kind {
    /// The api's kind of quantity, `None` for [`Kind::Other`].
    fn quantity(self) -> Option<Quantity> {
        match self {
            Kind::Length => Some(Quantity::Length),
            Kind::Angle => Some(Quantity::Angle),
            Kind::Other => None,
        }
    }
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

/// The `units` option of a plot: the display unit of lengths and of
/// angles, by the names of `describe`'s `units.*.choices` (`"mm"`, `"µm"`;
/// `"°"`, `"′"`, `"″"`, `"mrad"`). In JSON `{"length": "µm", "angle":
/// "″"}`, both optional. A kind given is used for every quantity of that
/// kind the plot shows (axes, values, colour bar, markers, legend, the
/// hover read-out; a volume in its cube); a kind left out keeps the plot's
/// defaults: coordinates in the kind's default unit (mm, °), small errors
/// and tolerances (inverse errors, s*, budgets, specs) in its small-error
/// unit (µm, ″). An unknown name is an error naming the field.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct DisplayUnits {
    /// The unit of lengths, or the plot's defaults.
    #[serde(default, deserialize_with = "length_unit", serialize_with = "unit_name")]
    pub length: Option<DisplayUnit>,
    /// The unit of angles, or the plot's defaults.
    #[serde(default, deserialize_with = "angle_unit", serialize_with = "unit_name")]
    pub angle: Option<DisplayUnit>,
}

/// Reads a unit name of kind `q` (or `null`) inside the string's own
/// visit, so that a parse error points at the name (`units.angle`).
struct Named(Quantity);

impl<'de> Visitor<'de> for Named {
    type Value = Option<DisplayUnit>;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{} unit name, one of {}", self.0.name(), self.0.choice_names())
    }

    fn visit_none<E: serde::de::Error>(self) -> Result<Self::Value, E> {
        Ok(None)
    }

    fn visit_unit<E: serde::de::Error>(self) -> Result<Self::Value, E> {
        Ok(None)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_str(self)
    }

    fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<Self::Value, E> {
        let q = self.0;
        q.unit(name).map(Some).ok_or_else(|| {
            E::custom(format!("unknown {} unit {name:?}: expected one of {}", q.name(), q.choice_names()))
        })
    }
}

fn chosen<'de, D: Deserializer<'de>>(d: D, q: Quantity) -> Result<Option<DisplayUnit>, D::Error> {
    d.deserialize_option(Named(q))
}

fn length_unit<'de, D: Deserializer<'de>>(d: D) -> Result<Option<DisplayUnit>, D::Error> {
    chosen(d, Quantity::Length)
}

fn angle_unit<'de, D: Deserializer<'de>>(d: D) -> Result<Option<DisplayUnit>, D::Error> {
    chosen(d, Quantity::Angle)
}

fn unit_name<S: Serializer>(u: &Option<DisplayUnit>, s: S) -> Result<S::Ok, S::Error> {
    u.map(|u| u.name).serialize(s)
}

impl DisplayUnits {
    /// Lengths in `length`, angles in `angle` (names as
    /// [`Quantity::unit`] takes them); `None` for an unknown name.
    pub fn named(length: &str, angle: &str) -> Option<Self> {
        Some(DisplayUnits { length: Some(Quantity::Length.unit(length)?), angle: Some(Quantity::Angle.unit(angle)?) })
    }

    fn chosen(&self, kind: Kind) -> Option<DisplayUnit> {
        match kind {
            Kind::Length => self.length,
            Kind::Angle => self.angle,
            Kind::Other => None,
        }
    }

    /// The unit of a coordinate of this kind: the chosen one, else mm, °
    /// (plain for [`Kind::Other`]).
    pub(crate) fn of(&self, kind: Kind) -> Unit {
        match (self.chosen(kind), kind.quantity()) {
            (Some(u), _) => Unit::from(u),
            (None, Some(q)) => Unit::from(q.default_unit()),
            (None, None) => Unit::raw(""),
        }
    }

    /// The unit of a small error (a tolerance) of this kind: the chosen
    /// one, else µm, ″ (plain for [`Kind::Other`]), as the api's describe
    /// states for specs.
    pub(crate) fn fine(&self, kind: Kind) -> Unit {
        match (self.chosen(kind), kind.quantity()) {
            (Some(u), _) => Unit::from(u),
            (None, Some(q)) => Unit::from(q.small_unit()),
            (None, None) => Unit::raw(""),
        }
    }

    /// The unit of a product of one variable of each of `kinds`, each in
    /// [`DisplayUnits::of`]: lengths first, then angles, other kinds plain
    /// (`mm·°²` for z, α, β).
    pub(crate) fn product_of(&self, kinds: &[Kind]) -> Unit {
        let count = |kind: Kind| kinds.iter().filter(|k| **k == kind).count();
        let parts = [Kind::Length, Kind::Angle].map(|kind| self.of(kind).pow(count(kind)));
        let labels: Vec<&str> = parts.iter().map(|u| u.label.as_str()).filter(|l| !l.is_empty()).collect();
        Unit { factor: parts.iter().map(|u| u.factor).product(), label: labels.join("·") }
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

impl From<DisplayUnit> for Unit {
    fn from(u: DisplayUnit) -> Self {
        Unit { factor: u.factor, label: u.name.to_owned() }
    }
}

impl Unit {
    /// No conversion, with a label.
    pub(crate) fn raw(label: &str) -> Self {
        Unit { factor: 1.0, label: label.to_owned() }
    }

    /// The default unit of a variable of this kind: mm, ° or plain.
    pub(crate) fn of(kind: Kind) -> Self {
        DisplayUnits::default().of(kind)
    }

    /// This unit to the power `n` (`mm³` from `mm`; plain for `n` = 0).
    pub(crate) fn pow(&self, n: usize) -> Self {
        let label = if n == 0 || self.label.is_empty() { String::new() } else { format!("{}{}", self.label, power(n)) };
        Unit { factor: self.factor.powi(n as i32), label }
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

    /// `" label"`, or nothing for a plain number (after a value).
    pub(crate) fn suffix(&self) -> String {
        if self.label.is_empty() {
            String::new()
        } else {
            format!(" {}", self.label)
        }
    }
}

/// The unit after a value in a read-out (` mm`): none for an empty label
/// or a plain number's `1`, which labels a colour bar (`s [1]`) but not a
/// value (`s = 9.555`).
pub(crate) fn value_suffix(label: &str) -> String {
    if label.is_empty() || label == "1" {
        String::new()
    } else {
        format!(" {label}")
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

/// An axis tick label ([`tick`]) on an axis spanning `span`: a value
/// within 1e-9 `span` of 0 (floating-point residue of the tick steps,
/// `-1.39e-17`) is 0.
pub(crate) fn axis_tick(v: f64, span: f64) -> String {
    tick(if v.abs() <= 1e-9 * span.abs() { 0.0 } else { v })
}

/// A log-scale tick label of 10^`y`: a plain number where [`tick`] writes
/// one (0.001 ≤ value < 1e5), else a power of ten with a superscript
/// exponent: `10⁻⁶`, `2·10⁻⁶` (for 2·10^k and 5·10^k), other mantissas as
/// [`tick`] does.
pub(crate) fn log_tick(y: f64) -> String {
    let v = 10_f64.powf(y);
    if (1e-3..1e5).contains(&v) {
        return tick(v);
    }
    let k = y.floor();
    let m = 10_f64.powf(y - k);
    let (m, k) = if (m - 10.0).abs() < 1e-6 { (1.0, k + 1.0) } else { (m, k) };
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let k = k as i64;
    let mut exp: String = k.unsigned_abs().to_string().chars().map(|c| DIGITS[c as usize - '0' as usize]).collect();
    if k < 0 {
        exp.insert(0, '⁻');
    }
    match [1.0, 2.0, 5.0].iter().find(|n| (m - **n).abs() < 1e-6) {
        Some(1.0) => format!("10{exp}"),
        Some(n) => format!("{n}·10{exp}"),
        None => tick(v),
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
    use std::f64::consts::PI;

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
        assert_eq!(Unit::of(kind_of("alpha")).label, "°");
        assert_eq!(Unit::of(Kind::Length).per_time(2).label, "mm/s²");
        assert_eq!(mode_name(&["z".into(), "alpha".into(), "beta".into()]), "Zαβ");
        assert_eq!(mode_name(&["x".into(), "y".into(), "z".into()]), "XYZ");
        assert_eq!((symbol("x"), symbol("gamma"), symbol("q1")), ("x", "γ", "q1"));
        assert_eq!(kind_of("q1"), Kind::Other);
        // 1° = 3600 arcsec; 1 m = 1e6 µm.
        let d = DisplayUnits::default();
        assert!((d.fine(Kind::Angle).show(PI / 180.0) - 3600.0).abs() < 1e-9);
        assert_eq!(d.fine(Kind::Length).show(1e-5), 10.0);
        // A choice replaces both defaults of its kind: 1° = 60′.
        let c = DisplayUnits::named("µm", "′").unwrap();
        assert_eq!((c.of(Kind::Length).label.as_str(), c.fine(Kind::Length).label.as_str()), ("µm", "µm"));
        assert!((c.of(Kind::Angle).show(PI / 180.0) - 60.0).abs() < 1e-12);
        assert_eq!(DisplayUnits::named("um", "°"), None);
    }

    #[test]
    fn the_option_parses_names_and_refuses_others() {
        let u: DisplayUnits = serde_json::from_str(r#"{"length": "µm", "angle": "mrad"}"#).unwrap();
        assert_eq!((u.length.unwrap().factor, u.angle.unwrap().factor), (1e6, 1e3));
        assert_eq!(serde_json::to_string(&u).unwrap(), r#"{"length":"µm","angle":"mrad"}"#);
        assert_eq!(serde_json::from_str::<DisplayUnits>("{}").unwrap(), DisplayUnits::default());
        let e = serde_json::from_str::<DisplayUnits>(r#"{"angle": "deg"}"#).unwrap_err().to_string();
        assert!(e.contains("unknown angle unit \"deg\"") && e.contains("°, ′, ″, mrad"), "{e}");
        assert!(serde_json::from_str::<DisplayUnits>(r#"{"time": "s"}"#).is_err());
    }

    #[test]
    fn log_and_axis_ticks_by_hand() {
        assert_eq!(
            (log_tick(-6.0), log_tick(5.0), log_tick(-3.0), log_tick(2.0)),
            ("10⁻⁶".into(), "10⁵".into(), "0.001".into(), "100".into())
        );
        assert_eq!((log_tick(2f64.log10() - 6.0), log_tick(5f64.log10() - 12.0)), ("2·10⁻⁶".into(), "5·10⁻¹²".into()));
        assert_eq!(log_tick(3f64.log10() - 6.0), "3e-6");
        assert_eq!(log_tick(-10.0 - 1e-12), "10⁻¹⁰");
        assert_eq!((axis_tick(-1.39e-17, 0.2), axis_tick(0.05, 0.2)), ("0".into(), "0.05".into()));
    }

    #[test]
    fn powers_and_products() {
        // Hand-derived: 1 m³ = 1e18 µm³; a (z, α, β) box of 1 m·rad² is
        // 1e3 · (180/π)² mm·°².
        let um3 = DisplayUnits::default().fine(Kind::Length).pow(3);
        assert_eq!(um3.label, "µm³");
        assert!((um3.factor / 1e18 - 1.0).abs() < 1e-15);
        let d = DisplayUnits::default();
        let zab = d.product_of(&[Kind::Length, Kind::Angle, Kind::Angle]);
        assert_eq!(zab.label, "mm·°²");
        assert!((zab.factor / (1e3 * (180.0 / PI) * (180.0 / PI)) - 1.0).abs() < 1e-15);
        let xyz = d.product_of(&[Kind::Length; 3]);
        assert_eq!((xyz.label.as_str(), xyz.factor), ("mm³", 1e9));
        assert_eq!(d.product_of(&[Kind::Other]), Unit::raw(""));
        assert_eq!(Unit::of(Kind::Angle).pow(0), Unit::raw(""));
    }
}
