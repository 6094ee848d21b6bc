//! Shared by the cargo-fuzz targets (`fuzz/`) and the corpus replay test: how each target
//! turns its input bytes into a call, so a replay runs exactly what the fuzzer ran.

use crate::{gltf_file, obj, ply, stl, LoadError, Mesh};
use linesample::camera::CameraDesc;
use linesample::scene::TriangleDesc;
use linesample::{render, Method, RenderOptions, Scene, SceneDesc};
use std::path::Path;

/// The JSON scene parser and validator of the core (text that is not UTF-8 is refused as
/// the loader does).
pub fn json(data: &[u8]) -> bool {
    match std::str::from_utf8(data) {
        Ok(text) => Scene::from_json(text).is_ok(),
        Err(_) => false,
    }
}

/// The OBJ loader, with every material library read as the input itself.
pub fn obj(data: &[u8]) -> Result<Mesh, LoadError> {
    let mtl = |_: &str| Ok(data.to_vec());
    obj::parse(data, Path::new("fuzz.obj"), &mtl)
}

/// The glTF / GLB loader; external buffers are not available.
pub fn gltf(data: &[u8]) -> Result<Mesh, LoadError> {
    let none = |_: &str, _: u64| Err("no external files while fuzzing".to_string());
    gltf_file::parse(data, Path::new("fuzz.gltf"), &none)
}

/// The PLY loader.
pub fn ply(data: &[u8]) -> Result<Mesh, LoadError> {
    ply::parse(data, Path::new("fuzz.ply"))
}

/// The STL loader.
pub fn stl(data: &[u8]) -> Result<Mesh, LoadError> {
    stl::parse(data, Path::new("fuzz.stl"))
}

/// The texture image decoder (PNG, JPEG) with the default sampler.
pub fn texture(data: &[u8]) -> Result<linesample::texture::Texture, String> {
    crate::texture_file::decode(data, linesample::texture::Sampler::default())
}

/// A triangle soup from bytes: byte 0 picks the camera (none, perspective, orthographic)
/// and the method, the rest are little-endian f32 triples for vertices (nine per triangle)
/// and the colour. Returns `None` when the soup does not validate. Renders 12×10.
pub fn soup(data: &[u8]) -> Option<linesample::Image> {
    let (&mode, rest) = data.split_first()?;
    let f: Vec<f64> = rest
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64)
        .collect();
    let triangles: Vec<TriangleDesc> = f
        .chunks_exact(12)
        .take(64)
        .map(|t| {
            TriangleDesc::flat(
                [[t[0], t[1], t[2]], [t[3], t[4], t[5]], [t[6], t[7], t[8]]],
                [t[9].abs(), t[10].abs(), t[11].abs()],
            )
        })
        .collect();
    let camera = match mode % 3 {
        0 => None,
        1 => Some(CameraDesc::Perspective {
            eye: [0.0, 0.0, 3.0],
            target: [0.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            fov_y_deg: 60.0,
            near: Some(0.1),
        }),
        _ => Some(CameraDesc::Orthographic {
            eye: [0.0, 0.0, 3.0],
            target: [0.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            height: 4.0,
        }),
    };
    let desc = SceneDesc {
        width: 12,
        height: 10,
        background: [0.0; 3],
        cull_backfaces: camera.is_some() && mode & 8 != 0,
        camera,
        triangles,
        meshes: Vec::new(),
    };
    let scene = desc.validate().ok()?;
    let method = if mode & 4 != 0 {
        Method::Regular
    } else {
        Method::Line
    };
    render(
        &scene,
        &RenderOptions {
            method,
            ..Default::default()
        },
        None,
    )
    .ok()
}
