//! Bitmap text (the public-domain 8×8 font of the `font8x8` crate), for labels in PNG reports.

use font8x8::UnicodeFonts;
use linesample::Image;

/// Height of one line of text at scale 1, in pixels.
pub const LINE: u32 = 10;

/// Width of `s` in pixels at `scale`.
pub fn width(s: &str, scale: u32) -> u32 {
    s.chars().count() as u32 * 8 * scale
}

/// Draws `s` with its top-left corner at `(x, y)`, each font pixel a `scale × scale` block of
/// `color`. Characters outside the font are drawn as '?'. Pixels outside the image are skipped.
pub fn draw(img: &mut Image, x: i64, y: i64, s: &str, scale: u32, color: [f32; 3]) {
    for (k, ch) in s.chars().enumerate() {
        let glyph = font8x8::BASIC_FONTS
            .get(ch)
            .or_else(|| font8x8::BASIC_FONTS.get('?'))
            .unwrap_or([0; 8]);
        let x0 = x + (k as i64) * 8 * scale as i64;
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits >> col & 1 == 1 {
                    fill(
                        img,
                        x0 + (col * scale) as i64,
                        y + (row as u32 * scale) as i64,
                        scale,
                        color,
                    );
                }
            }
        }
    }
}

fn fill(img: &mut Image, x: i64, y: i64, s: u32, color: [f32; 3]) {
    for dy in 0..s as i64 {
        for dx in 0..s as i64 {
            let (px, py) = (x + dx, y + dy);
            if px >= 0 && py >= 0 && (px as u32) < img.width && (py as u32) < img.height {
                img.set(px as u32, py as u32, color);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_inside_its_box_only() {
        let mut img = Image::new(40, 12);
        draw(&mut img, 2, 2, "A1", 1, [1.0; 3]);
        let lit: Vec<(u32, u32)> = (0..12)
            .flat_map(|y| (0..40).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get(x, y)[0] > 0.0)
            .collect();
        assert!(!lit.is_empty());
        assert!(lit
            .iter()
            .all(|&(x, y)| (2..18).contains(&x) && (2..10).contains(&y)));
        assert_eq!(width("A1", 2), 32);
    }
}
