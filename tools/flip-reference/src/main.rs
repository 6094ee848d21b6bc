//! Reference LDR-FLIP values from NVIDIA's C++ implementation (through `nv-flip`).
//!
//! Reads, as whitespace-separated decimal text: `ppd width height`, then the reference
//! image's `width·height·3` sRGB bytes, then the test image's. Prints the mean FLIP and the
//! per-pixel map (`index value`). `gen.py CASE` writes the inputs of the tests:
//! `python3 gen.py p2 | cargo run --release`.
use std::io::Read;
fn main() {
    // nv_flip::flip(reference, test, ppd)
    let mut s = String::new();
    std::io::stdin().read_to_string(&mut s).unwrap();
    let mut it = s.split_whitespace().map(|t| t.parse::<f64>().unwrap());
    let ppd = it.next().unwrap() as f32;
    let w = it.next().unwrap() as u32;
    let h = it.next().unwrap() as u32;
    let n = (w * h * 3) as usize;
    let a: Vec<u8> = (0..n).map(|_| it.next().unwrap() as u8).collect();
    let b: Vec<u8> = (0..n).map(|_| it.next().unwrap() as u8).collect();
    let ia = nv_flip::FlipImageRgb8::with_data(w, h, &a);
    let ib = nv_flip::FlipImageRgb8::with_data(w, h, &b);
    let e = nv_flip::flip(ia, ib, ppd);
    let v = e.to_vec();
    let mean: f64 = v.iter().map(|&x| x as f64).sum::<f64>() / v.len() as f64;
    println!("mean {mean:.9}");
    for (k, x) in v.iter().enumerate() { println!("{k} {x:.9}"); }
}
