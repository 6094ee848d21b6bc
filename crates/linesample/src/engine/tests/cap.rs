//! The piece cap ([`crate::visibility::cap`]) through the renderer: which engine runs it,
//! that a cap no sample reaches changes no bit, that methods keeping one surface per sample
//! ignore it, and that on a deep scene the error it adds falls as the cap grows.

use super::*;
use crate::metrics::rmse;
use crate::visibility::cap::PieceCap;

/// The methods a cap changes, with the gaussian filter all of them take.
const CAPPED: [&str; 5] = [
    "line",
    "line:corrected",
    "line:4",
    "analytic",
    "line:hybrid",
];

fn deep(count: u32, side: u32) -> Scene {
    deep_scene(count, side, side)
}

fn capped(frame: &Frame, method: Method, engine: Option<Engine>, cap: u32) -> Image {
    Renderer::with_cap(frame, method, engine, 3, PieceCap::new(cap))
        .unwrap()
        .render(None)
}

/// A cap at least the scene's triangle count never drops a segment or a triangle: the
/// image is the pixel engine's, bit for bit, for every capped method, on the starburst
/// (thin triangles, vertices in footprints) and a small deep scene.
#[test]
fn a_cap_no_sample_reaches_changes_no_bit() {
    for scene in [starburst(), deep(60, 20)] {
        let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
        let n = scene.triangles.len() as u32;
        for m in CAPPED {
            let method: Method = m.parse().unwrap();
            let exact = Renderer::new(&frame, method, Some(Engine::Pixel), 3)
                .unwrap()
                .render(None);
            assert_eq!(capped(&frame, method, None, n).pixels, exact.pixels, "{m}");
        }
    }
}

/// `regular` and `point:N` keep one surface per sample: a cap of 1 leaves them as they
/// are, on their own default engines.
#[test]
fn a_cap_leaves_one_surface_methods_alone() {
    let scene = deep(200, 24);
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    for method in [Method::Regular, point(4), grid(4)] {
        let plain = Renderer::new(&frame, method, None, 3).unwrap().render(None);
        assert_eq!(
            capped(&frame, method, None, 1).pixels,
            plain.pixels,
            "{method}"
        );
    }
}

/// A capped line method runs on the pixel engine by default; asking for the scanline
/// engine is refused by name, before any work.
#[test]
fn a_capped_line_render_refuses_the_scanline_engine() {
    let frame = Frame::new(&starburst(), &FilterSpec::default()).unwrap();
    for m in ["line", "line:corrected", "line:hybrid"] {
        let method: Method = m.parse().unwrap();
        let err = Renderer::with_cap(&frame, method, Some(Engine::Scanline), 3, PieceCap::new(4))
            .unwrap_err();
        assert!(matches!(err, MethodError::CapEngine { .. }), "{m}: {err}");
        assert!(err.to_string().contains("scanline"), "{err}");
    }
}

/// On a deep scene (about 40 triangles over each point) a cap drops visible surfaces, and
/// the error it adds against the uncapped render falls as the cap grows: each doubling
/// at least does not raise it by more than 10 % (a farther surface kept can only replace
/// what showed through, but per pixel the two need not be ordered), and 16 is well below 2.
#[test]
fn the_error_a_cap_adds_falls_as_it_grows() {
    let scene = deep(300, 32);
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    for m in ["line", "analytic"] {
        let method: Method = m.parse().unwrap();
        let exact = Renderer::new(&frame, method, Some(Engine::Pixel), 3)
            .unwrap()
            .render(None);
        let errors: Vec<f64> = [2, 4, 8, 16]
            .iter()
            .map(|&k| rmse(&capped(&frame, method, None, k), &exact).unwrap())
            .collect();
        assert!(
            errors[0] > 0.0,
            "{m}: a cap of 2 dropped nothing seen: {errors:?}"
        );
        for w in errors.windows(2) {
            assert!(w[1] <= 1.1 * w[0], "{m}: {errors:?}");
        }
        assert!(errors[3] < 0.25 * errors[0], "{m}: {errors:?}");
    }
}
