//! Fuzz target: texture image decoding (PNG, JPEG) must return Ok or Err on any bytes, never
//! panic, hang or allocate past the size check.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = linesample_mesh::fuzz_support::texture(data);
});
