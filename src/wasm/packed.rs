//! Packed sweeps across the boundary: the sweep exports a page's worker
//! calls (whole, a pool's part, the parts assembled), their typed arrays
//! (filling a spare sweep's when they fit), and reading a packed sweep's
//! `fields` and grids back for drawing.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::{api_error, error, from_js, get, to_js};
use crate::api::{check_packed_lengths, PACKED_FIELDS};
use crate::plot::{HeatmapData, HeatmapField};

/// Runs a sweep request and returns it packed for transfer without copying
/// per cell: `{meta, fields, status, values}`, where `meta` is the
/// `SweepResult` with its per-cell arrays empty, `fields` the names of the
/// fields the sweep computed ([`PackedSweep::fields`](crate::api::PackedSweep::fields): some of
/// [`PACKED_FIELDS`], the `describe` task's `fields`, in their order),
/// `status` a `Uint8Array` of the cell statuses and `values` a
/// `Float64Array` of those fields one after another, NaN where the JSON
/// would hold `null`.
/// A worker can post both arrays as transferables. With `spare` (the
/// `{status, values}` of a packed sweep the caller is done with, e.g.
/// handed back by the page), its arrays are filled and returned instead of
/// new ones when their lengths fit this sweep's; they are then no longer
/// the caller's.
///
/// With `keep` true, the module keeps the sweep's kinematics (about 10 MB
/// for a 201² grid; the last two sweeps'), and a later call with `keep`
/// whose request differs from a kept one only in what enters after them
/// (the tolerances, the pose spec's values, the actuator weights,
/// `refineExtremes`, `exactChecks`, `requireReachable`) is answered from
/// them without solving the cells again
/// ([`run_sweep_packed`](crate::api::run_sweep_packed)'s cache), the same
/// answer bit for bit. What a page's worker asks; without `keep` nothing
/// is kept.
///
/// # Errors
///
/// The [`ApiError`](crate::api::ApiError) JSON; `task` when the request is not a sweep, `keep`
/// when it is neither a boolean nor undefined.
#[wasm_bindgen(unchecked_return_type = "PackedSweep")]
pub fn run_sweep_packed(
    #[wasm_bindgen(unchecked_param_type = "ApiRequest | string")] request: JsValue,
    #[wasm_bindgen(unchecked_param_type = "(fraction: number) => void")] progress: &js_sys::Function,
    #[wasm_bindgen(unchecked_optional_param_type = "Pick<PackedSweep, \"status\" | \"values\">")] spare: JsValue,
    #[wasm_bindgen(unchecked_optional_param_type = "boolean")] keep: JsValue,
) -> Result<JsValue, JsError> {
    let req: crate::api::Request = from_js(&request, "request")?;
    let keep = match keep.as_bool() {
        Some(k) => k,
        None if keep.is_undefined() || keep.is_null() => false,
        None => return Err(error("keep", "must be true, false or undefined")),
    };
    let mut report = |f: f64| {
        let _ = progress.call1(&JsValue::NULL, &JsValue::from_f64(f));
    };
    let packed = if keep {
        // A progress callback that calls back in finds the cache in use
        // and runs without it.
        KEPT.with(|kept| match kept.try_borrow_mut() {
            Ok(mut cache) => crate::api::run_sweep_packed(&req, &mut report, Some(&mut cache)),
            Err(_) => crate::api::run_sweep_packed(&req, &mut report, None),
        })
    } else {
        crate::api::run_sweep_packed(&req, &mut report, None)
    };
    packed_to_js(&packed.map_err(|e| api_error(&e))?, &spare)
}

thread_local! {
    /// The kinematics [`run_sweep_packed`] keeps when asked to (`keep`).
    static KEPT: std::cell::RefCell<crate::api::SweepCache> = std::cell::RefCell::new(crate::api::SweepCache::new());
}

/// `{meta, fields, status, values}` of a packed sweep, its arrays typed:
/// `spare`'s `status` and `values` (a packed sweep done with) when they
/// are of the right length, else new arrays.
///
/// A new array of megabytes costs its pages (4 ms for 5 MB in Chromium,
/// against 0.2 ms for filling one already in use), so a worker that gets
/// its last answer's arrays back fills them.
fn packed_to_js(packed: &crate::api::PackedSweep, spare: &JsValue) -> Result<JsValue, JsError> {
    let reuse = |key: &str, len: usize| {
        get(spare, key).filter(|a| {
            js_sys::Reflect::get(a, &JsValue::from_str("length")).ok().and_then(|n| n.as_f64()) == Some(len as f64)
        })
    };
    let status = match reuse("status", packed.status.len()).and_then(|a| a.dyn_into::<js_sys::Uint8Array>().ok()) {
        Some(a) => {
            a.copy_from(&packed.status);
            a
        }
        None => js_sys::Uint8Array::from(&packed.status[..]),
    };
    let values = match reuse("values", packed.values.len()).and_then(|a| a.dyn_into::<js_sys::Float64Array>().ok()) {
        Some(a) => {
            a.copy_from(&packed.values);
            a
        }
        None => js_sys::Float64Array::from(&packed.values[..]),
    };
    let out = js_sys::Object::new();
    let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&out, &JsValue::from_str(k), v).map(|_| ());
    set("meta", &to_js(&packed.meta)?).map_err(|_| error("", "cannot build the result"))?;
    let fields: js_sys::Array = packed.fields().into_iter().map(JsValue::from_str).collect();
    set("fields", &fields).map_err(|_| error("", "cannot build the result"))?;
    set("status", &status).map_err(|_| error("", "cannot build the result"))?;
    set("values", &values).map_err(|_| error("", "cannot build the result"))?;
    Ok(out.into())
}

/// Part `index` of `of` of a sweep request's cells as plain numbers (every
/// `of`-th block of 8 rows from block `index`), what one worker of a pool
/// computes: [`run_sweep_assembled`] makes the whole sweep of all the
/// parts. A worker can post the array as a transferable.
///
/// # Errors
///
/// The [`ApiError`](crate::api::ApiError) JSON; `task` when the request is not a sweep, `part`
/// unless `index < of`.
#[wasm_bindgen]
pub fn run_sweep_part(
    #[wasm_bindgen(unchecked_param_type = "ApiRequest | string")] request: JsValue,
    index: usize,
    of: usize,
) -> Result<js_sys::Float64Array, JsError> {
    let req: crate::api::Request = from_js(&request, "request")?;
    let part = crate::api::run_sweep_part(&req, index, of).map_err(|e| api_error(&e))?;
    Ok(js_sys::Float64Array::from(&part[..]))
}

/// [`run_sweep_packed`] assembled from `parts` (every part
/// [`run_sweep_part`] made of the same request, in any order): the blocks
/// recorded in grid order, then refined and checked, the same answer bit
/// for bit. Progress and `spare` as [`run_sweep_packed`]'s, progress over
/// the rows recorded.
///
/// # Errors
///
/// The [`ApiError`](crate::api::ApiError) JSON; `parts` when it is not an array or a block is
/// missing or twice, `parts[k]` when part `k` is not a `Float64Array` or
/// not one of this sweep's.
#[wasm_bindgen(unchecked_return_type = "PackedSweep")]
pub fn run_sweep_assembled(
    #[wasm_bindgen(unchecked_param_type = "ApiRequest | string")] request: JsValue,
    #[wasm_bindgen(unchecked_param_type = "Float64Array[]")] parts: JsValue,
    #[wasm_bindgen(unchecked_param_type = "(fraction: number) => void")] progress: &js_sys::Function,
    #[wasm_bindgen(unchecked_optional_param_type = "Pick<PackedSweep, \"status\" | \"values\">")] spare: JsValue,
) -> Result<JsValue, JsError> {
    let req: crate::api::Request = from_js(&request, "request")?;
    if !js_sys::Array::is_array(&parts) {
        return Err(error("parts", "must be an array of Float64Array parts"));
    }
    let parts = js_sys::Array::from(&parts)
        .iter()
        .enumerate()
        .map(|(k, p)| {
            p.dyn_into::<js_sys::Float64Array>()
                .map(|a| a.to_vec())
                .map_err(|_| error(&format!("parts[{k}]"), "must be a Float64Array"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut report = |f: f64| {
        let _ = progress.call1(&JsValue::NULL, &JsValue::from_f64(f));
    };
    let packed = crate::api::run_sweep_assembled(&req, &parts, &mut report).map_err(|e| api_error(&e))?;
    packed_to_js(&packed, &spare)
}

/// The names of a packed sweep's `fields` (what [`run_sweep_packed`]
/// made: some of [`PACKED_FIELDS`], in their order).
///
/// # Errors
/// `packed.fields` when it is not an array of field names.
pub(super) fn packed_field_names(fields: &JsValue) -> Result<Vec<&'static str>, JsError> {
    let bad = || error("packed.fields", "must be the array of field names run_sweep_packed made");
    if !js_sys::Array::is_array(fields) {
        return Err(bad());
    }
    js_sys::Array::from(fields)
        .iter()
        .map(|f| f.as_string().and_then(|name| PACKED_FIELDS.iter().copied().find(|n| *n == name)).ok_or_else(bad))
        .collect()
}

/// The grids of a packed sweep (see [`PackedSweep`](crate::api::PackedSweep): its `fields` one
/// after the other, NaN for `null`) that a heatmap of `fields` reads, put
/// into its meta; only those are copied out of JavaScript (the drawn field
/// and det for the IKS contour), the other grids stay empty. A field the
/// sweep did not compute (not packed) has no value in any cell.
pub(super) fn unpack(
    mut sweep: HeatmapData,
    status: Vec<u8>,
    values: &js_sys::Float64Array,
    packed: &[&str],
    fields: &[HeatmapField],
) -> Result<HeatmapData, JsError> {
    let cells =
        check_packed_lengths(sweep.u.count, sweep.v.count, packed.len(), status.len(), values.length() as usize)
            .map_err(|e| error(&format!("packed.{}", e.field), &e.message))?;
    sweep.status = status;
    for &field in fields {
        let into = sweep.grid_mut(field).ok_or_else(|| error("options.field", &format!("no grid {}", field.name())))?;
        *into = match packed.iter().position(|name| HeatmapField::from_name(name) == Some(field)) {
            Some(k) => {
                let grid = values.subarray((k * cells) as u32, ((k + 1) * cells) as u32).to_vec();
                grid.into_iter().map(|v| v.is_finite().then_some(v)).collect()
            }
            None => vec![None; cells],
        };
    }
    Ok(sweep)
}
