//! The TypeScript declarations of the wasm face: the request and response
//! JSON of the api (`src/api/request.rs`, `src/api/response.rs`) and the
//! options and frames of the draw exports, as one `typescript_custom_section`
//! that wasm-bindgen appends to `pkg/psp3.d.ts`. `tests/page_facts.rs`
//! checks its keys against the api's goldens and the live `describe`.

use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &str = r#"
/** SI units (m, rad) throughout. See src/api/request.rs. */
/** Named Api* so they do not shadow the Fetch API's Request/Response. */
export interface ApiRequest {
  geometry?: { a?: number; legAngles?: [number, number, number];
               branchAngles?: [number, number, number]; h?: number; deviations?: DeviationInput[] };
  limits?: { stroke?: [number, number]; branchLength?: [number, number | null];
             maxTilt?: number | null };
  task: Task;
}
export type PoseVariable = "x" | "y" | "z" | "alpha" | "beta" | "gamma";
export type Vec3 = [number, number, number];
export type ModeMatrixKind = "poseRates" | "twist";
export type Task =
  | { modes: {} }
  | { analysis: AnalysisTask }
  | { forward: { q: Vec3; initialPose?: [number, number, number, number, number, number] } }
  | { trajectory: TrajectoryTask }
  | { sweep: SweepTask }
  | { specification: SpecificationTask }
  | { budget: BudgetTask }
  | { describe: {} }
  | { design: DesignTask };
export interface AnalysisTask {
  mode: PoseVariable[]; inputs: Vec3; branch?: string; modeMatrix?: ModeMatrixKind;
  actuatorTolerance?: Vec3; poseTolerance?: Vec3;
  wrench?: [number, number, number, number, number, number];
  inputRates?: Vec3; inputAccelerations?: Vec3; rankTolerance?: number;
}
export type PathInput =
  | { line: { start: Vec3; end: Vec3 } }
  | { circle: { center: Vec3; radius: number; axes?: [number, number]; turns?: number } }
  | { helix: { center: Vec3; radius: number; axes?: [number, number]; pitch: number; turns?: number } }
  | { samples: { times: number[]; inputs: Vec3[] } };
export interface TrajectoryTask {
  mode: PoseVariable[]; path: PathInput; duration?: number; samples?: number;
  timing?: "uniform" | "cycloidal"; branch?: string;
}
export interface AxisInput { min: number; max: number; count: number }
export interface SweepTask {
  mode: PoseVariable[]; fixedIndex?: number; fixedValue: number; u: AxisInput; v: AxisInput;
  branch?: string; modeMatrix?: ModeMatrixKind; actuatorTolerance?: Vec3;
  poseTolerance?: Vec3; refineBoundary?: boolean; refineExtremes?: boolean;
  poseSpec?: PoseSpec; weights?: Vec3; requireReachable?: boolean; exactChecks?: boolean;
  budget?: BudgetInput;
}
/** A design chart: two parameters (DescribeResult.design.parameters),
 *  m or rad, and the sweep of every design. */
export interface DesignAxisInput { parameter: string; min: number; max: number; count: number }
export interface DesignTask {
  u: DesignAxisInput; v: DesignAxisInput; sweep: SweepTask; threads?: number;
  /** Only the v rows start..end (default all), at the values of the whole chart. */
  rows?: { start: number; end: number };
}
/** Half-width of a group of DescribeResult.budget.groups (m or rad by its
 *  kind): one for every leg, or one per leg; groups not named are 0. */
export interface GroupToleranceInput { name: string; tolerance: number | Vec3 }
export interface BudgetInput { tolerances?: GroupToleranceInput[]; free?: string[] | null }
export interface BudgetTask {
  mode: PoseVariable[]; inputs: Vec3; branch?: string; tolerances?: GroupToleranceInput[]; free?: string[] | null;
  poseSpec?: PoseSpec; exact?: boolean;
  monteCarlo?: { samples?: number; seed?: number; distribution?: Distribution; bins?: number };
}
/** Half-widths, m or rad; omitted or null: not constrained. */
export interface PoseSpec {
  x?: number | null; y?: number | null; z?: number | null;
  alpha?: number | null; beta?: number | null; gamma?: number | null;
}
export type Distribution = "uniform" | "normal";
export interface SpecificationTask {
  mode: PoseVariable[]; inputs: Vec3; branch?: string; poseSpec: PoseSpec; weights?: Vec3;
  actuatorTolerance?: Vec3; exact?: boolean;
  monteCarlo?: { samples?: number; seed?: number; distribution?: Distribution; bins?: number };
}

/** See src/api/response.rs. null = undefined/unbounded there. */
export type ApiResponse =
  | { modes: ModesResult } | { analysis: AnalysisResult } | { forward: ForwardResult }
  | { trajectory: TrajectoryResult } | { sweep: SweepResult } | { describe: DescribeResult }
  | { specification: SpecificationResult } | { budget: BudgetResult } | { design: DesignResult };
/** One design's workspace indices (SI), or its `error`; u fastest. */
export interface DesignRowOut {
  u: number; v: number; error: string | null; cells: number; reachable: number;
  reachableFraction: number | null; maximax: [number | null, number | null, number | null];
  minimax: [number | null, number | null, number | null]; guaranteedTolerance: Vec3 | null;
  binding: string | null; guaranteeFailure: string | null; minAbsDet: number | null; conditioningIndex: number | null;
}
export interface DesignResult {
  robot: RobotEcho; mode: [string, string, string]; parameters: [string, string];
  units: ["length" | "angle", "length" | "angle"]; u: number[]; v: number[]; designs: DesignRowOut[];
}
export interface RobotEcho {
  a: number; legAngles: Vec3; branchAngles: Vec3; h: number; stroke: [number, number];
  branchLength: [number, number | null]; maxTilt: number | null; deviations: DeviationInput[];
}
/** A built machine's deviation of one part group (signed, m or rad). */
export interface DeviationInput { name: string; value: number | Vec3 }
export interface ModesResult {
  robot: RobotEcho;
  modes: { variables: [string, string, string]; name: string; feasible: boolean; rank: number; reason: string }[];
}
export interface PoseOut { x: number; y: number; z: number; alpha: number; beta: number; gamma: number }
/** A limit a solution violates; value, min, max and excess in SI of `unit`. */
export interface Violation {
  limit: string; leg: number; value: number; min: number | null; max: number | null;
  excess: number; unit: "length" | "angle";
}
export interface ConfigurationOut {
  branch: string; pose: PoseOut; q: Vec3; b: Vec3; residual: number; iterations: number;
  inWorkspace: boolean; violations: Violation[];
}
export type Matrix = number[][];
export interface JacobiansOut {
  jac: Matrix; jms: Matrix; jijm: Matrix | null; jc: Matrix; jfijm: Matrix | null;
  jdjm: Matrix | null; jacOverall: Matrix; joijm: Matrix; jodjm: Matrix | null;
  mode: { kind: ModeMatrixKind; rows: [string, string, string]; matrix: Matrix | null;
          inverse: Matrix | null; other: Matrix | null };
}
export interface SingularityOut {
  rankTolerance: number; detJac: number; rankJms: number; rankJc: number; detJfijm: number;
  condJfijm: number | null; sigmaMinJfijm: number; detMode: number; detModeUnit: string; condMode: number | null;
  sigmaMinMode: number; singular: string[]; nearSingular: boolean;
}
export interface DirectSensitivityOut {
  actuatorTolerance: Vec3; maxError: Vec3; planarPair: [string, string];
  planarKind: "length" | "angle" | null; planarNorm: number | null;
  volume: number; vertices: Vec3[];
  ballPosition: number | null; ballRotation: number | null;
}
export interface InverseSensitivityOut {
  poseTolerance: Vec3; bounded: boolean; maxActuatorError: Vec3 | null; volume: number | null;
  vertices: Vec3[] | null; ballPosition: number | null; ballRotation: number | null;
}
export interface RobotPointsOut {
  base: [Vec3, Vec3, Vec3]; spherical: [Vec3, Vec3, Vec3]; centre: Vec3; tip: Vec3;
  normal: Vec3; branches: [Vec3, Vec3, Vec3];
}
type Vec6 = [number, number, number, number, number, number];
/** The pose's status: `code` is a name of DescribeResult.analysis.statuses,
 *  `conditioning.grade` one of DescribeResult.analysis.conditioning. */
export interface AnalysisStatus {
  code: string; conditioning: { grade: string; kappa: number | null; nearest: "modeIks" | "direct" };
  ratesUndefined: boolean;
}
export interface AnalysisResult {
  status: AnalysisStatus;
  robot: RobotEcho; mode: [string, string, string]; inputs: Vec3; solutions: ConfigurationOut[];
  points: RobotPointsOut; chosen: number; jacobians: JacobiansOut; singularity: SingularityOut;
  sensitivity: { direct: DirectSensitivityOut | null; inverse: InverseSensitivityOut };
  statics: { wrench: Vec6; forces: Vec3 } | null;
  velocity: { inputRates: Vec3; qDot: Vec3; twist: Vec6; poseRates: Vec6; bDot: Vec3 } | null;
  acceleration: { inputAccelerations: Vec3; qDdot: Vec3; twistDot: Vec6;
                  poseAccelerations: Vec6; bDdot: Vec3 } | null;
}
export interface ForwardResult { robot: RobotEcho; configuration: ConfigurationOut }
type Series = (number | null)[];
export interface TrajectoryResult {
  robot: RobotEcho; mode: [string, string, string]; times: number[];
  failures: (string | null)[]; conditioning: (string | null)[]; inWorkspace: boolean[]; inputs: [number[], number[], number[]];
  q: [Series, Series, Series]; pose: [Series, Series, Series, Series, Series, Series];
  b: [Series, Series, Series]; qDot: [Series, Series, Series]; qDdot: [Series, Series, Series];
  poseRates: [Series, Series, Series, Series, Series, Series];
  poseAccelerations: [Series, Series, Series, Series, Series, Series];
}
export interface Refined { value: number; u: number; v: number; evaluations: number }
export interface Extreme { value: number; u: number; v: number; refined?: Refined }
/** byStatus[code]: cells with that status (DescribeResult.statuses). */
export interface Coverage { cells: number; reachable: number; fraction: number; byStatus: number[] }
type PoseSpecEcho = { x: number | null; y: number | null; z: number | null;
  alpha: number | null; beta: number | null; gamma: number | null };
export interface ExactCheck {
  worst: Vec6; linear: Vec6; ratio: Vec6N; worstAt: Vec3[]; holds: boolean; linearHolds: boolean;
  /** max over constrained k of (worst_k − spec_k) / spec_k; negative: the margin. */ excess: number; failedSolves: number;
}
export interface FirstOrderCheck { at: string; u: number; v: number; actuatorTolerance: Vec3; components: PoseVariable[]; ratio: number | null; reliable: boolean }
export interface Guarantee {
  min: Extreme | null; binding: PoseVariable | null;
  poseSpec: PoseSpecEcho;
  weights: Vec3; actuatorTolerance: Vec3 | null; requireReachable: boolean; regionOk: boolean;
  failure: string | null; exact: ExactCheck | null;
}
/** Cell (iu, iv) is at index iv * u.count + iu. */
export interface SweepResult {
  robot: RobotEcho; mode: [string, string, string]; fixedIndex: number; fixedValue: number;
  axisNames: [string, string]; planarPair: [string, string]; planarKind: "length" | "angle" | null;
  /** SI unit of det ("1" for a plain number). */ detUnit: string;
  u: AxisInput; v: AxisInput;
  uValues: number[]; vValues: number[];
  /** Codes of DescribeResult.statuses. */
  status: number[];
  det: Series; directMax: [Series, Series, Series]; planarNorm: Series; directVolume: Series;
  inverseMax: [Series, Series, Series]; inverseVolume: Series;
  /** s* per cell, present with a poseSpec. */
  guaranteed?: Series;
  maximax: [Extreme | null, Extreme | null, Extreme | null]; maximaxPlanarNorm: Extreme | null;
  minimax: [Extreme | null, Extreme | null, Extreme | null];
  reachableCount: number; singularCount: number; coverage: Coverage; guarantee: Guarantee | null;
  firstOrderChecks: FirstOrderCheck[];
  /** With a budget request. */
  budget?: SweepBudget;
  /** With a budget request; dominant: indices into budget.groups. */
  budgetCells?: { worst: Series[]; statistical: Series[]; dominant: Series[]; scale: Series[] };
}
export interface GroupTolerance { name: string; tolerance: number[] }
/** An extreme of the budget over the grid's cells (not refined). */
export interface CellExtreme { value: number; u: number; v: number }
export interface StatisticalInfo { distribution: "uniform"; sigmaPerTolerance: number; coverage: number; note: string }
export interface SynthesisScale {
  scale: number | null; feasible: boolean; binding: PoseVariable | null; at: CellExtreme | null;
  tolerances: GroupTolerance[];
}
export interface Synthesis { free: string[]; worstCase: SynthesisScale; statistical: SynthesisScale }
export interface VertexCheck {
  component: PoseVariable; linear: number; exact: number | null; ratio: number | null; spec: number | null;
  holds: boolean | null;
}
export interface SweepBudget {
  tolerances: GroupTolerance[]; groups: string[]; maximax: (CellExtreme | null)[];
  maximaxStatistical: (CellExtreme | null)[]; statistical: StatisticalInfo; synthesis: Synthesis | null;
  exact: VertexCheck[] | null; monteCarlo: MonteCarloOut | null;
}
export interface BudgetComponent {
  name: PoseVariable; unit: "m" | "rad"; worst: number; sigma: number; statistical: number;
  spec: number | null; holds: boolean | null; holdsStatistical: boolean | null; dominant: string | null;
  ranking: { group: string; label: string; contribution: number; share: number }[];
}
export interface BudgetResult {
  robot: RobotEcho; mode: [string, string, string]; inputs: Vec3; branch: string; pose: Vec6;
  poseJacobian: Matrix; errorJacobian: Matrix; parameters: { group: string; leg: number | null }[];
  groups: { name: string; label: string; unit: "m" | "rad"; tolerance: number[]; contribution: Vec6 }[];
  components: BudgetComponent[]; statistical: StatisticalInfo; poseSpec: PoseSpecEcho | null;
  synthesis: Synthesis | null; exact: VertexCheck[] | null; monteCarlo: MonteCarloOut | null;
}
type Vec6N = [number | null, number | null, number | null, number | null, number | null, number | null];
export interface SpecificationResult {
  robot: RobotEcho; mode: [string, string, string]; inputs: Vec3; branch: string; pose: Vec6;
  poseJacobian: Matrix; weights: Vec3;
  poseSpec: PoseSpecEcho;
  guaranteed: {
    scale: number | null; actuatorTolerance: Vec3 | null; binding: PoseVariable | null;
    components: { name: PoseVariable; spec: number | null; perScale: number; linear: number | null;
                  margin: number | null }[];
  };
  paperIndex: { poseTolerance: Vec3; maxActuatorError: Vec3 | null; ratio: Vec3 | null; note: string } | null;
  checked: { actuatorTolerance: Vec3; source: "guaranteed" | "given" } | null;
  uncheckedReason: string | null;
  exact: ExactCheck | null;
  monteCarlo: MonteCarloOut | null;
}
export interface MonteCarloOut {
  samples: number; seed: number; distribution: Distribution; sigma: Vec3 | null; failedSolves: number;
  components: { name: PoseVariable; mean: number | null; std: number | null; q95: number | null;
                q99: number | null; q999: number | null; outside: number | null;
                histogram: { min: number; max: number; counts: number[] } }[];
}
/** A sweep from run_sweep_packed (or run_sweep_assembled): the per-cell arrays of `meta` are empty;
 *  `fields` names the fields the sweep computed (some of DescribeResult.fields, in their order)
 *  and `values` holds them one after another (each status.length long), NaN for null. */
export interface PackedSweep { meta: SweepResult; fields: string[]; status: Uint8Array; values: Float64Array }
export interface StatusInfo { code: number; name: string; meaning: string; reachable: boolean }
export type FieldUnit =
  | "modeDet" | "input" | "planarPair" | "inputProduct" | "actuator" | "actuatorProduct"
  | "component" | "group" | "scale";
export interface FieldInfo {
  name: string; key: string; index: number | null; label: string; unit: FieldUnit; meaning: string;
  /** A scale s of the actuator box s·w (the sweep's guarantee.weights): s*. */
  weighted: boolean;
}
/** A display unit: shown = SI × factor. Its `shown` is its name in a plot's `units` option. */
export interface UnitChoice { shown: string; factor: number }
/** A kind's default unit (shown, factor) and every unit it may be shown in (choices). */
export interface UnitInfo { si: string; shown: string; factor: number; choices: UnitChoice[] }
export interface DescribeResult {
  statuses: StatusInfo[]; fields: FieldInfo[];
  analysis: {
    statuses: { name: string; meaning: string }[];
    conditioning: { name: string; meaning: string; above: number | null }[];
    singularSets: { name: string; meaning: string }[];
    limits: { name: string; unit: "length" | "angle" }[];
  };
  design: {
    parameters: { name: string; kind: "length" | "angle"; defaultRange: [number, number] }[];
    indices: { name: DesignIndex; label: string; unit: "1" | "input" | "length" | "det"; meaning: string }[];
    maxGrid: number; maxCells: number; defaultCount: number;
  };
  variables: { name: PoseVariable; symbol: string; kind: "length" | "angle"; mapRange: [number, number]; pathRadius: number; pathPitch: number }[];
  units: { length: UnitInfo; angle: UnitInfo; force: UnitInfo; moment: UnitInfo };
  limits: { maxGrid: number; maxCells: number; maxSamples: number; maxWorkers: number; firstOrderRatio: number };
  defaults: {
    rankTolerance: number; actuatorTolerance: number; poseTolerance: number; duration: number;
    samples: number; turns: number; coarseCount: number; mapWorkers: number; mapCount: number;
    sweepFixedIndex: { mode: [string, string, string]; fixedIndex: number | null }[];
  };
  branches: { named: string[]; numberedPrefix: string };
  /** What a sweep's exact checks (FirstOrderCheck.at) are made at. */
  firstOrderChecks: { name: string; meaning: string }[];
  specification: {
    components: PoseVariable[]; units: { length: UnitInfo; angle: UnitInfo };
    distributions: { name: Distribution; meaning: string }[]; normalSigmasPerTolerance: number;
    quantiles: number[];
    defaults: { weight: number; exact: boolean; samples: number; seed: number; distribution: Distribution;
                bins: number };
    limits: { halfWidthRange: [number, number]; maxTolerance: number; weightRange: [number, number];
              maxSamples: number; maxSeed: number; maxBins: number };
    paperIndexNote: string;
  };
  budget: {
    groups: { name: string; label: string; kind: "length" | "angle"; perLeg: boolean }[];
    maxLengthFraction: number; maxAngle: number; statistical: StatisticalInfo; sweepMonteCarloSamples: number;
  };
}
/** The message of every error thrown by this module, as JSON text. */
export interface ApiError { field: string; message: string; bound?: ErrorBound }
/** The numbers of an out-of-range error, in SI of `unit` (a key of
 *  DescribeResult.units, optionally "/s" or "/s²", or "time" or "plain"). */
export interface ErrorBound {
  value: number; min: number | null; max: number | null; minInclusive: boolean; maxInclusive: boolean;
  unit: string;
}

/** Which sweep grid to show (DescribeResult.fields' names). dominant*:
 *  a categorical map of the budget's groups. */
export type HeatmapField =
  | "det" | "planarNorm" | "directVolume" | "inverseVolume" | "guaranteed"
  | "directMax0" | "directMax1" | "directMax2"
  | "inverseMax0" | "inverseMax1" | "inverseMax2"
  | "budgetWorstX" | "budgetWorstY" | "budgetWorstZ" | "budgetWorstAlpha" | "budgetWorstBeta" | "budgetWorstGamma"
  | "budgetStatisticalX" | "budgetStatisticalY" | "budgetStatisticalZ" | "budgetStatisticalAlpha" | "budgetStatisticalBeta" | "budgetStatisticalGamma"
  | "dominantX" | "dominantY" | "dominantZ" | "dominantAlpha" | "dominantBeta" | "dominantGamma"
  | "synthesisScale" | "synthesisScaleStatistical";
export interface HeatmapOptions {
  field: HeatmapField;
  marks?: {
    /** maximax (directMax, planarNorm) / minimax (inverseMax) marker; default true. */
    extreme?: boolean;
    /** Current pose [u, v] in SI units; default none. */
    pose?: [number, number] | null;
    /** det = 0 contour; default true. */
    contour?: boolean;
    /** A level of the field (SI) whose contour is drawn; on "guaranteed" an actuator
     *  accuracy a, drawn at a / min(guarantee.weights); default none. */ threshold?: number | null;
  };
  /** log10 colour scale (not for det); default false. */
  logScale?: boolean;
  /** Cells pass (value ≥ marks.threshold) or fail, in two colours; default false. */ passFail?: boolean;
  /** Set the canvas backing store to CSS size × devicePixelRatio and pass
   *  devicePixelRatio here: fonts and lines scale by it. Default 1. */
  pixelRatio?: number;
  units?: DisplayUnits;
  /** Colour scale over every reachable value (full, default) or from their
   *  2nd to 98th percentile (robust; clipped ends marked on the bar). */
  range?: "full" | "robust";
}
/** A display unit per kind, by the names of DescribeResult.units.*.choices;
 *  a kind given is used for every quantity of that kind in the plot, one left
 *  out keeps the plot's defaults (coordinates mm, °; small errors µm, ″). */
export interface DisplayUnits { length?: "mm" | "µm"; angle?: "°" | "′" | "″" | "mrad" }
/** Returned by draw_heatmap. Pixels are canvas backing-store pixels
 *  (event.offsetX * devicePixelRatio). Plot area: columns left..right,
  *  rows top..bottom (inclusive); heatmap_cell finds the cell under a pixel:
 *  the one whose centre is nearest to pixel (floor(px), floor(py)), a pixel
 *  on a border belonging to the cell right of it / below it
 *  (PlotFrame::cell_at in src/plot/heatmap/frame.rs is the rule).
 *  Shown value = SI value * factor, in unit. */
export interface PlotFrame {
  left: number; right: number; top: number; bottom: number;
  uLeft: number; uRight: number; vTop: number; vBottom: number;
  u: AxisInput; v: AxisInput; uName: string; vName: string;
  uFactor: number; uUnit: string; vFactor: number; vUnit: string;
  valueFactor: number; valueUnit: string; valueLabel: string;
  /** A categorical map (dominant*): category k's name; a cell's value is k. */
  categories?: string[];
  /** The drawn field's name (a design chart's: its index); absent for a caller's own categorical map. */
  field?: HeatmapField | DesignIndex;
  /** Every reachable value equal: one colour, no extreme marked (it has no place). */
  constant: boolean;
  /** Shown units (values, not log10); null without a colour bar. */
  colourRange: { min: number; max: number; log: boolean; clippedLow: boolean; clippedHigh: boolean } | null;
}
/** heatmap_cell(frame, px, py, sweep?): index = iv * u.count + iu; u, v the
 *  cell's grid values in frame.uUnit / vUnit. With the sweep the map was drawn
 *  from: status (DescribeResult.statuses), its meaning (reason), the value in
 *  frame.valueUnit (null: none) and a hover line (text). */
export interface HeatmapCell {
  iu: number; iv: number; index: number; u: number; v: number;
  status?: number; statusName?: string; reachable?: boolean; reason?: string;
  value: number | null; category?: string; text: string;
}
/** A design chart's index (DescribeResult.design.indices). */
export type DesignIndex =
  | "reachableFraction" | "conditioningIndex"
  | "guaranteedTolerance0" | "guaranteedTolerance1" | "guaranteedTolerance2"
  | "maximax0" | "maximax1" | "maximax2" | "minimax0" | "minimax1" | "minimax2" | "minAbsDet";
export interface DesignChartOptions {
  index: DesignIndex; logScale?: boolean; pixelRatio?: number; units?: DisplayUnits; range?: "full" | "robust";
}
/** design_cell(frame, px, py, chart): the design under a pixel; values its
 *  parameters in SI (to load it), u, v shown in frame.uUnit / vUnit, value in
 *  frame.valueUnit (null: none, and reason says why). */
export interface DesignCell {
  iu: number; iv: number; index: number; parameters: [string, string]; values: [number, number];
  u: number; v: number; value: number | null; reason: string | null; text: string;
}
export interface RobotView {
  /** rad, default 0.6 */ yaw?: number;
  /** rad, default 0.35 */ pitch?: number;
  /** Magnification of errors at the tip (XYZ modes); null/omitted = auto. */
  errorScale?: number | null;
  /** Error parallelepiped in input coordinates, top right; default true. */
  inset?: boolean;
  pixelRatio?: number;
  /** Units of the axes, the inputs and the inset; default mm, °. */
  units?: DisplayUnits;
}
export type SeriesQuantity =
  | "inputs" | "q" | "pose" | "parasitic" | "b" | "qDot" | "qDdot" | "poseRates" | "poseAccelerations";
export interface SeriesOptions { quantity: SeriesQuantity; pixelRatio?: number; units?: DisplayUnits }
export interface HistogramOptions { component: PoseVariable; pixelRatio?: number; units?: DisplayUnits }
export interface BudgetBarsOptions { component: PoseVariable; pixelRatio?: number; units?: DisplayUnits }
/** draw_budget_bars' plot area (canvas pixels), shown value at its left and
 *  right edges (shown = SI × factor, in unit), and the ranking's indices
 *  top to bottom. */
export interface BarsFrame {
  left: number; right: number; top: number; bottom: number; xLeft: number; xRight: number;
  factor: number; unit: string; order: number[];
}
/** draw_histogram's plot area (canvas pixels), shown x at its edges, count at its top; shown = SI × factor. */
export interface HistogramFrame { left: number; right: number; top: number; bottom: number; xLeft: number; xRight: number; yTop: number; factor: number }
"#;
