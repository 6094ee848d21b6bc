//! Text as other tools write it: bytes decoded to text without refusing a whole file for one
//! byte (used by the OBJ/MTL and ASCII STL readers).
//!
//! Rules ([`text`]):
//! - UTF-8 (with or without a byte-order mark) is read as it is.
//! - UTF-16 is read when the file says so with a byte-order mark (`FF FE` little-endian,
//!   `FE FF` big-endian), or, without one, when its first two bytes are one ASCII character
//!   and a zero byte (as every line of an OBJ file starts with an ASCII keyword); unpaired
//!   surrogates are replaced by U+FFFD. The warning says it was UTF-16.
//! - Anything else that is not UTF-8 (a Latin-1 material name, a Windows-1252 comment) is
//!   decoded lossily, each bad sequence becoming U+FFFD, with one warning naming the first
//!   line concerned and how many lines were. Numbers and keywords are ASCII, so the geometry
//!   is unaffected; a name decoded this way still matches itself (`usemtl` and `newmtl`
//!   decode the same bytes the same way).

use std::borrow::Cow;

/// `bytes` as text (see the module doc), pushing a warning when it was not plain UTF-8.
pub fn text<'a>(bytes: &'a [u8], warnings: &mut Vec<String>) -> Result<Cow<'a, str>, String> {
    if let Some(little) = utf16_order(bytes) {
        let body = if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
            &bytes[2..]
        } else {
            bytes
        };
        if body.len() % 2 != 0 {
            return Err(format!(
                "UTF-16 text with an odd number of bytes ({}): truncated",
                body.len()
            ));
        }
        let units = body.chunks_exact(2).map(|c| {
            if little {
                u16::from_le_bytes([c[0], c[1]])
            } else {
                u16::from_be_bytes([c[0], c[1]])
            }
        });
        let s: String = char::decode_utf16(units)
            .map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER))
            .collect();
        warnings.push(format!(
            "read as UTF-16 ({} endian)",
            if little { "little" } else { "big" }
        ));
        return Ok(Cow::Owned(s));
    }
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(Cow::Borrowed(s)),
        Err(_) => {
            warnings.push(lossy_warning(bytes));
            Ok(String::from_utf8_lossy(bytes))
        }
    }
}

/// `Some(true)` for UTF-16 little-endian, `Some(false)` for big-endian (see the module doc).
fn utf16_order(bytes: &[u8]) -> Option<bool> {
    match bytes {
        [0xFF, 0xFE, ..] => Some(true),
        [0xFE, 0xFF, ..] => Some(false),
        [a, 0, ..] if a.is_ascii() && *a != 0 => Some(true),
        [0, b, ..] if b.is_ascii() && *b != 0 => Some(false),
        _ => None,
    }
}

/// The warning for text that is not UTF-8: the first line with a bad byte (1-based), the
/// byte, and how many lines have one.
fn lossy_warning(bytes: &[u8]) -> String {
    let mut bad_lines = bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .filter(|(_, line)| std::str::from_utf8(line).is_err());
    let Some((first, line)) = bad_lines.next() else {
        // A sequence cut by a newline is caught per line above; this is a safe fallback.
        return "not UTF-8 text; decoded lossily (bad bytes shown as U+FFFD)".into();
    };
    let at = std::str::from_utf8(line)
        .err()
        .map_or(0, |e| e.valid_up_to());
    let more = bad_lines.count();
    format!(
        "line {}: not UTF-8 (byte 0x{:02X}){}; decoded lossily (bad bytes shown as U+FFFD)",
        first + 1,
        line[at],
        if more == 0 {
            String::new()
        } else {
            format!(" and {more} more line{}", if more == 1 { "" } else { "s" })
        }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf8_passes_and_a_bom_is_dropped() {
        let mut w = vec![];
        assert_eq!(text(b"v 1 2 3\n", &mut w).unwrap(), "v 1 2 3\n");
        assert_eq!(text(b"\xEF\xBB\xBFv 1\n", &mut w).unwrap(), "v 1\n");
        assert!(w.is_empty(), "{w:?}");
    }

    #[test]
    fn latin1_is_decoded_lossily_with_one_warning_naming_the_line() {
        let mut w = vec![];
        let t = text(b"# ok\nusemtl Caf\xE9\nnewmtl Caf\xE9\n", &mut w).unwrap();
        assert_eq!(t, "# ok\nusemtl Caf\u{FFFD}\nnewmtl Caf\u{FFFD}\n");
        assert_eq!(
            w,
            ["line 2: not UTF-8 (byte 0xE9) and 1 more line; decoded lossily (bad bytes shown as U+FFFD)"]
        );
    }

    #[test]
    fn utf16_with_and_without_bom_is_read() {
        let s = "v 0 0 0\nf 1 2 3\n";
        let le: Vec<u8> = s.encode_utf16().flat_map(|u| u.to_le_bytes()).collect();
        let be: Vec<u8> = s.encode_utf16().flat_map(|u| u.to_be_bytes()).collect();
        for (bytes, order) in [
            ([&[0xFF, 0xFE][..], &le].concat(), "little"),
            (le.clone(), "little"),
            ([&[0xFE, 0xFF][..], &be].concat(), "big"),
            (be.clone(), "big"),
        ] {
            let mut w = vec![];
            assert_eq!(text(&bytes, &mut w).unwrap(), s);
            assert_eq!(w, [format!("read as UTF-16 ({order} endian)")]);
        }
        let e = text(&[0xFF, 0xFE, b'v'], &mut vec![]).unwrap_err();
        assert!(
            e.starts_with("UTF-16 text with an odd number of bytes"),
            "{e}"
        );
    }
}
