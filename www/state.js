//! The page's state shared between its modules: the last answers of the
//! core and what they answer. Nothing here computes or draws.

/** What the page holds between events. */
export const state = {
  analysis: null, // last AnalysisResult
  analysisRequest: null, // the request it answers
  formOk: false, // whether the form's current analysis succeeded
  sweep: null, // last sweep (core.js sweepView)
  sweepKey: '', // JSON of the request the sweep (running or done) answers
  sweepFrame: null, // the core's PlotFrame of the drawn map
  lastSweepMs: null, // how long the last sweep took, for the typing debounce
  spec: null, // last SpecificationResult
  specKey: '', // JSON of the request it answers (or that is running)
  budget: null, // last BudgetResult
  budgetKey: '', // JSON of the request it answers (or that is running)
  sweepTakesSpec: false, // whether the core's sweep answers a spec (its meta has `guarantee`)
  trajectory: null,
  trajectoryKey: '',
  embed: false,
  booted: false,
};
