//! Fuzz target: the stl loader must return Ok or Err on any bytes, never panic or hang.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = linesample_mesh::fuzz_support::stl(data);
});
