//! Arbitrary bytes into the OBJ loader: it must never panic, and whatever
//! loads must save and load again to the same drawing.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pnp_sketch::format;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(drawing) = format::from_obj_str(text, "fuzz.obj") {
        let saved = format::to_json_string(&drawing);
        let again = format::from_json_str(&saved, "again.json");
        assert_eq!(again.ok().as_ref(), Some(&drawing));
    }
});
