//! A scene's numbers read from JSON are the numbers written (issue 33 item 9: a scene given
//! to Python as float64 arrays rendered up to 4.5e-17 away from the same scene read from a
//! JSON file). Every float written in its shortest round-trip form (Rust's `Display`, and
//! Python's `repr`, which JSON writers use) must parse back to the same bits, which
//! serde_json does only with its `float_roundtrip` feature (its default parser can be an
//! ulp off). A test build also has it through `jsonschema`, a dev-dependency, so this test
//! passed while the CLI and Python builds, without dev-dependencies, were an ulp off: the
//! test that failed before the library asked for the feature itself is Python's
//! `test_arbitrary_doubles_give_the_json_scene_bit_for_bit` (a release build); this one
//! keeps the property stated beside the library.

use linesample::scene::SceneDesc;

/// A deterministic stream of doubles over many magnitudes (xorshift64*).
fn doubles(n: usize) -> Vec<f64> {
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    (0..n)
        .map(|_| {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            let r = s.wrapping_mul(0x2545_F491_4F6C_DD1D);
            let unit = (r >> 11) as f64 / (1u64 << 53) as f64;
            let exp = ((r & 31) as i32) - 12;
            (unit * 2.0 - 1.0) * 2f64.powi(exp)
        })
        .collect()
}

#[test]
fn json_numbers_read_back_bit_for_bit() {
    let xs = doubles(20_000);
    let mut wrong = 0;
    for &x in &xs {
        let back: f64 = serde_json::from_str(&format!("{x}")).unwrap();
        if back.to_bits() != x.to_bits() {
            wrong += 1;
        }
    }
    assert_eq!(
        wrong,
        0,
        "{wrong} of {} doubles changed on the way through JSON",
        xs.len()
    );
}

#[test]
fn a_scene_s_vertices_and_colours_are_the_numbers_written() {
    let xs = doubles(9 * 200 + 9 * 200);
    let (v, c) = xs.split_at(9 * 200);
    let mut json = String::from(r#"{"width": 8, "height": 8, "triangles": ["#);
    for k in 0..200 {
        let p = |i: usize| {
            format!(
                "[{}, {}, {}]",
                v[9 * k + 3 * i],
                v[9 * k + 3 * i + 1],
                v[9 * k + 3 * i + 2]
            )
        };
        let q = |i: usize| {
            let f = |x: f64| x.abs();
            format!(
                "[{}, {}, {}]",
                f(c[9 * k + 3 * i]),
                f(c[9 * k + 3 * i + 1]),
                f(c[9 * k + 3 * i + 2])
            )
        };
        if k > 0 {
            json.push(',');
        }
        json.push_str(&format!(
            r#"{{"v": [{}, {}, {}], "colors": [{}, {}, {}]}}"#,
            p(0),
            p(1),
            p(2),
            q(0),
            q(1),
            q(2)
        ));
    }
    json.push_str("]}");
    let desc: SceneDesc = serde_json::from_str(&json).unwrap();
    for (k, t) in desc.triangles.iter().enumerate() {
        for i in 0..3 {
            for a in 0..3 {
                assert_eq!(
                    t.v[i][a].to_bits(),
                    v[9 * k + 3 * i + a].to_bits(),
                    "triangle {k}"
                );
                let want = c[9 * k + 3 * i + a].abs();
                assert_eq!(
                    t.colors.unwrap()[i][a].to_bits(),
                    want.to_bits(),
                    "triangle {k}"
                );
            }
        }
    }
}
