//! The JSON Schema in docs/ describes the fields the parser accepts.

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
            "triangles": [{"v": [[0,0,0],[1,0,0],[0,1,0]], "colors": [[1,1,1],[1,1,1],[1,1,1]]}],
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
