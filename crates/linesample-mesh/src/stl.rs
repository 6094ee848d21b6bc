//! STL (stereolithography), ASCII and binary, through the `stl_io` crate.
//!
//! What is read: every facet's three vertices, in file order (counter-clockwise seen from
//! outside, as the format requires). The facet normal is not used (it is redundant with the
//! winding and often zero); binary attribute bytes (which some tools use for colour, in
//! incompatible ways) are ignored. Faces are white: shade them (`--shade headlight`) to see
//! the shape.
//!
//! Which layout: a file whose size is exactly `84 + 50·n` for the triangle count `n` in its
//! binary header is binary, even when its 80-byte header starts with `solid` (many CAD
//! exporters write that); otherwise a file starting with `solid` and with no zero byte in
//! its first 512 bytes is ASCII; otherwise binary.
//! `stl_io` itself looks only at the `solid ` prefix, so the layout is decided here and the
//! crate is handed bytes that make it take the same decision.
//!
//! Hostile input: a binary file's declared triangle count is checked against its size before
//! anything is read (a claim of 4·10⁹ triangles in a 1 kB file is an error); trailing bytes
//! after the declared triangles are a warning. ASCII names that are not UTF-8 are decoded
//! lossily with a warning ([`crate::tolerant`]).

use crate::{read_limited, tolerant, LoadError, Mesh, TriangleSink};
use glam::DVec3;
use linesample::scene::MAX_TRIANGLES;
use std::borrow::Cow;
use std::io::Cursor;
use std::path::Path;

/// Bytes of a binary STL header (80) and triangle count (4).
const BINARY_HEADER: usize = 84;
/// Bytes looked at for a zero byte, which text never has and a binary header or triangle
/// almost always has (a count below 2²⁴ ends in one).
const TEXT_PROBE: usize = 512;
/// Bytes of one binary STL triangle: normal, three vertices (12 f32) and 2 attribute bytes.
const BINARY_TRIANGLE: usize = 50;

/// Loads a `.stl` file.
pub fn load(path: &Path) -> Result<Mesh, LoadError> {
    let bytes = read_limited(path)?;
    parse(&bytes, path)
}

/// Parses STL bytes; `path` names the file in errors.
pub fn parse(bytes: &[u8], path: &Path) -> Result<Mesh, LoadError> {
    parse_stl(bytes).map_err(|m| LoadError::new(path, m))
}

/// The layout of an STL file (see the module doc).
#[derive(Debug, PartialEq, Eq)]
enum Layout {
    Ascii,
    /// Binary with this many declared triangles.
    Binary(usize),
}

fn layout(bytes: &[u8]) -> Result<Layout, String> {
    let declared = bytes
        .get(80..BINARY_HEADER)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as usize);
    let exact_binary =
        declared.is_some_and(|n| (n as u128) * BINARY_TRIANGLE as u128 + 84 == bytes.len() as u128);
    let text_like = !bytes[..bytes.len().min(TEXT_PROBE)].contains(&0);
    if !exact_binary && bytes.starts_with(b"solid") && text_like {
        return Ok(Layout::Ascii);
    }
    let n = declared.ok_or_else(|| {
        format!(
            "not an STL file: {} bytes, neither 'solid' text nor a {BINARY_HEADER}-byte binary header",
            bytes.len()
        )
    })?;
    let needed = n as u128 * BINARY_TRIANGLE as u128 + BINARY_HEADER as u128;
    if needed > bytes.len() as u128 {
        return Err(format!(
            "binary STL header declares {n} triangles ({needed} bytes) but the file has {} bytes",
            bytes.len()
        ));
    }
    if n > MAX_TRIANGLES {
        return Err(format!(
            "{n} triangles: more than the renderer's limit of {MAX_TRIANGLES}"
        ));
    }
    Ok(Layout::Binary(n))
}

fn parse_stl(bytes: &[u8]) -> Result<Mesh, String> {
    let mut warnings = Vec::new();
    let layout = layout(bytes)?;
    // The bytes handed to `stl_io`, made to take the layout decided above.
    let input: Cow<[u8]> = match layout {
        Layout::Ascii => {
            let text = tolerant::text(bytes, &mut warnings)?;
            match text {
                // `stl_io` wants "solid " with a space; "solid\n" (no name) is common.
                Cow::Borrowed(t) if t.starts_with("solid ") => Cow::Borrowed(t.as_bytes()),
                t => Cow::Owned(format!("solid {}", &t["solid".len()..]).into_bytes()),
            }
        }
        Layout::Binary(n) => {
            let end = BINARY_HEADER + n * BINARY_TRIANGLE;
            if bytes.len() > end {
                warnings.push(format!(
                    "{} bytes after the {n} declared triangles ignored",
                    bytes.len() - end
                ));
            }
            if bytes.starts_with(b"solid ") {
                let mut b = bytes[..end].to_vec();
                b[0] = 0; // a header starting "solid " would be read as ASCII
                Cow::Owned(b)
            } else {
                Cow::Borrowed(&bytes[..end])
            }
        }
    };
    let mut cursor = Cursor::new(input.as_ref());
    let reader = stl_io::create_stl_reader(&mut cursor).map_err(|e| format!("STL: {e}"))?;
    let mut sink = TriangleSink::default();
    for (i, facet) in reader.enumerate() {
        let facet = facet.map_err(|e| format!("facet {i}: {e}"))?;
        let v = facet
            .vertices
            .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
        sink.push(v, [DVec3::ONE; 3], &|| format!("facet {i}"))?;
    }
    Ok(sink.into_mesh(warnings))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_follows_the_size_then_the_solid_prefix() {
        let mut bin = b"solid made by a CAD tool".to_vec();
        bin.resize(80, b' ');
        bin.extend_from_slice(&1u32.to_le_bytes());
        bin.extend_from_slice(&[0; 50]);
        assert_eq!(layout(&bin), Ok(Layout::Binary(1)));
        assert_eq!(layout(b"solid x\nendsolid x\n"), Ok(Layout::Ascii));
        // A binary header claiming more triangles than the bytes hold, not starting "solid".
        let mut claim = vec![0u8; 80];
        claim.extend_from_slice(&u32::MAX.to_le_bytes());
        let e = layout(&claim).unwrap_err();
        assert!(
            e.starts_with("binary STL header declares 4294967295 triangles"),
            "{e}"
        );
        assert!(layout(b"abc").unwrap_err().starts_with("not an STL file"));
    }
}
