//! Which sweep grid a heatmap shows ([`HeatmapField`], its JSON names) and
//! how each is labelled, converted to shown units and coloured.

use serde::{Deserialize, Serialize};

use super::super::units::{kind_of, symbol, DisplayUnits, Kind, Unit};
use super::super::PlotError;
use super::HeatmapData;
use crate::api::units::mode_det_unit;
use crate::api::{Extreme, PACKED_FIELDS};
use crate::model::{Mode, PoseVar};

/// Which sweep grid a heatmap shows. In JSON one of the names of
/// [`PACKED_FIELDS`]: `"det"`, `"directMax0"`..`"directMax2"`,
/// `"planarNorm"`, `"directVolume"`, `"inverseMax0"`..`"inverseMax2"`,
/// `"inverseVolume"`, `"guaranteed"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeatmapField {
    /// det of the mode matrix (diverging colours, zero = IKS locus).
    Det,
    /// `directMax[k]`: max |error| of input k (mm or °).
    DirectMax(usize),
    /// `planarNorm`: max norm of the planar pair's errors (the inputs other
    /// than z: (δx, δy) for XYZ, (δα, δβ) for Zαβ).
    PlanarNorm,
    /// `directVolume` (mm³, or mm·°² etc. for modes with angles).
    DirectVolume,
    /// `inverseMax[k]`: max |δq_k| in µm.
    InverseMax(usize),
    /// `inverseVolume` in µm³.
    InverseVolume,
    /// `guaranteed`: the guaranteed actuator tolerance's scale s* in µm
    /// (the accuracy every actuator needs, for unit weights).
    Guaranteed,
    /// `budgetWorst{X…Gamma}`: the error budget's worst-case error of pose
    /// component k (µm or ″).
    BudgetWorst(usize),
    /// `budgetStatistical{X…Gamma}`: its statistical bound 3σ.
    BudgetStatistical(usize),
    /// `dominant{X…Gamma}`: the group contributing most to component k (a
    /// category: an index into the sweep's `budget.groups`).
    Dominant(usize),
    /// `synthesisScale` (k = 0) or `synthesisScaleStatistical` (k = 1): the
    /// scale of the free tolerances that fits the spec at the cell.
    SynthesisScale(usize),
}

/// The suffixes of the budget fields' names per pose component.
const COMPONENT_SUFFIX: [&str; 6] = ["X", "Y", "Z", "Alpha", "Beta", "Gamma"];

impl HeatmapField {
    /// Every field with a JSON name, in the order of [`PACKED_FIELDS`].
    pub const ALL: [HeatmapField; 31] = [
        HeatmapField::Det,
        HeatmapField::DirectMax(0),
        HeatmapField::DirectMax(1),
        HeatmapField::DirectMax(2),
        HeatmapField::PlanarNorm,
        HeatmapField::DirectVolume,
        HeatmapField::InverseMax(0),
        HeatmapField::InverseMax(1),
        HeatmapField::InverseMax(2),
        HeatmapField::InverseVolume,
        HeatmapField::Guaranteed,
        HeatmapField::BudgetWorst(0),
        HeatmapField::BudgetWorst(1),
        HeatmapField::BudgetWorst(2),
        HeatmapField::BudgetWorst(3),
        HeatmapField::BudgetWorst(4),
        HeatmapField::BudgetWorst(5),
        HeatmapField::BudgetStatistical(0),
        HeatmapField::BudgetStatistical(1),
        HeatmapField::BudgetStatistical(2),
        HeatmapField::BudgetStatistical(3),
        HeatmapField::BudgetStatistical(4),
        HeatmapField::BudgetStatistical(5),
        HeatmapField::Dominant(0),
        HeatmapField::Dominant(1),
        HeatmapField::Dominant(2),
        HeatmapField::Dominant(3),
        HeatmapField::Dominant(4),
        HeatmapField::Dominant(5),
        HeatmapField::SynthesisScale(0),
        HeatmapField::SynthesisScale(1),
    ];

    /// The JSON name, e.g. `directMax1` (for an index above 2, which has
    /// no JSON name, the same pattern, for messages).
    pub fn name(&self) -> String {
        match self {
            HeatmapField::Det => "det".into(),
            HeatmapField::DirectMax(k) => format!("directMax{k}"),
            HeatmapField::PlanarNorm => "planarNorm".into(),
            HeatmapField::DirectVolume => "directVolume".into(),
            HeatmapField::InverseMax(k) => format!("inverseMax{k}"),
            HeatmapField::InverseVolume => "inverseVolume".into(),
            HeatmapField::Guaranteed => "guaranteed".into(),
            HeatmapField::BudgetWorst(k) => format!("budgetWorst{}", suffix(*k)),
            HeatmapField::BudgetStatistical(k) => format!("budgetStatistical{}", suffix(*k)),
            HeatmapField::Dominant(k) => format!("dominant{}", suffix(*k)),
            HeatmapField::SynthesisScale(0) => "synthesisScale".into(),
            HeatmapField::SynthesisScale(k) => format!("synthesisScale{}", if *k == 1 { "Statistical" } else { "?" }),
        }
    }

    /// The field called `name`, exactly one of [`PACKED_FIELDS`].
    pub fn from_name(name: &str) -> Option<Self> {
        PACKED_FIELDS.iter().position(|n| *n == name).map(|i| HeatmapField::ALL[i])
    }
}

/// A pose component's suffix (`?` past γ, for messages).
fn suffix(k: usize) -> &'static str {
    COMPONENT_SUFFIX.get(k).copied().unwrap_or("?")
}

impl Serialize for HeatmapField {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.name())
    }
}

impl<'de> Deserialize<'de> for HeatmapField {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Name;
        impl serde::de::Visitor<'_> for Name {
            type Value = HeatmapField;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "a heatmap field name: {}", PACKED_FIELDS.join(", "))
            }

            fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<HeatmapField, E> {
                HeatmapField::from_name(name).ok_or_else(|| E::unknown_variant(name, &PACKED_FIELDS))
            }
        }
        deserializer.deserialize_str(Name)
    }
}

/// How a field is labelled, converted and coloured.
pub(super) struct FieldInfo<'a> {
    /// The field's per-cell grid (SI).
    pub(super) grid: &'a [Option<f64>],
    /// Short name for the colour bar, e.g. `max |δx|`.
    pub(super) quantity: String,
    /// Longer name for the title.
    pub(super) title: String,
    /// The shown unit of its values (never unlabelled: a plain number is
    /// `1`).
    pub(super) unit: Unit,
    /// Diverging colours about zero (det) rather than a sequential ramp.
    pub(super) diverging: bool,
    /// The sweep's maximax/minimax of this field and which it is.
    pub(super) extreme: Option<(Extreme, &'static str)>,
}

/// What [`FieldInfo`] says about `field` of `sweep`, its values shown in
/// `units`: coordinates-like fields (direct errors, their volume) in
/// [`DisplayUnits::of`], small errors (inverse errors, s*, budgets) in
/// [`DisplayUnits::fine`], det in its SI unit ([`mode_det_unit`]), scales
/// as plain numbers (`1`).
///
/// # Errors
///
/// [`PlotError::InvalidOption`] for a `directMax`/`inverseMax` index above
/// 2; [`PlotError::Data`] for det of a sweep whose `mode` is not a mode.
pub(super) fn describe<'a>(
    sweep: &'a HeatmapData,
    field: HeatmapField,
    units: &DisplayUnits,
) -> Result<FieldInfo<'a>, PlotError> {
    let grid = sweep.grid(field)?;
    let kinds: Vec<Kind> = sweep.mode.iter().map(|v| kind_of(v)).collect();
    let sym = |k: usize| symbol(&sweep.mode[k]).to_owned();
    let info = |quantity: String, title: String, unit: Unit| FieldInfo {
        grid,
        quantity,
        title,
        unit,
        diverging: false,
        extreme: None,
    };
    Ok(match field {
        HeatmapField::Det => {
            let unit = det_unit(&sweep.mode)?;
            FieldInfo { diverging: true, ..info("det".into(), "det of the mode matrix".into(), unit) }
        }
        HeatmapField::DirectMax(k) => FieldInfo {
            extreme: sweep.maximax[k].map(|e| (e, "maximax")),
            ..info(format!("max |δ{}|", sym(k)), format!("Direct sensitivity: max |δ{}|", sym(k)), units.of(kinds[k]))
        },
        HeatmapField::PlanarNorm => {
            // The core's planar pair; no unit where it is a length and an
            // angle, which no norm adds (its cells hold no value then).
            let mode = mode_of(&sweep.mode)?;
            let [a, b] = mode.planar_pair();
            let unit = match mode.planar_norm_pair() {
                Some(_) => units.of(kinds[a]),
                None => Unit::raw(""),
            };
            FieldInfo {
                extreme: sweep.maximax_planar_norm.map(|e| (e, "maximax")),
                ..info(format!("max |(δ{}, δ{})|", sym(a), sym(b)), "Direct sensitivity: planar norm".into(), unit)
            }
        }
        HeatmapField::DirectVolume => {
            info("volume".into(), "Direct sensitivity: error volume".into(), units.product_of(&kinds))
        }
        HeatmapField::InverseMax(k) => FieldInfo {
            extreme: sweep.minimax[k].map(|e| (e, "minimax")),
            ..info(
                format!("max |δq{}|", k + 1),
                format!("Inverse sensitivity: max |δq{}|", k + 1),
                units.fine(Kind::Length),
            )
        },
        HeatmapField::InverseVolume => {
            info("volume".into(), "Inverse sensitivity: error volume".into(), units.fine(Kind::Length).pow(3))
        }
        HeatmapField::Guaranteed => FieldInfo {
            extreme: sweep.guarantee.as_ref().and_then(|g| g.min).map(|e| (e, "minimum")),
            ..info("s*".into(), "Guaranteed actuator tolerance s* (first order)".into(), units.fine(Kind::Length))
        },
        HeatmapField::BudgetWorst(k) | HeatmapField::BudgetStatistical(k) => {
            let var = PoseVar::ALL
                .get(k)
                .ok_or_else(|| PlotError::InvalidOption(format!("{}: no such pose component", field.name())))?;
            let worst = matches!(field, HeatmapField::BudgetWorst(_));
            let extreme =
                sweep.budget.as_ref().and_then(|b| if worst { b.maximax[k] } else { b.maximax_statistical[k] });
            let unit = units.fine(kind_of(var.name()));
            let (what, quantity) = if worst { ("worst case", "max") } else { ("statistical 3σ", "3σ") };
            FieldInfo {
                extreme: extreme.map(|e| (e, "maximax")),
                ..info(
                    format!("{quantity} |δ{}|", symbol(var.name())),
                    format!("Error budget, every source: {what} |δ{}|", symbol(var.name())),
                    unit,
                )
            }
        }
        HeatmapField::Dominant(k) => {
            let var = PoseVar::ALL
                .get(k)
                .ok_or_else(|| PlotError::InvalidOption(format!("{}: no such pose component", field.name())))?;
            let title = format!("Dominant error source of δ{} (group index)", symbol(var.name()));
            info("group".into(), title, Unit::raw(""))
        }
        HeatmapField::SynthesisScale(k) => {
            let stat = if k == 1 { ", statistical" } else { "" };
            let at = sweep.budget.as_ref().and_then(|b| b.synthesis.as_ref()).and_then(|s| {
                let scale = if k == 1 { &s.statistical } else { &s.worst_case };
                scale.at
            });
            FieldInfo {
                extreme: at.map(|e| (e, "minimum")),
                ..info("s".into(), format!("Tolerance synthesis: scale of the free tolerances{stat}"), Unit::raw("1"))
            }
        }
    })
}

/// The level of `field` that `marks.threshold` asks for
/// ([`Marks::threshold`](super::Marks::threshold)): the threshold itself,
/// except on `guaranteed`, whose threshold is an actuator accuracy a on
/// every leg: s* is the scale of the box s·w (the sweep's
/// `guarantee.weights`), which holds the box of a where s* w_j ≥ a for
/// every j, i.e. s* ≥ a / min w — a sufficient test of a, exact for equal
/// weights. `None` on `guaranteed` without a guarantee.
pub(super) fn threshold_level(sweep: &HeatmapData, field: HeatmapField, threshold: Option<f64>) -> Option<f64> {
    match field {
        HeatmapField::Guaranteed => {
            let least = sweep.guarantee.as_ref()?.weights.iter().copied().fold(f64::INFINITY, f64::min);
            threshold.map(|a| a / least)
        }
        _ => threshold,
    }
}

/// The SI unit of det of the mode matrix of `mode` ([`mode_det_unit`]).
///
/// # Errors
///
/// [`PlotError::Data`] if `mode` is not a mode.
pub(super) fn det_unit(mode: &[String; 3]) -> Result<Unit, PlotError> {
    Ok(Unit::raw(&mode_det_unit(mode_of(mode)?)))
}

/// The mode a sweep's input names make.
fn mode_of(mode: &[String; 3]) -> Result<Mode, PlotError> {
    let vars = mode.clone().map(|n| PoseVar::from_name(&n));
    match vars {
        [Some(a), Some(b), Some(c)] => Mode::new([a, b, c]).ok(),
        _ => None,
    }
    .ok_or_else(|| PlotError::Data(format!("mode {mode:?} is not a mode")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_packed_fields_and_nothing_else() {
        for (field, name) in HeatmapField::ALL.iter().zip(PACKED_FIELDS) {
            assert_eq!(field.name(), name);
            assert_eq!(HeatmapField::from_name(name), Some(*field));
            let json = serde_json::to_string(field).unwrap();
            assert_eq!(serde_json::from_str::<HeatmapField>(&json).unwrap(), *field);
        }
        for other in ["directMax3", "directMax+1", "directMax01", "inverseMax", "Det", "volume", ""] {
            assert_eq!(HeatmapField::from_name(other), None, "{other:?}");
        }
        // The tagged form {"directMax": k} is not a spelling any more.
        assert!(serde_json::from_str::<HeatmapField>(r#"{"directMax": 1}"#).is_err());
        let e = serde_json::from_str::<HeatmapField>(r#""volume""#).unwrap_err().to_string();
        assert!(e.contains("volume") && e.contains("inverseVolume"), "{e}");
    }
}
