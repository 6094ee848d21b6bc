//! Fuzz target: random triangle soups (pixel space, perspective, orthographic; line and
//! regular methods) either fail validation or render finite pixels.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Some(img) = linesample_mesh::fuzz_support::soup(data) {
        assert!(img.pixels.iter().flatten().all(|v| v.is_finite()));
    }
});
