//! PLY (the Stanford polygon format, ASCII and binary of either byte order), through the
//! `ply-rs-bw` crate.
//!
//! What is read:
//! - the `vertex` element: `x`, `y`, `z` (any numeric type), and a colour when it has `red`,
//!   `green` and `blue` (also `r`/`g`/`b` and `diffuse_red`/… as some scanners write);
//!   `alpha` is ignored; `nx`, `ny`, `nz` (checked finite) are the vertex normals for
//!   `--shade headlight` when every vertex has them (else normals are computed,
//!   [`crate::normals`]);
//! - the `face` element: its `vertex_indices` (or `vertex_index`) list, polygons triangulated
//!   by ear clipping like OBJ's ([`crate::triangulate`]), and a face colour (`red`, `green`,
//!   `blue`) when every face has one and the vertices have none;
//! - any other element (`edge`, `material`, `tristrips`, …) is read past and named in a
//!   warning.
//!
//! Colours: integer channels are divided by their type's maximum (255 for `uchar`, 65535 for
//! `ushort`) and float channels taken as they are; the code values are then decoded as sRGB
//! (IEC 61966-2-1, [`linesample::film::srgb_to_linear`]) because that is what scanners and
//! MeshLab write (8-bit display colours). Without colours, faces are white.
//!
//! Winding: faces are counter-clockwise seen from the front (outside), the convention of the
//! format's authors (Turk, "The PLY Polygon File Format", 1994) and of OBJ and glTF, and are
//! passed on in file order.
//!
//! A header line that is not UTF-8 (a Latin-1 comment) is decoded lossily with a warning
//! naming the line ([`crate::tolerant`]); a header line that starts with no keyword (free
//! text some old exporters write, "Created by …") is read as a comment, with a warning
//! naming the line.
//!
//! Hostile input: the header is parsed first and every element's declared count is checked
//! against the bytes after the header *before* any element is read: a binary element needs
//! at least the sum of its scalar sizes and list-count sizes per item, an ASCII one at least
//! two bytes per property (a digit and a separator). So a header that claims 10⁹ vertices in
//! a 1 kB file is an error, not an allocation. An element with no properties cannot be
//! bounded that way and is refused. Elements other than vertices and faces are read into a
//! zero-sized type, so they cost no memory.

use crate::triangulate::{triangulate, MAX_FACE_VERTICES};
use crate::{read_limited, LoadError, Mesh, TriangleSink};
use glam::DVec3;
use linesample::film::srgb_to_linear;
use linesample::scene::MAX_TRIANGLES;
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{
    ElementDef, Encoding, Header, Property, PropertyAccess, PropertyType, ScalarType,
};
use std::io::Cursor;
use std::path::Path;

/// Loads a `.ply` file.
pub fn load(path: &Path) -> Result<Mesh, LoadError> {
    let bytes = read_limited(path)?;
    parse(&bytes, path)
}

/// Parses PLY bytes; `path` names the file in errors.
pub fn parse(bytes: &[u8], path: &Path) -> Result<Mesh, LoadError> {
    parse_ply(bytes).map_err(|m| LoadError::new(path, m))
}

fn parse_ply(bytes: &[u8]) -> Result<Mesh, String> {
    if !bytes.starts_with(b"ply") {
        return Err("not a PLY file (it does not start with 'ply')".into());
    }
    let mut warnings = Vec::new();
    let fixed = readable_header(bytes, &mut warnings);
    let bytes: &[u8] = fixed.as_deref().unwrap_or(bytes);
    let mut reader = Cursor::new(bytes);
    let header = Parser::<Skipped>::new()
        .read_header(&mut reader)
        .map_err(|e| format!("PLY header: {}", plain_header_error(&e.to_string())))?;
    let body = bytes.len() as u64 - reader.position();
    check_counts(&header, body)?;
    let mut vertices: Vec<PlyVertex> = Vec::new();
    let mut faces: Vec<PlyFace> = Vec::new();
    for (name, element) in &header.elements {
        let what = |e: std::io::Error| format!("element '{name}': {}", plain_read_error(&e));
        match name.as_str() {
            "vertex" => {
                vertices = Parser::<PlyVertex>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(what)?;
            }
            "face" => {
                faces = Parser::<PlyFace>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(what)?;
            }
            _ => {
                Parser::<Skipped>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(what)?;
                warnings.push(format!(
                    "element '{name}' ({} item{}) skipped: only vertices and faces are drawn",
                    element.count,
                    if element.count == 1 { "" } else { "s" }
                ));
            }
        }
    }
    let mut sink = TriangleSink::default();
    build(&vertices, &faces, &mut sink)?;
    if faces.is_empty() && !vertices.is_empty() {
        warnings.push(format!(
            "no faces: {} vertices (a point cloud) have nothing to draw",
            vertices.len()
        ));
    }
    Ok(sink.into_mesh(warnings))
}

/// `ply-rs-bw`'s error reading an element in one plain line: its own sentence, without the
/// inner error's `Debug` dump (`Error { kind: UnexpectedEof, … }`), saying the file ends
/// early when that was the cause (issue 33).
fn plain_read_error(e: &std::io::Error) -> String {
    let text = e.to_string();
    let head = text.lines().next().unwrap_or("unreadable").trim();
    let head = head.trim_end_matches('.');
    if e.kind() == std::io::ErrorKind::UnexpectedEof
        || text.contains("UnexpectedEof")
        || text.contains("failed to fill whole buffer")
    {
        format!("{head}: the file ends early (truncated?)")
    } else {
        head.to_string()
    }
}

/// `ply-rs-bw`'s header error in one plain line: its own sentence and the offending line,
/// without the parser's `Debug` dump of what it expected (`ParseError { location: … }`).
fn plain_header_error(message: &str) -> String {
    let mut parts = message
        .split('\n')
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("Error:"));
    let head = parts.next().unwrap_or("unreadable");
    match parts.find_map(|l| l.strip_prefix("String:")) {
        Some(line) => format!(
            "{}: '{}'",
            head.trim_end_matches('.'),
            line.trim().trim_matches('\'')
        ),
        None => head.to_string(),
    }
}

/// The keywords a PLY header line may start with (Turk 1994, and `obj_info`).
const HEADER_KEYWORDS: [&str; 7] = [
    "ply",
    "format",
    "comment",
    "obj_info",
    "element",
    "property",
    "end_header",
];

/// The file with a header `ply-rs-bw` reads, which refuses a whole header that is not UTF-8
/// or has a line that is no keyword: the header decoded lossily when it is not UTF-8 (a
/// Latin-1 comment), and every line that does not start with a keyword (old exporters
/// write free text such as "Created by …" there) read as a comment, each with a warning
/// naming the line. `None` when nothing needs it or there is no `end_header` line (then
/// the parser names the problem). The body is kept byte for byte.
fn readable_header(bytes: &[u8], warnings: &mut Vec<String>) -> Option<Vec<u8>> {
    const END: &[u8] = b"end_header";
    let end = bytes.windows(END.len()).position(|w| w == END)? + END.len();
    let header = &bytes[..end];
    let text = match std::str::from_utf8(header) {
        Ok(t) => std::borrow::Cow::Borrowed(t),
        Err(_) => crate::tolerant::text(header, warnings).ok()?,
    };
    let mut changed = matches!(text, std::borrow::Cow::Owned(_));
    let mut lines = Vec::new();
    for (k, line) in text.split('\n').enumerate() {
        let keyword = line.split_whitespace().next();
        if keyword.is_some_and(|w| HEADER_KEYWORDS.contains(&w)) {
            lines.push(std::borrow::Cow::Borrowed(line));
            continue;
        }
        let shown = line.trim();
        if shown.is_empty() {
            lines.push(std::borrow::Cow::Borrowed("comment"));
            changed = true;
            continue;
        }
        warnings.push(format!(
            "PLY header line {}: '{shown}' is not a header keyword; read as a comment",
            k + 1
        ));
        lines.push(std::borrow::Cow::Owned(format!("comment {shown}")));
        changed = true;
    }
    if !changed {
        return None;
    }
    let mut fixed = lines.join("\n").into_bytes();
    fixed.extend_from_slice(&bytes[end..]);
    Some(fixed)
}

/// Checks every element's declared count against the `body` bytes after the header (see
/// the module doc), and the vertex and face counts against the renderer's limits.
fn check_counts(header: &Header, body: u64) -> Result<(), String> {
    let mut needed: u128 = 0;
    for (name, element) in &header.elements {
        if element.count == 0 {
            continue;
        }
        let per_item = min_item_bytes(element, header.encoding);
        if per_item == 0 {
            return Err(format!(
                "element '{name}' declares {} items but no properties",
                element.count
            ));
        }
        needed += per_item as u128 * element.count as u128;
        if needed > body as u128 + 1 {
            return Err(format!(
                "element '{name}' declares {} items, more than the {body} bytes after the header can hold",
                element.count
            ));
        }
    }
    let count = |name: &str| header.elements.get(name).map_or(0, |e| e.count);
    if count("vertex") > 3 * MAX_TRIANGLES || count("face") > MAX_TRIANGLES {
        return Err(format!(
            "{} vertices and {} faces: more than the renderer's limit of {MAX_TRIANGLES} triangles",
            count("vertex"),
            count("face")
        ));
    }
    Ok(())
}

/// The fewest bytes one item of `element` takes: binary, its scalars' sizes plus its lists'
/// count sizes (a list may be empty); ASCII, a character and a separator per property.
fn min_item_bytes(element: &ElementDef, encoding: Encoding) -> u64 {
    element
        .properties
        .values()
        .map(|p| match (encoding, &p.data_type) {
            (Encoding::Ascii, _) => 2,
            (_, PropertyType::Scalar(t)) | (_, PropertyType::List(t, _)) => scalar_size(t),
        })
        .sum()
}

fn scalar_size(t: &ScalarType) -> u64 {
    match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}

/// Property names of the red, green and blue channels, per naming convention.
const COLOR_NAMES: [[&str; 3]; 3] = [
    ["red", "green", "blue"],
    ["r", "g", "b"],
    ["diffuse_red", "diffuse_green", "diffuse_blue"],
];

/// The colour channel (0, 1, 2) that `name` names, if any.
fn color_channel(name: &str) -> Option<usize> {
    COLOR_NAMES
        .iter()
        .find_map(|names| names.iter().position(|n| *n == name))
}

/// A scalar property as a number.
fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        _ => return None,
    })
}

/// A colour channel as a code value in [0, 1] (integers over their type's maximum), or
/// `None` for a list.
fn channel_code(p: &Property) -> Option<f64> {
    let max = match p {
        Property::Char(_) => i8::MAX as f64,
        Property::UChar(_) => u8::MAX as f64,
        Property::Short(_) => i16::MAX as f64,
        Property::UShort(_) => u16::MAX as f64,
        Property::Int(_) => i32::MAX as f64,
        Property::UInt(_) => u32::MAX as f64,
        _ => 1.0,
    };
    scalar(p).map(|v| v / max)
}

/// A list property as indices (any integer type; negative values kept, to be refused).
fn index_list(p: &Property) -> Option<Vec<i64>> {
    fn all<T: Copy + Into<i64>>(v: &[T]) -> Vec<i64> {
        v.iter().map(|&x| x.into()).collect()
    }
    Some(match p {
        Property::ListChar(v) => all(v),
        Property::ListUChar(v) => all(v),
        Property::ListShort(v) => all(v),
        Property::ListUShort(v) => all(v),
        Property::ListInt(v) => all(v),
        Property::ListUInt(v) => all(v),
        _ => return None,
    })
}

/// Colour channels seen on one item: the code values and which channels were set.
#[derive(Clone, Copy, Debug, Default)]
struct ColorRead {
    code: [f64; 3],
    set: [bool; 3],
}

impl ColorRead {
    fn set(&mut self, name: &str, p: &Property) -> bool {
        match (color_channel(name), channel_code(p)) {
            (Some(c), Some(v)) => {
                self.code[c] = v;
                self.set[c] = true;
                true
            }
            _ => false,
        }
    }

    /// The linear colour, when all three channels were given (see the module doc).
    fn linear(&self) -> Option<DVec3> {
        self.set
            .iter()
            .all(|&s| s)
            .then(|| DVec3::from_array(self.code.map(srgb_to_linear)))
    }
}

/// One `vertex` item.
#[derive(Clone, Debug, Default)]
struct PlyVertex {
    pos: [f64; 3],
    pos_set: [bool; 3],
    normal: [f64; 3],
    normal_set: [bool; 3],
    color: ColorRead,
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        PlyVertex::default()
    }

    fn set_property(&mut self, name: &str, p: Property) {
        let axis = |n: &str, names: [&str; 3]| names.iter().position(|a| *a == n);
        if let (Some(i), Some(v)) = (axis(name, ["x", "y", "z"]), scalar(&p)) {
            self.pos[i] = v;
            self.pos_set[i] = true;
        } else if let (Some(i), Some(v)) = (axis(name, ["nx", "ny", "nz"]), scalar(&p)) {
            self.normal[i] = v;
            self.normal_set[i] = true;
        } else {
            self.color.set(name, &p);
        }
    }
}

/// One `face` item.
#[derive(Clone, Debug, Default)]
struct PlyFace {
    indices: Option<Vec<i64>>,
    color: ColorRead,
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        PlyFace::default()
    }

    fn set_property(&mut self, name: &str, p: Property) {
        if name == "vertex_indices" || name == "vertex_index" {
            self.indices = index_list(&p);
        } else {
            self.color.set(name, &p);
        }
    }
}

/// An item of an element that is not drawn: read past, kept as nothing.
struct Skipped;

impl PropertyAccess for Skipped {
    fn new() -> Self {
        Skipped
    }
}

/// Triangulates the faces into `sink`, with vertex colours when every vertex has one, else
/// face colours when every face has one, else white.
fn build(vertices: &[PlyVertex], faces: &[PlyFace], sink: &mut TriangleSink) -> Result<(), String> {
    let mut points = Vec::with_capacity(vertices.len());
    for (i, v) in vertices.iter().enumerate() {
        if v.pos_set != [true; 3] {
            return Err(format!("vertex {i}: x, y and z are not all given"));
        }
        if !v.normal.iter().all(|n| n.is_finite()) {
            return Err(format!("vertex {i}: the normal is not finite"));
        }
        points.push(DVec3::from_array(v.pos));
    }
    let vertex_colors: Option<Vec<DVec3>> = vertices.iter().map(|v| v.color.linear()).collect();
    // Normals are used when every vertex has all three components (as OBJ's `vn` are
    // when every face vertex names one); a zero normal drops its triangle's normals
    // ([`TriangleSink::push_smooth`]), so they are computed instead.
    let normals: Option<Vec<DVec3>> = vertices
        .iter()
        .map(|v| (v.normal_set == [true; 3]).then(|| DVec3::from_array(v.normal)))
        .collect();
    let face_colors: Option<Vec<DVec3>> = faces.iter().map(|f| f.color.linear()).collect();
    for (f, face) in faces.iter().enumerate() {
        let ids = face
            .indices
            .as_ref()
            .ok_or_else(|| format!("face {f}: no vertex_indices list"))?;
        if ids.len() > MAX_FACE_VERTICES {
            return Err(format!(
                "face {f}: {} vertices, more than the limit of {MAX_FACE_VERTICES}",
                ids.len()
            ));
        }
        let ids: Vec<usize> = ids
            .iter()
            .map(|&i| {
                usize::try_from(i)
                    .ok()
                    .filter(|&i| i < points.len())
                    .ok_or_else(|| {
                        format!(
                            "face {f}: vertex index {i} out of range (0..{})",
                            points.len()
                        )
                    })
            })
            .collect::<Result<_, _>>()?;
        let pts: Vec<DVec3> = ids.iter().map(|&i| points[i]).collect();
        let color_of = |i: usize| match (&vertex_colors, &face_colors) {
            (Some(vc), _) if !vc.is_empty() => vc[i],
            (_, Some(fc)) if !fc.is_empty() => fc[f],
            _ => DVec3::ONE,
        };
        for t in triangulate(&pts) {
            let given = normals.as_ref().map(|ns| t.map(|k| ns[ids[k]]));
            sink.push_smooth(
                t.map(|k| pts[k]),
                t.map(|k| color_of(ids[k])),
                given,
                &|| format!("face {f}"),
            )?;
        }
    }
    Ok(())
}
