//! The wasm exports a page's worker pool calls, under Node
//! (`wasm-bindgen-test-runner`): a sweep's parts (`run_sweep_part`, each a
//! `Float64Array`) assembled by `run_sweep_assembled` are `run_sweep_packed`
//! bit for bit — meta, statuses and the bits of every value — in any order
//! and for any number of parts; parts that are not typed arrays are
//! refused by name; a spare packed sweep's arrays are filled when they
//! fit and left alone when they do not; with `keep`, a tolerance change is
//! answered from the kept kinematics bit for bit.

#![cfg(target_arch = "wasm32")]

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

fn js(text: &str) -> JsValue {
    js_sys::JSON::parse(text).unwrap()
}

fn get(o: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(o, &k.into()).unwrap()
}

/// A packed sweep as text and bits: meta as JSON, the statuses, the values' bits.
fn fingerprint(packed: &JsValue) -> (String, Vec<u8>, Vec<u64>) {
    let meta = js_sys::JSON::stringify(&get(packed, "meta")).unwrap().as_string().unwrap();
    let status = get(packed, "status").dyn_into::<js_sys::Uint8Array>().unwrap().to_vec();
    let values = get(packed, "values").dyn_into::<js_sys::Float64Array>().unwrap().to_vec();
    (meta, status, values.iter().map(|x| x.to_bits()).collect())
}

fn error_field(e: wasm_bindgen::JsError) -> String {
    let text = get(&JsValue::from(e), "message").as_string().unwrap();
    get(&js(&text), "field").as_string().unwrap()
}

/// Zαβ with a spec (its refinement and exact checks run in the assembly), 37 rows: 5 blocks.
const REQUEST: &str = r#"{"task": {"sweep": {"mode": ["z", "alpha", "beta"], "fixedValue": 0.2,
    "u": {"min": -0.6, "max": 0.6, "count": 23}, "v": {"min": -0.6, "max": 0.6, "count": 37},
    "poseSpec": {"alpha": 1e-4, "beta": 1e-4}}}}"#;

#[wasm_bindgen_test]
fn assembled_parts_are_the_packed_sweep_bit_for_bit() {
    let none = js_sys::Function::new_no_args("");
    let whole = psp3::wasm::run_sweep_packed(js(REQUEST), &none, JsValue::UNDEFINED, JsValue::UNDEFINED).unwrap();
    assert!(fingerprint(&whole).1.contains(&0), "no reachable cell");
    for of in [1, 2, 3, 7] {
        // In reverse: the order of the parts does not matter.
        let parts = js_sys::Array::new();
        for k in (0..of).rev() {
            parts.push(&psp3::wasm::run_sweep_part(js(REQUEST), k, of).unwrap());
        }
        let seen = js_sys::Array::new();
        let record = js_sys::Function::new_with_args("f", "this.push(f)").bind0(&seen);
        let assembled =
            psp3::wasm::run_sweep_assembled(js(REQUEST), parts.into(), &record, JsValue::UNDEFINED).unwrap();
        assert!(fingerprint(&assembled) == fingerprint(&whole), "{of} parts differ from the packed sweep");
        assert_eq!(seen.pop().as_f64(), Some(1.0), "{of} parts: progress ends at 1");
    }
}

#[wasm_bindgen_test]
fn parts_that_are_not_typed_arrays_are_refused_by_name() {
    let none = js_sys::Function::new_no_args("");
    let part = psp3::wasm::run_sweep_part(js(REQUEST), 0, 2).unwrap();
    let e = psp3::wasm::run_sweep_assembled(js(REQUEST), js(r#"{"a": 1}"#), &none, JsValue::UNDEFINED).unwrap_err();
    assert_eq!(error_field(e), "parts");
    let parts = js_sys::Array::of2(&part, &js("[1, 2]"));
    let e = psp3::wasm::run_sweep_assembled(js(REQUEST), parts.into(), &none, JsValue::UNDEFINED).unwrap_err();
    assert_eq!(error_field(e), "parts[1]");
    // A missing part: the core names `parts`.
    let e = psp3::wasm::run_sweep_assembled(js(REQUEST), js_sys::Array::of1(&part).into(), &none, JsValue::UNDEFINED)
        .unwrap_err();
    assert_eq!(error_field(e), "parts");
    let e = psp3::wasm::run_sweep_part(js(REQUEST), 2, 2).unwrap_err();
    assert_eq!(error_field(e), "part");
}

#[wasm_bindgen_test]
fn a_spare_sweeps_arrays_are_filled_when_they_fit() {
    let none = js_sys::Function::new_no_args("");
    let want = psp3::wasm::run_sweep_packed(js(REQUEST), &none, JsValue::UNDEFINED, JsValue::UNDEFINED).unwrap();
    // A spare of the same grid, its arrays overwritten with junk first.
    let spare = psp3::wasm::run_sweep_packed(js(REQUEST), &none, JsValue::UNDEFINED, JsValue::UNDEFINED).unwrap();
    get(&spare, "values").dyn_into::<js_sys::Float64Array>().unwrap().fill(-7.0, 0, u32::MAX);
    get(&spare, "status").dyn_into::<js_sys::Uint8Array>().unwrap().fill(9, 0, u32::MAX);
    let again = psp3::wasm::run_sweep_packed(js(REQUEST), &none, spare.clone(), JsValue::UNDEFINED).unwrap();
    for key in ["status", "values"] {
        assert!(js_sys::Object::is(&get(&again, key), &get(&spare, key)), "{key}: the spare's array is not reused");
    }
    assert!(fingerprint(&again) == fingerprint(&want), "the filled spare differs from a fresh sweep");
    // The assembled sweep fills a spare too.
    let parts = js_sys::Array::of2(
        &psp3::wasm::run_sweep_part(js(REQUEST), 0, 2).unwrap(),
        &psp3::wasm::run_sweep_part(js(REQUEST), 1, 2).unwrap(),
    );
    let assembled = psp3::wasm::run_sweep_assembled(js(REQUEST), parts.into(), &none, again.clone()).unwrap();
    assert!(js_sys::Object::is(&get(&assembled, "values"), &get(&again, "values")));
    assert!(fingerprint(&assembled) == fingerprint(&want));
    // A spare of another grid is left alone: new arrays, the spare's unchanged.
    let small = REQUEST.replace(r#""count": 37"#, r#""count": 5"#);
    let before = fingerprint(&spare);
    let other = psp3::wasm::run_sweep_packed(js(&small), &none, spare.clone(), JsValue::UNDEFINED).unwrap();
    for key in ["status", "values"] {
        assert!(!js_sys::Object::is(&get(&other, key), &get(&spare, key)), "{key}: a spare of another size was used");
    }
    assert!(fingerprint(&spare) == before, "a spare that does not fit was written to");
    assert_eq!(get(&other, "status").dyn_into::<js_sys::Uint8Array>().unwrap().length(), 23 * 5);
}

/// `keep`: a sweep that changes only its tolerances or its spec's values
/// after a kept one is the sweep without `keep`, bit for bit; `keep` that
/// is not a boolean is refused by name.
#[wasm_bindgen_test]
fn a_kept_sweeps_kinematics_answer_a_tolerance_change_bit_for_bit() {
    let none = js_sys::Function::new_no_args("");
    let keep = JsValue::TRUE;
    let first = psp3::wasm::run_sweep_packed(js(REQUEST), &none, JsValue::UNDEFINED, keep.clone()).unwrap();
    let fresh = psp3::wasm::run_sweep_packed(js(REQUEST), &none, JsValue::UNDEFINED, JsValue::UNDEFINED).unwrap();
    assert!(fingerprint(&first) == fingerprint(&fresh), "a kept sweep differs from one not kept");
    let changed = [
        REQUEST.replace(r#""fixedValue": 0.2,"#, r#""fixedValue": 0.2, "actuatorTolerance": [2e-3, 1e-4, 5e-4],"#),
        REQUEST.replace(r#""alpha": 1e-4, "beta": 1e-4"#, r#""alpha": 3e-5, "z": 2e-5"#),
        REQUEST.replace(r#""fixedValue": 0.2,"#, r#""fixedValue": 0.21,"#),
        REQUEST.to_string(),
    ];
    for r in &changed {
        let kept = psp3::wasm::run_sweep_packed(js(r), &none, JsValue::UNDEFINED, keep.clone()).unwrap();
        let fresh = psp3::wasm::run_sweep_packed(js(r), &none, JsValue::UNDEFINED, JsValue::FALSE).unwrap();
        assert!(fingerprint(&kept) == fingerprint(&fresh), "kept and fresh differ for {r}");
    }
    let refused = psp3::wasm::run_sweep_packed(js(REQUEST), &none, JsValue::UNDEFINED, JsValue::from_str("yes"));
    assert_eq!(error_field(refused.unwrap_err()), "keep");
}
