//! The JSON Schema in docs/ describes the fields the parser accepts.

use glam::DVec3;
use linesample::camera::CameraDesc;
use linesample::SceneDesc;
use serde_json::Value;

fn schema() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/scene.schema.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
    k.sort();
    k
}

#[test]
fn schema_lists_exactly_the_fields_a_full_scene_serializes() {
    let s = schema();
    let mut desc: SceneDesc = serde_json::from_str(
        r#"{"width": 2, "height": 2, "cull_backfaces": true,
            "camera": {"type": "perspective", "eye": [0,0,1], "target": [0,0,0], "up": [0,1,0], "fov_y_deg": 40, "near": 0.1},
            "triangles": [{"v": [[0,0,0],[1,0,0],[0,1,0]], "colors": [[1,1,1],[1,1,1],[1,1,1]],
                           "v_end": [[1,0,0],[2,0,0],[1,1,0]]}],
            "meshes": [{"path": "a.obj", "color": [1, 0, 0],
                        "transform": {"translate": [1,2,3], "rotate_deg": [0,90,0], "scale": [1,1,1]}},
                       {"path": "b.glb", "transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}"#,
    )
    .unwrap();
    let full: Value = serde_json::to_value(&desc).unwrap();
    assert_eq!(keys(&s["properties"]), keys(&full));
    assert_eq!(
        keys(&s["$defs"]["triangle"]["properties"]),
        keys(&full["triangles"][0])
    );
    assert_eq!(
        keys(&s["$defs"]["mesh"]["properties"]),
        keys(&full["meshes"][0])
    );
    assert_eq!(
        keys(&s["$defs"]["trs"]["properties"]),
        keys(&full["meshes"][0]["transform"])
    );
    // The matrix form serializes as four rows of four.
    assert_eq!(
        full["meshes"][1]["transform"][3].as_array().unwrap().len(),
        4
    );
    assert_eq!(
        s["$defs"]["matrix"]["minItems"].as_u64(),
        Some(4),
        "the schema describes the matrix form"
    );
    assert_eq!(
        keys(&s["$defs"]["perspective"]["properties"]),
        keys(&full["camera"])
    );
    desc.camera = Some(CameraDesc::Orthographic {
        eye: [0.0; 3],
        target: [0.0, 0.0, -1.0],
        up: [0.0, 1.0, 0.0],
        height: 2.0,
    });
    let ortho: Value = serde_json::to_value(&desc).unwrap();
    assert_eq!(
        keys(&s["$defs"]["orthographic"]["properties"]),
        keys(&ortho["camera"])
    );
}

/// What the parser says of a document: accepted if it parses and validates. The core reads
/// no files, so each mesh is taken as read, standing for one triangle, and a document is
/// judged on its own text, as the schema judges it.
fn parser_accepts(doc: &Value) -> Result<(), String> {
    let desc = SceneDesc::from_json(&doc.to_string()).map_err(|e| e.to_string())?;
    let a_triangle = || linesample::scene::Triangle {
        v_end: None,
        v: [DVec3::ZERO, DVec3::X, DVec3::Y],
        colors: [DVec3::ONE; 3],
        tex: None,
    };
    let mesh_triangles = desc.meshes.iter().map(|_| a_triangle()).collect();
    desc.validate_with(mesh_triangles)
        .map(drop)
        .map_err(|e| e.to_string())
}

/// The schema and the parser agree on every document of a corpus that varies each field
/// across its boundaries (the schema accepted `"width": 8.0`, which the parser refused).
/// A few refusals depend on values together (a camera looking along its up vector, a
/// triangle with two equal vertices) and no schema can state them; they are listed apart
/// and must be valid for the schema and refused by the parser, so the list stays honest.
#[test]
fn the_schema_and_the_parser_agree_on_a_corpus_of_documents() {
    let validator = jsonschema::validator_for(&schema()).expect("the schema compiles");
    let tri = serde_json::json!({"v": [[0, 0, 0], [4, 0, 0], [0, 4, 0]]});
    let base = serde_json::json!({"width": 8, "height": 8, "triangles": [tri]});
    let cam = serde_json::json!({"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0],
                                 "up": [0, 1, 0], "fov_y_deg": 40});
    let edit = |doc: &Value, path: &[&str], value: Value| {
        let mut d = doc.clone();
        let mut at = &mut d;
        for key in &path[..path.len() - 1] {
            at = match key.parse::<usize>() {
                Ok(i) => &mut at[i],
                Err(_) => &mut at[*key],
            };
        }
        let last = path[path.len() - 1];
        match (last.strip_prefix('-'), last.parse::<usize>()) {
            (Some(key), _) => drop(at.as_object_mut().unwrap().remove(key)),
            (None, Ok(i)) => at[i] = value,
            (None, Err(_)) => at[last] = value,
        }
        d
    };
    let with = |path: &[&str], value: Value| edit(&base, path, value);
    let seen = edit(&base, &["camera"], cam.clone());
    let with_camera = |path: &[&str], value: Value| edit(&seen, path, value);
    use serde_json::json;
    let gone = Value::Null; // with a "-key" path, which removes the key
    let corpus = vec![
        base.clone(),
        with(&["width"], json!(8.0)),
        with(&["width"], json!(8.5)),
        with(&["width"], json!(0)),
        with(&["width"], json!(-1)),
        with(&["width"], json!(32768)),
        with(&["width"], json!(32769)),
        with(&["width"], json!("8")),
        with(&["height"], json!(1e3)),
        with(&["height"], json!(1.5)),
        with(&["-width"], gone.clone()),
        with(&["background"], json!([0.5, 0.5, 0.5])),
        with(&["background"], json!([-0.1, 0, 0])),
        with(&["background"], json!([0, 0])),
        with(&["background"], json!("black")),
        with(&["extra"], json!(1)),
        with(&["cull_backfaces"], json!(true)),
        with_camera(&["cull_backfaces"], json!(true)),
        with(&["cull_backfaces"], json!("yes")),
        with(&["triangles"], json!([])),
        with(&["-triangles"], gone.clone()),
        with(&["triangles", "0", "v"], json!([[0, 0, 0], [4, 0, 0]])),
        with(&["triangles", "0", "v", "0"], json!([0, 0])),
        with(&["triangles", "0", "color"], json!([1, 0.5, 0])),
        with(&["triangles", "0", "color"], json!([1, -0.5, 0])),
        with(&["triangles", "0", "colors"], json!(null)),
        with(
            &["triangles", "0", "colors"],
            json!([[1, 0, 0], [0, 1, 0], [0, 0, 1]]),
        ),
        with(&["triangles", "0", "colors"], json!([[1, 0, 0], [0, 1, 0]])),
        with(&["triangles", "0", "normal"], json!([0, 0, 1])),
        with(&["camera"], json!(null)),
        with(&["camera"], cam.clone()),
        with_camera(&["camera", "fov_y_deg"], json!(0)),
        with_camera(&["camera", "fov_y_deg"], json!(180)),
        with_camera(&["camera", "fov_y_deg"], json!(179.9)),
        with_camera(&["camera", "near"], json!(0)),
        with_camera(&["camera", "near"], json!(0.5)),
        with_camera(&["camera", "-up"], gone.clone()),
        with_camera(&["camera", "type"], json!("fisheye")),
        with(
            &["camera"],
            json!({"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0],
                                 "up": [0, 1, 0], "height": 4}),
        ),
        with(
            &["camera"],
            json!({"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0],
                                 "up": [0, 1, 0], "height": 0}),
        ),
        with(
            &["camera"],
            json!({"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0],
                                 "up": [0, 1, 0], "fov_y_deg": 40}),
        ),
        with(&["meshes"], json!([{"path": "a.obj"}])),
        with(&["meshes"], json!([{"path": "a.obj", "color": [1, 0, 0]}])),
        with(&["meshes"], json!([{"file": "a.obj"}])),
        with(
            &["meshes"],
            json!([{"path": "a.obj", "transform": {"translate": [1, 2, 3]}}]),
        ),
        with(
            &["meshes"],
            json!([{"path": "a.obj", "transform": {"shear": [1, 2, 3]}}]),
        ),
        with(
            &["meshes"],
            json!([{"path": "a.obj", "transform":
            [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]),
        ),
        with(
            &["meshes"],
            json!([{"path": "a.obj", "transform":
            [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}]),
        ),
    ];
    // A scene with meshes and no camera gets one framed by the loader (linesample-mesh), not
    // by the core's validation; give the mesh documents one, and an empty triangle list
    // (allowed when there are meshes).
    let corpus: Vec<Value> = corpus
        .into_iter()
        .map(|mut d| {
            if d.get("meshes").is_some() {
                d["camera"] = cam.clone();
                d["triangles"] = json!([]);
            }
            d
        })
        .collect();
    let mut accepted = 0;
    for doc in &corpus {
        let schema_says = validator.is_valid(doc);
        let parser_says = parser_accepts(doc);
        assert_eq!(
            schema_says,
            parser_says.is_ok(),
            "schema {} but parser {:?} for {doc}",
            if schema_says { "accepts" } else { "refuses" },
            parser_says
        );
        accepted += usize::from(schema_says);
    }
    // The corpus exercises both verdicts, not just one.
    assert!(
        accepted >= 15 && corpus.len() - accepted >= 15,
        "{accepted} of {}",
        corpus.len()
    );

    let beyond_the_schema = [
        with(
            &["triangles", "0", "v"],
            json!([[0, 0, 0], [4, 0, 0], [8, 0, 0]]),
        ),
        with(
            &["camera"],
            json!({"type": "perspective", "eye": [0, 5, 0], "target": [0, 0, 0],
                                 "up": [0, 1, 0], "fov_y_deg": 40}),
        ),
        with(
            &["camera"],
            json!({"type": "perspective", "eye": [0, 0, 0], "target": [0, 0, 0],
                                 "up": [0, 1, 0], "fov_y_deg": 40}),
        ),
        with(&["width"], json!(32768)).pipe(|mut d| {
            d["height"] = json!(32768);
            d
        }),
    ];
    for doc in &beyond_the_schema {
        assert!(validator.is_valid(doc), "{doc}");
        assert!(parser_accepts(doc).is_err(), "{doc}");
    }
}

/// `value.pipe(f)` is `f(value)`, to edit a document inline.
trait Pipe: Sized {
    fn pipe<T>(self, f: impl FnOnce(Self) -> T) -> T {
        f(self)
    }
}
impl Pipe for Value {}
