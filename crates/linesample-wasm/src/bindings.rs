//! The `#[wasm_bindgen]` exports: thin wrappers over [`crate::render`] and
//! [`crate::catalog`], called by `web/linesample.js`, which is the JS API.
//!
//! The macro expands to unsafe ABI shims, which is why this module alone allows unsafe code
//! (the crate denies it; see `Cargo.toml`). Nothing here is written with `unsafe`.
#![allow(unsafe_code)]

use linesample_mesh::Companions;
use wasm_bindgen::prelude::*;

/// A rendered image held on the wasm side until JS copies its arrays out.
#[wasm_bindgen]
pub struct Output {
    inner: crate::Rendered,
}

#[wasm_bindgen]
impl Output {
    /// Width in pixels.
    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.inner.width
    }

    /// Height in pixels.
    #[wasm_bindgen(getter)]
    pub fn height(&self) -> u32 {
        self.inner.height
    }

    /// 8-bit sRGB RGBA (a copy, as a `Uint8Array`).
    pub fn rgba(&self) -> Vec<u8> {
        self.inner.rgba.clone()
    }

    /// Linear RGB (a copy, as a `Float32Array`).
    pub fn linear(&self) -> Vec<f32> {
        self.inner.linear.clone()
    }

    /// The loaders' warnings.
    pub fn warnings(&self) -> Vec<String> {
        self.inner.warnings.clone()
    }
}

/// Renders a scene: `kind` is `builtin` (then `scene` is the name), `json`, `obj`, `gltf`,
/// `glb`, `ply` or `stl`; `options` is the JSON text of [`crate::Options`]; `files_index`
/// and `files` are the files handed over beside the scene ([`crate::unpack_files`]).
/// Errors are JS `Error`s whose message is the library's.
#[wasm_bindgen(js_name = render)]
pub fn render_js(
    kind: &str,
    scene: &[u8],
    options: &str,
    files_index: &str,
    files: &[u8],
) -> Result<Output, JsError> {
    let run = || -> Result<crate::Rendered, String> {
        let files = crate::unpack_files(files_index, files)?;
        let input = crate::Input::from_kind(kind, scene, Companions::new(&files))?;
        let options = crate::Options::from_json(options)?;
        crate::render(input, &options)
    };
    run()
        .map(|inner| Output { inner })
        .map_err(|e| JsError::new(&e))
}

#[wasm_bindgen]
extern "C" {
    /// `performance.now()`, in milliseconds (in a page and in a worker): `std::time` has no
    /// clock on `wasm32-unknown-unknown`.
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

/// For benchmarks: the milliseconds of each of `runs` renders of the request (scene loaded
/// once; each run is [`crate::Prepared::image`]: frame setup and the render, no sRGB
/// encoding or copies), after one warm-up render. What `linesample bench` times natively.
#[wasm_bindgen(js_name = timeRender)]
pub fn time_render(
    kind: &str,
    scene: &[u8],
    options: &str,
    files_index: &str,
    files: &[u8],
    runs: u32,
) -> Result<Vec<f64>, JsError> {
    let run = || -> Result<Vec<f64>, String> {
        let files = crate::unpack_files(files_index, files)?;
        let input = crate::Input::from_kind(kind, scene, Companions::new(&files))?;
        let prepared = crate::prepare(input, &crate::Options::from_json(options)?)?;
        prepared.image()?;
        (0..runs)
            .map(|_| {
                let t0 = performance_now();
                prepared.image().map(|_| performance_now() - t0)
            })
            .collect()
    };
    run().map_err(|e| JsError::new(&e))
}

/// [`crate::catalog`]: the methods, filters and built-in scenes, as JSON text.
#[wasm_bindgen(js_name = catalog)]
pub fn catalog_js() -> String {
    crate::catalog()
}
