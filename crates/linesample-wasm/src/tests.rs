use super::*;

const TETRA_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

fn opts(json: &str) -> Options {
    Options::from_json(json).unwrap()
}

fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(bytes);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn rgba_is_the_cli_png_and_linear_the_film() {
    // The CLI writes its PNG with linesample_io::png_bytes; the RGB of `rgba` must be those
    // decoded bytes exactly, alpha 255, and `linear` the film's floats.
    for (name, _) in builtin::BUILTINS {
        for method in ["line", "point:4:random"] {
            let o = opts(&format!(
                r#"{{"width": 24, "height": 20, "method": "{method}"}}"#
            ));
            let got = render(Input::Builtin(name), &o).unwrap();
            let scene = source::load(&format!("builtin:{name}"), &o.load_options().unwrap())
                .unwrap()
                .scene;
            let image = linesample::render(
                &scene,
                &RenderOptions {
                    method: method.parse().unwrap(),
                    ..Default::default()
                },
                None,
            )
            .unwrap();
            let (w, h, rgb) = decode_png(&linesample_io::png_bytes(&image).unwrap());
            assert_eq!((got.width, got.height), (w, h));
            let got_rgb: Vec<u8> = got
                .rgba
                .chunks_exact(4)
                .flat_map(|p| p[..3].to_vec())
                .collect();
            assert_eq!(got_rgb, rgb, "{name} {method}");
            assert!(got.rgba.chunks_exact(4).all(|p| p[3] == 255));
            let film: Vec<f32> = image.pixels.iter().flatten().copied().collect();
            assert_eq!(got.linear, film, "{name} {method}");
        }
    }
}

#[test]
fn options_take_the_cli_names_and_defaults() {
    let o = opts("");
    assert_eq!(o.method().unwrap(), Method::Line);
    assert_eq!(o.filter().unwrap(), FilterSpec::default());
    let p = opts(r#"{"method": "point", "spp": 9, "sampler": "random"}"#);
    assert_eq!(
        p.method().unwrap(),
        "point:9:random".parse::<Method>().unwrap()
    );
    // A misspelt option is an error naming it, not silently a default.
    let e = Options::from_json(r#"{"metod": "line"}"#).unwrap_err();
    assert!(e.starts_with("options: unknown field `metod`"), "{e}");
    // The library's messages, after the option's name.
    let e = opts(r#"{"method": "nope"}"#).method().unwrap_err();
    let lib = "nope".parse::<Method>().unwrap_err().to_string();
    assert_eq!(e, format!("method: {lib}"));
    let e = opts(r#"{"filter": "box", "sigma": 0.3}"#)
        .filter()
        .unwrap_err();
    assert!(e.starts_with("filter: "), "{e}");
    // Switching the method changes the image.
    let a = render(
        Input::Builtin("starburst"),
        &opts(r#"{"width": 32, "height": 32}"#),
    );
    let b = render(
        Input::Builtin("starburst"),
        &opts(r#"{"width": 32, "height": 32, "method": "regular"}"#),
    );
    assert_ne!(a.unwrap().rgba, b.unwrap().rgba);
}

#[test]
fn shaping_options_reach_the_builtins() {
    let a = render(
        Input::Builtin("edge"),
        &opts(r#"{"width": 16, "height": 16}"#),
    )
    .unwrap();
    let b = render(
        Input::Builtin("edge"),
        &opts(r#"{"width": 16, "height": 16, "angle": 30}"#),
    )
    .unwrap();
    assert_ne!(a.linear, b.linear);
    let e = render(Input::Builtin("edge"), &opts(r#"{"orbit": [0, 0]}"#)).unwrap_err();
    assert!(e.starts_with("orbit: built-in scene 'edge'"), "{e}");
}

#[test]
fn meshes_render_from_bytes_and_the_orbit_moves_the_camera() {
    let mesh = Input::File {
        kind: FileKind::Obj,
        bytes: TETRA_OBJ.as_bytes(),
        companions: Companions::NONE,
    };
    let front = render(
        mesh,
        &opts(r#"{"width": 40, "height": 40, "shade": "headlight", "orbit": [30, 20]}"#),
    )
    .unwrap();
    assert!(front.linear.iter().any(|&v| v > 0.1), "the mesh is in view");
    let side = render(
        mesh,
        &opts(r#"{"width": 40, "height": 40, "shade": "headlight", "orbit": [120, 20]}"#),
    )
    .unwrap();
    assert!(side.linear.iter().any(|&v| v > 0.1), "the mesh is in view");
    assert_ne!(front.linear, side.linear);
    // Without an orbit, a mesh is framed by the default camera, as the CLI frames it.
    assert!(render(mesh, &opts(r#"{"width": 20, "height": 20}"#)).is_ok());
}

/// Issue 33: a positive elevation put the eye below the model, and STL (Z-up in the CLI's
/// views) was orbited as Y-up. The eye is now above along the file's up axis, with that
/// axis as the camera's up, and azimuth 0, elevation 0 looks along −Z as before (Y-up).
#[test]
fn the_orbit_looks_down_from_above_along_the_file_s_up_axis() {
    let eye_of = |kind: FileKind, bytes: &[u8], az: f64, el: f64| {
        let file = (kind, bytes, Companions::NONE);
        let req = orbit("m", file, az, el, CameraRequest::default()).unwrap();
        (req.eye.unwrap(), req.target.unwrap(), req.up.unwrap())
    };
    let (eye, target, up) = eye_of(FileKind::Obj, TETRA_OBJ.as_bytes(), 30.0, 20.0);
    assert!(eye[1] > target[1], "above: {eye:?} {target:?}");
    assert_eq!(up, [0.0, 1.0, 0.0]);
    let (eye, target, _) = eye_of(FileKind::Obj, TETRA_OBJ.as_bytes(), 30.0, -20.0);
    assert!(eye[1] < target[1], "below: {eye:?} {target:?}");
    let (eye, target, _) = eye_of(FileKind::Obj, TETRA_OBJ.as_bytes(), 0.0, 0.0);
    assert!(
        eye[2] > target[2] && (eye[0] - target[0]).abs() < 1e-12,
        "{eye:?}"
    );
    // An ASCII STL of the same tetrahedron: its up axis is +Z.
    let stl = "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n\
               endloop\nendfacet\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\n\
               vertex 1 0 0\nendloop\nendfacet\nendsolid t\n";
    let (eye, target, up) = eye_of(FileKind::Stl, stl.as_bytes(), 30.0, 20.0);
    assert!(eye[2] > target[2], "above along +Z: {eye:?} {target:?}");
    assert_eq!(up, [0.0, 0.0, 1.0]);
}

#[test]
fn a_broken_file_is_the_loaders_error_naming_it() {
    let bad = Input::File {
        kind: FileKind::Obj,
        bytes: b"v 0 0 0\nf 1 2 3\n",
        companions: Companions::NONE,
    };
    let e = render(bad, &opts(r#"{"name": "broken.obj"}"#)).unwrap_err();
    let lib = linesample_mesh::load_bytes("broken.obj", FileKind::Obj, b"v 0 0 0\nf 1 2 3\n")
        .unwrap_err()
        .to_string();
    assert_eq!(e, lib);
    assert!(e.starts_with("broken.obj: line 2"), "{e}");
    let e = render(
        Input::File {
            kind: FileKind::Scene,
            bytes: b"{\"width\": 4,",
            companions: Companions::NONE,
        },
        &Options::default(),
    )
    .unwrap_err();
    assert!(e.starts_with("the JSON scene: "), "{e}");
    assert!(Input::from_kind("png", b"", Companions::NONE).is_err());
}

#[test]
fn a_render_too_large_for_the_page_is_refused_up_front() {
    let e = render(
        Input::Builtin("edge"),
        &opts(r#"{"width": 16000, "height": 16000}"#),
    )
    .unwrap_err();
    assert!(
        e.contains("more than the 2048 MiB a web page may use"),
        "{e}"
    );
}

#[test]
fn the_catalog_lists_the_registries() {
    let c: serde_json::Value = serde_json::from_str(&catalog()).unwrap();
    let names = |key: &str| -> Vec<String> {
        c[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["name"].as_str().unwrap().to_string())
            .collect()
    };
    // The registry's names, then the directed forms (issue 33: the menu lacked them), each a
    // method string that parses.
    let methods = names("methods");
    let registry: Vec<_> = METHODS.iter().map(|m| m.name).collect();
    assert_eq!(&methods[..registry.len()], &registry[..]);
    for m in ["line:4", "line:4:stochastic", "line:corrected:4"] {
        assert!(methods.iter().any(|n| n == m), "{m} in {methods:?}");
    }
    for m in &methods {
        m.parse::<linesample::Method>().unwrap();
    }
    // Every built-in, the textured one too, which the page opens as the CLI does.
    let mut scenes: Vec<_> = builtin::BUILTINS.iter().map(|b| b.0).collect();
    scenes.extend(builtin::TEXTURED_BUILTINS.iter().map(|b| b.0));
    assert_eq!(names("scenes"), scenes);
    render(
        Input::Builtin("texture-checker"),
        &opts(r#"{"width": 16, "height": 8}"#),
    )
    .unwrap();
    assert_eq!(c["scenes"][1]["count"], true); // starburst reads its spike count
    assert_eq!(c["scenes"][0]["count"], false); // edge does not
}

#[test]
fn scale_resizes_as_the_cli_does() {
    // `scale` is the CLI's `--scale`: the picture at another resolution, content and all.
    let scaled = render(
        Input::Builtin("checker"),
        &opts(r#"{"width": 20, "height": 16, "scale": 2}"#),
    )
    .unwrap();
    assert_eq!((scaled.width, scaled.height), (40, 32));
    let e = render(Input::Builtin("checker"), &opts(r#"{"scale": 0}"#)).unwrap_err();
    assert!(
        e.starts_with("scale: must be a finite number above 0"),
        "{e}"
    );
}

/// Issue 33: the page read only the first dropped file, so an OBJ's material library (or a
/// glTF's buffer) could not be shown. Handed over beside it, the MTL colours the faces, and
/// the orbit frames a glTF whose geometry is in its `.bin`.
#[test]
fn files_handed_over_beside_a_mesh_are_read() {
    let obj = format!("mtllib tetra.mtl\nusemtl red\n{TETRA_OBJ}");
    let mtl = b"newmtl red\nKd 1 0 0\n";
    let o = opts(r#"{"width": 32, "height": 32, "name": "tetra.obj"}"#);
    let alone = Input::from_kind("obj", obj.as_bytes(), Companions::NONE).unwrap();
    let white = render(alone, &o).unwrap();
    assert!(
        white.warnings[0].contains("material library 'tetra.mtl' not loaded"),
        "{:?}",
        white.warnings
    );
    let packed = [&b"x"[..], mtl].concat();
    let index = format!(r#"[["notes.txt", 1], ["tetra.mtl", {}]]"#, mtl.len());
    let files = unpack_files(&index, &packed).unwrap();
    let with = Input::from_kind("obj", obj.as_bytes(), Companions::new(&files)).unwrap();
    let red = render(with, &o).unwrap();
    assert!(red.warnings.is_empty(), "{:?}", red.warnings);
    let lit = |r: &Rendered, k: usize| r.linear.chunks(3).map(|p| p[k]).fold(0f32, f32::max);
    assert!(lit(&white, 1) > 0.5 && lit(&red, 0) > 0.5, "both in view");
    assert_eq!(lit(&red, 1), 0.0, "red faces have no green");

    // A glTF triangle whose positions are in an external buffer, orbited.
    let data: Vec<u8> = [0f32, 0., 0., 1., 0., 0., 0., 1., 0.5]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let gltf = serde_json::json!({
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": data.len(), "uri": "tri.bin"}],
        "bufferViews": [{"buffer": 0, "byteLength": data.len()}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0.5]}],
    })
    .to_string();
    let files = [("tri.bin", data.as_slice())];
    let input = Input::from_kind("gltf", gltf.as_bytes(), Companions::new(&files)).unwrap();
    let out = render(
        input,
        &opts(r#"{"width": 24, "height": 24, "orbit": [10, 30]}"#),
    )
    .unwrap();
    assert!(
        out.linear.iter().any(|&v| v > 0.5),
        "the triangle is in view"
    );
    let alone = Input::from_kind("gltf", gltf.as_bytes(), Companions::NONE).unwrap();
    let e = render(alone, &opts(r#"{"orbit": [10, 30]}"#)).unwrap_err();
    assert!(e.contains("cannot read 'tri.bin'"), "{e}");
}

#[test]
fn the_files_packing_is_checked() {
    assert_eq!(unpack_files("", b"").unwrap(), vec![]);
    let two = unpack_files(r#"[["a", 1], ["b/c", 2]]"#, b"xyz").unwrap();
    assert_eq!(two, vec![("a", &b"x"[..]), ("b/c", &b"yz"[..])]);
    let e = unpack_files(r#"[["a", 4]]"#, b"xyz").unwrap_err();
    assert_eq!(e, "files: 'a' claims 4 bytes, more than the 3 left");
    let e = unpack_files(r#"[["a", 1]]"#, b"xyz").unwrap_err();
    assert_eq!(e, "files: 2 bytes beyond the files listed");
    assert!(unpack_files("[1]", b"").unwrap_err().starts_with("files: "));
    let files = [("a.png", &b""[..])];
    let e = Input::from_kind("builtin", b"edge", Companions::new(&files)).unwrap_err();
    assert_eq!(e, "files: a built-in scene reads no other files");
}
