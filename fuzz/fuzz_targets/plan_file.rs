//! Plan-file loading, as `verify` does it: any text either loads, and then passes or fails
//! the re-check against its own task (`PlanFile::check`), or gives an error naming a field and
//! a reason, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use twopalm::plan::PlanFile;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let checked = PlanFile::from_json(text).and_then(|file| file.check().map(|_| ()));
    if let Err(e) = checked {
        assert!(!e.field().is_empty(), "an error without a field: {e}");
    }
});
