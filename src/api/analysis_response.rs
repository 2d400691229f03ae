//! The `analysis` task's response: every Jacobian, the singularity report,
//! the pose's status, both sensitivities, statics and motion at one pose.
//! SI units and radians, as in [`response`](super::response).

use serde::{Deserialize, Serialize};

use super::request::ModeMatrixKind;
use super::response::{ConfigurationOut, RobotEcho};

/// What a reader must know before trusting an analysis: can the machine be
/// there, and how far is it from a singularity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct AnalysisStatusOut {
    /// The status, most severe condition first (`describe.analysisStatuses`):
    /// `outOfLimits` when the chosen solution violates a limit (its
    /// `violations` say which and by how much), else the conditioning's
    /// grade (`ok` for `wellConditioned`).
    pub code: String,
    /// The pose's conditioning.
    pub conditioning: ConditioningOut,
    /// Input rates were given, but the rates are not: the rate system is at
    /// or next to a singularity (`velocity` and `acceleration` are `null`).
    pub rates_undefined: bool,
}

/// A pose's conditioning: the worse grade of the mode matrix and JFIJM.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ConditioningOut {
    /// `wellConditioned`, `illConditioned`, `nearSingular` or `singular`
    /// (`describe.analysis.conditioning`).
    pub grade: String,
    /// The graded matrix's condition number κ = σmax/σmin in homogeneous
    /// units (angle-input rows of the mode matrix × a, JFIJM's ω columns
    /// ÷ a, a the base radius); `null` when singular.
    pub kappa: Option<f64>,
    /// The singular set the grade measures the distance to: `modeIks` (the
    /// mode matrix) or `direct` (JFIJM).
    pub nearest: String,
}

/// Every Jacobian of §4 at one configuration (arrays of rows).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct JacobiansOut {
    /// 3×3 diag(z_B·m): scales q̇.
    pub jac: Vec<Vec<f64>>,
    /// 3×6 rows [mᵀ, (r_i×m)ᵀ]: twist → Jac q̇.
    pub jms: Vec<Vec<f64>>,
    /// 3×6 inverse Jacobian Jac⁻¹JMS: twist → q̇ (`null` if Jac singular).
    pub jijm: Option<Vec<Vec<f64>>>,
    /// 3×6 constraint rows [e_iᵀ, (r_i×e_i)ᵀ]: Jc t = 0.
    pub jc: Vec<Vec<f64>>,
    /// 6×6 [JIJM; Jc]: twist → [q̇; 0].
    pub jfijm: Option<Vec<Vec<f64>>>,
    /// 6×3 direct Jacobian: q̇ → twist (`null` at a direct singularity).
    pub jdjm: Option<Vec<Vec<f64>>>,
    /// 9×3 Jac,overall: block i column i = z_B.
    pub jac_overall: Vec<Vec<f64>>,
    /// 9×9 JOIJM: [twist; ḃ] → Jac,overall q̇.
    pub joijm: Vec<Vec<f64>>,
    /// 9×3 JODJM: q̇ → [twist; ḃ] (`null` if JOIJM singular).
    pub jodjm: Option<Vec<Vec<f64>>>,
    /// The mode matrix.
    pub mode: ModeMatrixOut,
}

/// The 3×3 mode matrix and its inverse.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ModeMatrixOut {
    /// Which kind.
    pub kind: ModeMatrixKind,
    /// Names of the rows (input rates), e.g. `["vz", "ωx", "ωy"]` or
    /// `["ż", "α̇", "β̇"]`.
    pub rows: [String; 3],
    /// 3×3: q̇ → input rates (`null` at a direct singularity).
    pub matrix: Option<Vec<Vec<f64>>>,
    /// 3×3: input rates → q̇ (`null` at an IKS of the mode).
    pub inverse: Option<Vec<Vec<f64>>>,
    /// The other kind's matrix, for comparison (`null` where undefined).
    pub other: Option<Vec<Vec<f64>>>,
}

/// Singularity report (§7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SingularityOut {
    /// Relative singular-value tolerance used for ranks and flags.
    pub rank_tolerance: f64,
    /// det(Jac) = Π z_B·m (inverse-kinematic type when 0).
    pub det_jac: f64,
    /// Rank of JMS (direct type when < 3).
    pub rank_jms: usize,
    /// Rank of Jc (constraint singularity when < 3).
    pub rank_jc: usize,
    /// det(JFIJM).
    pub det_jfijm: f64,
    /// Condition number of JFIJM in homogeneous units (its ω columns ÷ a;
    /// `null`: singular).
    pub cond_jfijm: Option<f64>,
    /// Smallest singular value of JFIJM.
    pub sigma_min_jfijm: f64,
    /// det of the mode matrix (IKS of the mode when 0).
    pub det_mode: f64,
    /// Its SI unit (`rad²/m²` for Zαβ, `1` for XYZ: the inputs' units
    /// over m³).
    pub det_mode_unit: String,
    /// Condition number of the mode matrix in homogeneous units (its
    /// angle-input rows × a; `null`: singular) — the number
    /// `status.conditioning` grades.
    pub cond_mode: Option<f64>,
    /// Smallest singular value of the mode matrix.
    pub sigma_min_mode: f64,
    /// Which singularities hold: `inverseKinematic`, `direct`,
    /// `constraint`, `modeIks`.
    pub singular: Vec<String>,
    /// The mode matrix is graded `nearSingular` or worse (its condition
    /// number above 10⁶ with the default tolerance).
    pub near_singular: bool,
}

/// Direct sensitivity: actuator error box → pose errors (§8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DirectSensitivityOut {
    /// δq_i in m.
    pub actuator_tolerance: [f64; 3],
    /// Max |error| per input (m or rad).
    pub max_error: [f64; 3],
    /// The two inputs of the planar norm: those other than z (XYZ: x, y;
    /// Zαβ: alpha, beta).
    pub planar_pair: [String; 2],
    /// The quantity the planar pair shares (`length`, `angle`: the planar
    /// norm's unit kind); `null` where it is a length and an angle.
    pub planar_kind: Option<String>,
    /// Max over the 8 vertices of the norm of the planar pair's errors;
    /// `null` where the pair is a length and an angle (XZα: x, α), whose
    /// errors no norm adds.
    pub planar_norm: Option<f64>,
    /// |det J| Π 2δq_j.
    pub volume: f64,
    /// The 8 vertices J·(±δq).
    pub vertices: Vec<[f64; 3]>,
    /// Worst error per unit actuator-error 2-norm for the length inputs.
    pub ball_position: Option<f64>,
    /// The same for the angle inputs.
    pub ball_rotation: Option<f64>,
}

/// Inverse sensitivity: pose error box → actuator errors (§8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct InverseSensitivityOut {
    /// δX_k per input.
    pub pose_tolerance: [f64; 3],
    /// False at an IKS: then every quantity below is `null`.
    pub bounded: bool,
    /// Max |δq_i| in m.
    pub max_actuator_error: Option<[f64; 3]>,
    /// Π 2δX_k / |det J|.
    pub volume: Option<f64>,
    /// The 8 vertices J⁻¹·(±δX).
    pub vertices: Option<Vec<[f64; 3]>>,
    /// Worst actuator error (2-norm) per unit 2-norm of the length inputs.
    pub ball_position: Option<f64>,
    /// The same for the angle inputs.
    pub ball_rotation: Option<f64>,
}

/// Both sensitivities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SensitivityOut {
    /// Direct (`null` at a direct singularity).
    pub direct: Option<DirectSensitivityOut>,
    /// Inverse.
    pub inverse: InverseSensitivityOut,
}

/// Statics (§6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct StaticsOut {
    /// The wrench (F, M about P) in {B}.
    pub wrench: [f64; 6],
    /// Actuator forces f = JDJMᵀ W in N along z_B.
    pub forces: [f64; 3],
}

/// Velocities (§4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct VelocityOut {
    /// Input rates.
    pub input_rates: [f64; 3],
    /// Actuator rates q̇ in m/s.
    pub q_dot: [f64; 3],
    /// Twist (vx, vy, vz, ωx, ωy, ωz) in {B}.
    pub twist: [f64; 6],
    /// Pose rates (ẋ, ẏ, ż, α̇, β̇, γ̇).
    pub pose_rates: [f64; 6],
    /// Passive rates ḃ_i.
    pub b_dot: [f64; 3],
}

/// Accelerations (§5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct AccelerationOut {
    /// Input accelerations.
    pub input_accelerations: [f64; 3],
    /// q̈ in m/s².
    pub q_ddot: [f64; 3],
    /// Twist rate (a_P, ω̇) in {B}.
    pub twist_dot: [f64; 6],
    /// Second derivatives of (x, y, z, α, β, γ).
    pub pose_accelerations: [f64; 6],
    /// b̈_i.
    pub b_ddot: [f64; 3],
}

/// Points of the robot in {B} (m), for drawing it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct RobotPointsOut {
    /// Rod axes' base points A_i.
    pub base: [[f64; 3]; 3],
    /// Spherical-joint centres S_i = A_i + q_i z_B.
    pub spherical: [[f64; 3]; 3],
    /// MS centre T.
    pub centre: [f64; 3],
    /// Tool tip P.
    pub tip: [f64; 3],
    /// MS normal m = R z_B (unit).
    pub normal: [f64; 3],
    /// Unit branch directions R u_i.
    pub branches: [[f64; 3]; 3],
}

/// Everything at one pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct AnalysisResult {
    /// The robot.
    pub robot: RobotEcho,
    /// Mode variables.
    pub mode: [String; 3],
    /// Input values.
    pub inputs: [f64; 3],
    /// Every inverse-position solution found.
    pub solutions: Vec<ConfigurationOut>,
    /// Joint points of the chosen solution, for drawing.
    pub points: RobotPointsOut,
    /// Index of the chosen solution in `solutions`.
    pub chosen: usize,
    /// Jacobians at the chosen solution.
    pub jacobians: JacobiansOut,
    /// Singularity report.
    pub singularity: SingularityOut,
    /// The pose's status: limits and conditioning.
    pub status: AnalysisStatusOut,
    /// Sensitivity.
    pub sensitivity: SensitivityOut,
    /// Statics, if a wrench was given.
    pub statics: Option<StaticsOut>,
    /// Velocities, if input rates were given.
    pub velocity: Option<VelocityOut>,
    /// Accelerations, if input accelerations were given.
    pub acceleration: Option<AccelerationOut>,
}

/// What the page needs to show an analysis's status (`describe.analysis`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct AnalysisInfo {
    /// Every `status.code`, most benign first, with its meaning.
    pub statuses: Vec<NameMeaning>,
    /// The conditioning grades, best first.
    pub conditioning: Vec<GradeInfo>,
    /// The kinds of singularity `singularity.singular` names, with their
    /// meanings.
    pub singular_sets: Vec<NameMeaning>,
    /// The limits a configuration can violate (`violations[k].limit`), with
    /// the kind of their values.
    pub limits: Vec<LimitInfo>,
}

/// A name and what it means.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct NameMeaning {
    /// The name in JSON.
    pub name: String,
    /// What it means, in one sentence.
    pub meaning: String,
}

/// One conditioning grade.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct GradeInfo {
    /// The name in JSON (`conditioning.grade`).
    pub name: String,
    /// What it means for the errors and rates.
    pub meaning: String,
    /// The condition number (homogeneous units) above which the grade
    /// begins, at the default rank tolerance (`null` for the best grade).
    pub above: Option<f64>,
}

/// One workspace limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct LimitInfo {
    /// `stroke`, `branchLength` or `tilt`.
    pub name: String,
    /// `length` or `angle`: the kind of a violation's numbers.
    pub unit: String,
}
