//! Design charts (beyond the paper): a grid over two parameters of the
//! robot's design or limits, a workspace sweep per design, and per design
//! the workspace indices a designer compares designs by.
//!
//! A design is the robot of the chart's base geometry and limits with the
//! two parameters set ([`DesignParameter::apply`]); its built-machine
//! deviations, if any, are kept. Every design yields a row: a design that
//! is not a robot (a base radius out of range, two legs at one angle), or
//! whose sweep the core refuses, is a row holding the reason
//! ([`DesignRow::indices`] = `Err`), never a failure of the whole chart.

use std::ops::Range;

use super::error::Error;
use super::geometry::Geometry;
use super::limits::Limits;
use super::parallel::Pool;
use super::pose::PoseVar;
use super::workspace::{sweep, Axis, CellSpec, CellStatus, Extreme, Objective, Plane, Refinement, Sweep};

/// A parameter of the design a chart varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DesignParameter {
    /// The base radius a, m.
    BaseRadius,
    /// The tool length h along the moving star's normal, m.
    ToolLength,
    /// Leg i's angle θ_i in {B}, rad (0-based; the branch angle stays).
    LegAngle(usize),
    /// Branch i's angle in {T}, rad (0-based).
    BranchAngle(usize),
    /// The actuator stroke's upper end q_max, m.
    StrokeMax,
    /// The spherical joints' tilt cone, rad.
    MaxTilt,
}

impl DesignParameter {
    /// Every parameter, in the order of [`DesignParameter::name`]'s list.
    pub const ALL: [DesignParameter; 10] = [
        DesignParameter::BaseRadius,
        DesignParameter::ToolLength,
        DesignParameter::LegAngle(0),
        DesignParameter::LegAngle(1),
        DesignParameter::LegAngle(2),
        DesignParameter::BranchAngle(0),
        DesignParameter::BranchAngle(1),
        DesignParameter::BranchAngle(2),
        DesignParameter::StrokeMax,
        DesignParameter::MaxTilt,
    ];

    /// The name in JSON: the request field it sets (`a`, `h`,
    /// `legAngles[1]`, `branchAngles[0]`, `stroke[1]`, `maxTilt`).
    pub fn name(self) -> String {
        match self {
            DesignParameter::BaseRadius => "a".into(),
            DesignParameter::ToolLength => "h".into(),
            DesignParameter::LegAngle(i) => format!("legAngles[{i}]"),
            DesignParameter::BranchAngle(i) => format!("branchAngles[{i}]"),
            DesignParameter::StrokeMax => "stroke[1]".into(),
            DesignParameter::MaxTilt => "maxTilt".into(),
        }
    }

    /// The parameter called `name` ([`DesignParameter::name`]).
    pub fn parse(name: &str) -> Option<DesignParameter> {
        DesignParameter::ALL.into_iter().find(|p| p.name() == name)
    }

    /// True for an angle (rad), false for a length (m).
    pub fn is_angle(self) -> bool {
        matches!(self, DesignParameter::LegAngle(_) | DesignParameter::BranchAngle(_) | DesignParameter::MaxTilt)
    }

    /// Its value on `g` and `l` (+∞ for a tilt cone `l` does not have).
    pub fn value(self, g: &Geometry, l: &Limits) -> f64 {
        match self {
            DesignParameter::BaseRadius => g.a(),
            DesignParameter::ToolLength => g.h(),
            DesignParameter::LegAngle(i) => g.leg_angles()[i],
            DesignParameter::BranchAngle(i) => g.branch_angles()[i],
            DesignParameter::StrokeMax => l.stroke()[1],
            DesignParameter::MaxTilt => l.max_tilt(),
        }
    }

    /// `g` and `l` with this parameter set to `value`, the rest (the
    /// deviations of a built machine included) kept.
    ///
    /// # Errors
    /// As [`Geometry::new`], [`Geometry::built`] and [`Limits::new`]: the
    /// design is not a robot.
    pub fn apply(self, value: f64, g: &Geometry, l: &Limits) -> Result<(Geometry, Limits), Error> {
        let (mut a, mut legs, mut branches, mut h) = (g.a(), g.leg_angles(), g.branch_angles(), g.h());
        let (mut stroke, mut tilt) = (l.stroke(), l.max_tilt().is_finite().then_some(l.max_tilt()));
        match self {
            DesignParameter::BaseRadius => a = value,
            DesignParameter::ToolLength => h = value,
            DesignParameter::LegAngle(i) => legs[i] = value,
            DesignParameter::BranchAngle(i) => branches[i] = value,
            DesignParameter::StrokeMax => stroke[1] = value,
            DesignParameter::MaxTilt => tilt = Some(value),
        }
        let design = Geometry::new(a, legs, branches, h)?.built(g.deviations())?;
        Ok((design, Limits::new(stroke, l.branch_length(), tilt)?))
    }
}

/// One axis of a design chart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignAxis {
    /// What varies.
    pub parameter: DesignParameter,
    /// Its values.
    pub axis: Axis,
}

/// The workspace indices of one design's sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignIndices {
    /// Cells of the region.
    pub cells: usize,
    /// Reachable cells (regular or at an IKS of the mode).
    pub reachable: usize,
    /// Cells per status, indexed by status code.
    pub by_status: [usize; CellStatus::ALL.len()],
    /// The maximax of the direct max error per input (Algorithm 1);
    /// refined between the cells where the sweep refined it.
    pub maximax: [Option<Extreme>; 3],
    /// The paper's minimax of the inverse max actuator error per input
    /// (Algorithm 2); refined where the sweep refined it.
    pub minimax: [Option<Extreme>; 3],
    /// The minimum of the guaranteed tolerance's scale s* (with a pose
    /// spec in the cell spec; refined where the sweep refined it), and
    /// the component binding there.
    pub guaranteed: Option<(Extreme, Option<PoseVar>)>,
    /// The smallest |det| of the mode matrix over the reachable cells.
    pub min_abs_det: Option<f64>,
    /// The global conditioning index: the mean of 1/κ over the reachable
    /// cells ([`global_conditioning_index`]).
    pub conditioning_index: Option<f64>,
}

impl DesignIndices {
    /// The indices of sweep `s`: each extreme the sweep refined is its
    /// refined value (never worse than the grid's), as a sweep reports it.
    pub fn of(s: &Sweep) -> DesignIndices {
        let by_status = CellStatus::counts(&s.status);
        let reachable = s.status.iter().filter(|c| c.reachable()).count();
        let best = |o: Objective| s.refined(o).map(|r| r.extreme).or_else(|| s.extreme(o));
        let binding = s.refined(Objective::Guaranteed).and_then(|r| r.binding).or(s.guaranteed_binding);
        let min_abs_det = s
            .status
            .iter()
            .zip(&s.det)
            .filter(|(c, d)| c.reachable() && d.is_finite())
            .map(|(_, d)| d.abs())
            .reduce(f64::min);
        DesignIndices {
            cells: s.status.len(),
            reachable,
            by_status,
            maximax: [0, 1, 2].map(|k| best(Objective::DirectMax(k))),
            minimax: [0, 1, 2].map(|k| best(Objective::InverseMax(k))),
            guaranteed: best(Objective::Guaranteed).map(|e| (e, binding)),
            min_abs_det,
            conditioning_index: global_conditioning_index(s),
        }
    }

    /// The reachable fraction of the region, 0 to 1.
    pub fn reachable_fraction(&self) -> f64 {
        self.reachable as f64 / self.cells as f64
    }
}

/// The global conditioning index of sweep `s` (Gosselin & Angeles 1991):
/// the mean over its reachable cells of 1/κ, κ the mode matrix's condition
/// number in homogeneous units (`CellMetrics::kappa`; 1/κ = 0 at an IKS),
/// between 0 (singular everywhere) and 1 (isotropic everywhere). Gosselin
/// and Angeles integrate over the workspace; on a regular grid the mean is
/// that integral's rectangle rule. (They take κ in a weighted Frobenius
/// norm; psp3 has one condition number, the 2-norm one its statuses grade.)
/// `None` without a reachable cell or without κ (a sweep not asked for it).
pub fn global_conditioning_index(s: &Sweep) -> Option<f64> {
    if s.kappa.len() != s.status.len() {
        return None;
    }
    let (sum, n) = s
        .status
        .iter()
        .zip(&s.kappa)
        .filter(|(c, _)| c.reachable())
        .fold((0.0, 0usize), |(sum, n), (_, k)| (sum + 1.0 / k, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// One design of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRow {
    /// The two parameters' values (u, v).
    pub at: [f64; 2],
    /// The design's indices, or why it has none.
    pub indices: Result<DesignIndices, Error>,
}

/// The chart: for every (u, v) of the two axes, v slowest, the design of
/// `base` (its geometry and limits, and the sweep's mode, tolerances and
/// spec) with the parameters set, swept over `plane` with `refine`, and its
/// indices. Only the v rows `rows` (a range within `0..v.axis.count`; a
/// range past the end is cut there) are computed, each design at the value
/// it has in the whole chart and by the same computation, so the rows of
/// `a..b` and `b..c` one after the other are those of `a..c` bit for bit.
/// `progress` is called with the fraction of these designs done, after
/// each row of designs.
///
/// `threads` > 1 sweeps the designs of a row on that many threads
/// (natively; the wasm build has none and runs serially). Each design is
/// computed by the same serial sweep whichever thread runs it, so the rows
/// are bit for bit those of `threads` = 1.
pub fn design_chart(
    base: &CellSpec<'_>,
    axes: [DesignAxis; 2],
    plane: &Plane,
    refine: Refinement,
    threads: usize,
    rows: Range<usize>,
    progress: &mut dyn FnMut(f64),
) -> Vec<DesignRow> {
    let [u, v] = axes;
    let one = |iu: usize, iv: usize| {
        let at = [u.axis.value(iu), v.axis.value(iv)];
        let indices = design(base, [u.parameter, v.parameter], at).and_then(|(g, l)| {
            // The indices take no budget: its per-cell sums are not computed.
            let spec = CellSpec { geometry: &g, limits: &l, conditioning: true, budget: None, ..*base };
            sweep(&spec, plane, refine).map(|s| DesignIndices::of(&s))
        });
        DesignRow { at, indices }
    };
    let pool = Pool::new(threads);
    let rows = rows.start.min(v.axis.count)..rows.end.min(v.axis.count);
    let mut out = Vec::with_capacity(u.axis.count * rows.len());
    for iv in rows.clone() {
        out.extend(pool.map(u.axis.count, &|iu| one(iu, iv)));
        progress((iv + 1 - rows.start) as f64 / rows.len() as f64);
    }
    out
}

/// The geometry and limits of `base` with `parameters` set to `at`.
fn design(base: &CellSpec<'_>, parameters: [DesignParameter; 2], at: [f64; 2]) -> Result<(Geometry, Limits), Error> {
    let (g, l) = parameters[0].apply(at[0], base.geometry, base.limits)?;
    parameters[1].apply(at[1], &g, &l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::FUM_A;

    #[test]
    fn parameters_round_trip_their_names_and_set_one_value() {
        for p in DesignParameter::ALL {
            assert_eq!(DesignParameter::parse(&p.name()), Some(p));
        }
        let (g, l) = (Geometry::fum(0.0), Limits::new([0.0, 0.4], [0.0, f64::INFINITY], None).unwrap());
        let (g2, l2) = DesignParameter::ToolLength.apply(0.05, &g, &l).unwrap();
        assert_eq!((g2.h(), g2.a(), l2.stroke()), (0.05, FUM_A, [0.0, 0.4]));
        let (_, l3) = DesignParameter::MaxTilt.apply(0.5, &g, &l).unwrap();
        assert_eq!(l3.max_tilt(), 0.5);
        assert!(DesignParameter::BaseRadius.apply(0.0, &g, &l).is_err());
    }
}
