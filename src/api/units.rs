//! Display units: the one home of every SI → shown factor psp3 knows.
//!
//! JSON and the core are SI (m, rad, N, N·m). What is shown is a choice
//! per kind of quantity ([`Quantity`]): lengths in mm or µm, angles in
//! degrees (°), arc-minutes (′), arc-seconds (″) or milliradians (mrad).
//! Each kind has a default for coordinates ([`Quantity::default_unit`]:
//! mm, °) and one for small errors and tolerances
//! ([`Quantity::small_unit`]: µm, ″). `describe` reports these tables
//! (`units.*.choices`), the plots read their factors from here
//! (`src/plot/units.rs`), and the page (`www/units.js`) from `describe`;
//! no factor is written anywhere else.
//!
//! The unit of the determinant of the mode matrix is a rule of its own,
//! [`mode_det_unit`].

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::model::{Mode, PoseVar};

/// A display unit: shown value = SI value × `factor`, written `name`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    /// How it is written (`mm`, `µm`, `°`, `′`, `″`, `mrad`, `N`, `N·m`);
    /// also its name in a plot's `units` option.
    pub name: &'static str,
    /// SI → shown.
    pub factor: f64,
}

/// Millimetres: 1 m = 1e3 mm.
pub const MILLIMETRE: DisplayUnit = DisplayUnit { name: "mm", factor: 1e3 };
/// Micrometres: 1 m = 1e6 µm.
pub const MICROMETRE: DisplayUnit = DisplayUnit { name: "µm", factor: 1e6 };
/// Degrees: 1 rad = 180/π °.
pub const DEGREE: DisplayUnit = DisplayUnit { name: "°", factor: 180.0 / PI };
/// Arc-minutes: 1 rad = 10 800/π ′ (60 per degree).
pub const ARC_MINUTE: DisplayUnit = DisplayUnit { name: "′", factor: 10_800.0 / PI };
/// Arc-seconds: 1 rad = 648 000/π ″ (3600 per degree).
pub const ARC_SECOND: DisplayUnit = DisplayUnit { name: "″", factor: 648_000.0 / PI };
/// Milliradians: 1 rad = 1e3 mrad.
pub const MILLIRADIAN: DisplayUnit = DisplayUnit { name: "mrad", factor: 1e3 };
/// Newtons, as SI.
pub const NEWTON: DisplayUnit = DisplayUnit { name: "N", factor: 1.0 };
/// Newton-metres, as SI.
pub const NEWTON_METRE: DisplayUnit = DisplayUnit { name: "N·m", factor: 1.0 };

const LENGTHS: [DisplayUnit; 2] = [MILLIMETRE, MICROMETRE];
const ANGLES: [DisplayUnit; 4] = [DEGREE, ARC_MINUTE, ARC_SECOND, MILLIRADIAN];
const FORCES: [DisplayUnit; 1] = [NEWTON];
const MOMENTS: [DisplayUnit; 1] = [NEWTON_METRE];

/// A kind of quantity, as `describe`'s `units` keys name them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// x, y, z, q, b and their errors: m.
    Length,
    /// α, β, γ and their errors: rad.
    Angle,
    /// Wrench forces and actuator forces: N.
    Force,
    /// Wrench moments: N·m.
    Moment,
}

impl Quantity {
    /// Every kind, in `describe`'s order.
    pub const ALL: [Quantity; 4] = [Quantity::Length, Quantity::Angle, Quantity::Force, Quantity::Moment];

    /// `length`, `angle`, `force`, `moment`.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Length => "length",
            Quantity::Angle => "angle",
            Quantity::Force => "force",
            Quantity::Moment => "moment",
        }
    }

    /// The SI unit JSON carries: `m`, `rad`, `N`, `N·m`.
    pub fn si(self) -> &'static str {
        match self {
            Quantity::Length => "m",
            Quantity::Angle => "rad",
            Quantity::Force => "N",
            Quantity::Moment => "N·m",
        }
    }

    /// The units a value of this kind may be shown in; the first is
    /// [`Quantity::default_unit`].
    pub fn choices(self) -> &'static [DisplayUnit] {
        match self {
            Quantity::Length => &LENGTHS,
            Quantity::Angle => &ANGLES,
            Quantity::Force => &FORCES,
            Quantity::Moment => &MOMENTS,
        }
    }

    /// The unit of coordinates of this kind: mm, °, N, N·m.
    pub fn default_unit(self) -> DisplayUnit {
        self.choices()[0]
    }

    /// The unit of small errors and tolerances of this kind (a pose spec,
    /// inverse errors, an error budget): µm, ″, N, N·m.
    pub fn small_unit(self) -> DisplayUnit {
        match self {
            Quantity::Length => MICROMETRE,
            Quantity::Angle => ARC_SECOND,
            other => other.default_unit(),
        }
    }

    /// The choice called `name` (exactly as [`DisplayUnit::name`] writes
    /// it), if this kind has one.
    pub fn unit(self, name: &str) -> Option<DisplayUnit> {
        self.choices().iter().copied().find(|u| u.name == name)
    }

    /// The names of the choices, for messages: `mm, µm`.
    pub fn choice_names(self) -> String {
        self.choices().iter().map(|u| u.name).collect::<Vec<_>>().join(", ")
    }

    /// The kind of a pose variable.
    pub fn of(var: PoseVar) -> Quantity {
        Quantity::angle_or_length(var.is_angle())
    }

    /// An angle if `angle`, else a length: the kind of a value the core
    /// flags as an angle (a limit, a design parameter, a range).
    pub fn angle_or_length(angle: bool) -> Quantity {
        if angle {
            Quantity::Angle
        } else {
            Quantity::Length
        }
    }
}

/// What `describe` says of one kind of quantity: shown value = SI value ×
/// `factor`, in `shown` (the default), or in one of `choices`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct UnitInfo {
    /// The SI unit, as JSON carries it (`m`).
    pub si: String,
    /// The unit shown by default (`mm`).
    pub shown: String,
    /// SI → shown.
    pub factor: f64,
    /// Every unit this kind may be shown in, the default first for
    /// `units` (`mm`, `µm`; `°`, `′`, `″`, `mrad`); a plot's `units`
    /// option takes these `shown` names.
    pub choices: Vec<UnitChoice>,
}

/// A display unit a kind may be shown in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct UnitChoice {
    /// How it is written and named (`µm`, `″`).
    pub shown: String,
    /// SI → shown.
    pub factor: f64,
}

/// `describe`'s facts of kind `q`, shown by default in `shown`.
pub(crate) fn unit(q: Quantity, shown: DisplayUnit) -> UnitInfo {
    let choice = |u: &DisplayUnit| UnitChoice { shown: u.name.to_owned(), factor: u.factor };
    UnitInfo {
        si: q.si().to_owned(),
        shown: shown.name.to_owned(),
        factor: shown.factor,
        choices: q.choices().iter().map(choice).collect(),
    }
}

/// Superscript of a small power (`²`, `³`); empty for 0 and 1.
pub fn power(n: usize) -> String {
    match n {
        0 | 1 => String::new(),
        2 => "²".to_owned(),
        3 => "³".to_owned(),
        n => format!("^{n}"),
    }
}

/// The SI unit of a product of `mode`'s three inputs (an error volume):
/// lengths first, then angles, each with its power (`m·rad²` for Zαβ, `m³`
/// for XYZ).
pub fn input_product_unit(mode: Mode) -> String {
    let angles = mode.vars().iter().filter(|v| v.is_angle()).count();
    let part = |si: &str, n: usize| (n > 0).then(|| format!("{si}{}", power(n)));
    [part(Quantity::Length.si(), 3 - angles), part(Quantity::Angle.si(), angles)]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join("·")
}

/// The SI unit of det of `mode`'s mode matrix, ∂(inputs)/∂q: the product
/// of the mode's inputs' SI units over m³ (one m per actuator column).
/// Lengths cancel, so it is `rad^n/m^n` for a mode with n angle inputs
/// (`rad²/m²` for Zαβ, `rad/m` for XYα) and `1` (a plain number) for XYZ.
/// The twist form of the matrix (ω rows in rad/s over q̇ in m/s) has the
/// same unit.
pub fn mode_det_unit(mode: Mode) -> String {
    let angles = mode.vars().iter().filter(|v| v.is_angle()).count();
    if angles == 0 {
        return "1".to_owned();
    }
    let p = power(angles);
    format!("rad{p}/m{p}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_by_hand() {
        // 1 m = 1000 mm = 1e6 µm; 1 rad = 57.29578° = 3437.747′ =
        // 206264.8″ = 1000 mrad.
        let length = |n: &str| Quantity::Length.unit(n).unwrap().factor;
        let angle = |n: &str| Quantity::Angle.unit(n).unwrap().factor;
        assert_eq!((length("mm"), length("µm")), (1000.0, 1_000_000.0));
        assert!((angle("°") - 57.295_779_513_08).abs() < 1e-10);
        assert!((angle("′") - 3_437.746_770_785).abs() < 1e-8);
        assert!((angle("″") - 206_264.806_247_1).abs() < 1e-6);
        assert_eq!(angle("mrad"), 1000.0);
        assert_eq!(Quantity::Angle.unit("deg"), None, "degrees are written °");
        assert_eq!(Quantity::Length.unit("um"), None);
        assert_eq!((Quantity::Length.default_unit().name, Quantity::Angle.default_unit().name), ("mm", "°"));
        assert_eq!((Quantity::Length.small_unit().name, Quantity::Angle.small_unit().name), ("µm", "″"));
        assert_eq!(Quantity::Angle.choice_names(), "°, ′, ″, mrad");
    }

    #[test]
    fn input_product_units_by_mode() {
        let mode = |v: [PoseVar; 3]| Mode::new(v).unwrap();
        assert_eq!(input_product_unit(Mode::ZAB), "m·rad²");
        assert_eq!(input_product_unit(Mode::XYZ), "m³");
        assert_eq!(input_product_unit(mode([PoseVar::X, PoseVar::Z, PoseVar::Alpha])), "m²·rad");
    }

    #[test]
    fn det_units_by_mode() {
        let mode = |a: [&str; 3]| Mode::new(a.map(|n| PoseVar::from_name(n).unwrap())).unwrap();
        assert_eq!(mode_det_unit(mode(["x", "y", "z"])), "1");
        assert_eq!(mode_det_unit(mode(["z", "alpha", "beta"])), "rad²/m²");
        assert_eq!(mode_det_unit(mode(["x", "y", "alpha"])), "rad/m");
    }
}
