//! Contact sheets: labelled images on a grid, as in the paper's figures.

use super::text;
use linesample::Image;

/// A labelled image for a contact sheet.
pub struct Panel<'a> {
    /// Caption drawn above the image.
    pub label: String,
    /// The image.
    pub image: &'a Image,
}

/// Lays out `panels` in `columns` columns on a white sheet, each image magnified by the
/// integer `zoom` (nearest neighbour, so pixels stay visible), captions above.
pub fn contact_sheet(panels: &[Panel], columns: u32, zoom: u32) -> Image {
    let columns = columns.max(1);
    let cell_w = panels
        .iter()
        .map(|p| p.image.width * zoom)
        .max()
        .unwrap_or(1);
    let cell_h = panels
        .iter()
        .map(|p| p.image.height * zoom)
        .max()
        .unwrap_or(1);
    let (pad, caption) = (8, text::LINE * 2 + 4);
    let rows = (panels.len() as u32).div_ceil(columns);
    let width = columns * (cell_w + pad) + pad;
    let height = rows * (cell_h + caption + pad) + pad;
    let mut sheet = Image::new(width, height);
    sheet.pixels.fill([1.0; 3]);
    for (k, p) in panels.iter().enumerate() {
        let (c, r) = (k as u32 % columns, k as u32 / columns);
        let x0 = pad + c * (cell_w + pad);
        let y0 = pad + r * (cell_h + caption + pad);
        // Large captions where they fit the cell, small ones otherwise, cut to the cell.
        let scale = if text::width(&p.label, 2) <= cell_w {
            2
        } else {
            1
        };
        let fits = (cell_w / (8 * scale)) as usize;
        let label: String = p.label.chars().take(fits.max(1)).collect();
        text::draw(
            &mut sheet,
            x0 as i64,
            y0 as i64 + 2,
            &label,
            scale,
            [0.0; 3],
        );
        for y in 0..p.image.height * zoom {
            for x in 0..p.image.width * zoom {
                sheet.set(x0 + x, y0 + caption + y, p.image.get(x / zoom, y / zoom));
            }
        }
    }
    sheet
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn places_each_panel_magnified() {
        let mut a = Image::new(3, 2);
        a.set(2, 1, [0.25, 0.5, 0.75]);
        let b = Image::new(3, 2);
        let s = contact_sheet(
            &[
                Panel {
                    label: "a".into(),
                    image: &a,
                },
                Panel {
                    label: "b".into(),
                    image: &b,
                },
            ],
            2,
            4,
        );
        assert_eq!(s.width, 2 * (12 + 8) + 8);
        // Pixel (2, 1) of panel a becomes a 4×4 block at (8 + 8, 8 + 24 + 4).
        let caption = text::LINE * 2 + 4;
        for d in 0..4 {
            assert_eq!(s.get(8 + 8 + d, 8 + caption + 4 + d), [0.25, 0.5, 0.75]);
        }
    }
}
