//! Panic hook: keep the last panic message so JS can show it after catching the trap.

use std::cell::RefCell;
use wasm_bindgen::prelude::*;

thread_local! {
    static LAST: RefCell<Option<String>> = const { RefCell::new(None) };
}

#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        let msg = info.to_string();
        web_sys::console::error_1(&JsValue::from_str(&format!("cagelab panic: {msg}")));
        LAST.with(|l| *l.borrow_mut() = Some(msg));
    }));
}

/// The message of the last Rust panic (and clears it), or undefined.
#[wasm_bindgen]
pub fn last_panic() -> Option<String> {
    LAST.with(|l| l.borrow_mut().take())
}

/// Deliberately panics: used by tests to check that a panic is caught and reported.
#[wasm_bindgen]
pub fn debug_panic() {
    panic!("deliberate test panic");
}
