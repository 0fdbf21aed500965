//! Painting on images after rendering: mask outlines and contours, the perception's matches, the
//! 8 × 8 bitmap font, the colour bar, and two images side by side.

use super::*;
use crate::render::{linear_to_srgb, red_to_blue};

/// Paints the outline of `mask` (non-zero = in; the image's size, else nothing is painted) one
/// pixel wide: the pixels inside with a 4-neighbour outside.
pub fn paint_mask_outline(img: &mut image::RgbaImage, mask: &image::GrayImage, colour: [u8; 3]) {
    if mask.dimensions() == img.dimensions() {
        let m: Vec<bool> = mask.pixels().map(|v| v[0] > 0).collect();
        paint_contour(img, &m, colour, 1);
    }
}

/// The perception's overlay on one eye's image: the mask's outline (green), the rejected best
/// candidates (grey) and the matched features (yellow circles).
pub(super) fn paint_matches(img: &mut image::RgbaImage, ic: &crate::pipeline::images::ImageCloud, eye: Eye) {
    use imageproc::drawing::{draw_filled_circle_mut, draw_hollow_circle_mut};
    let p = &ic.perceived;
    let mask = match eye {
        Eye::Left => &p.left_mask,
        Eye::Right => &p.right_mask,
    };
    paint_mask_outline(img, mask, [40, 220, 60]);
    let px = |pair: (&[f64; 2], &[f64; 2])| match eye {
        Eye::Left => (pair.0[0].round() as i32, pair.0[1].round() as i32),
        Eye::Right => (pair.1[0].round() as i32, pair.1[1].round() as i32),
    };
    for (l, r) in &p.cloud.rejected {
        draw_filled_circle_mut(img, px((l, r)), 1, image::Rgba([160, 160, 160, 255]));
    }
    for m in &p.cloud.matches {
        draw_hollow_circle_mut(img, px((&m.left, &m.right)), 2, image::Rgba([255, 220, 0, 255]));
    }
}

/// Paints the boundary of `mask` (pixels inside with a neighbour outside), `width` pixels thick.
pub(super) fn paint_contour(img: &mut image::RgbaImage, mask: &[bool], colour: [u8; 3], width: i32) {
    let (w, h) = (img.width() as i32, img.height() as i32);
    let at = |x: i32, y: i32| x >= 0 && y >= 0 && x < w && y < h && mask[(y * w + x) as usize];
    for y in 0..h {
        for x in 0..w {
            if !at(x, y) {
                continue;
            }
            let edge = (-width..=width).any(|d| !at(x + d, y) || !at(x, y + d));
            if edge {
                img.put_pixel(x as u32, y as u32, image::Rgba([colour[0], colour[1], colour[2], 255]));
            }
        }
    }
}

/// Writes `text` with the 8 × 8 bitmap font at `scale`, top-left corner (x, y).
pub(super) fn paint_text(img: &mut image::RgbaImage, x: i64, y: i64, text: &str, scale: i64, colour: [u8; 3]) {
    use font8x8::UnicodeFonts;
    for (k, ch) in text.chars().enumerate() {
        let Some(rows) = font8x8::BASIC_FONTS.get(ch) else { continue };
        for (r, bits) in rows.iter().enumerate() {
            for c in 0..8 {
                if bits & (1 << c) == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let (px, py) = (x + (k as i64 * 8 + c) * scale + dx, y + r as i64 * scale + dy);
                        if px >= 0 && py >= 0 && px < img.width() as i64 && py < img.height() as i64 {
                            img.put_pixel(px as u32, py as u32, image::Rgba([colour[0], colour[1], colour[2], 255]));
                        }
                    }
                }
            }
        }
    }
}

/// A red → blue colour bar in the lower right corner (low values red, high blue), labelled; the
/// title is moved left as far as it must to fit. An image too small for a legible bar gets none.
pub fn paint_colour_bar(img: &mut image::RgbaImage, title: &str, text: [u8; 3]) {
    let (w, h) = (i64::from(img.width()), i64::from(img.height()));
    let scale = if h >= 600 { 2 } else { 1 };
    let glyph = 8 * scale;
    let (bw, bh) = ((w / 5).max(20), (h / 40).max(6));
    // "low" left of the bar, "high" right of it, the title above.
    let (x0, y0) = (w - (bw + 12 + glyph * 5), h - (bh + 12));
    if x0 < glyph * 4 || y0 < 10 * scale + 2 {
        return;
    }
    let mut put = |x: i64, y: i64, c: [u8; 3]| {
        if (0..w).contains(&x) && (0..h).contains(&y) {
            img.put_pixel(x as u32, y as u32, image::Rgba([c[0], c[1], c[2], 255]));
        }
    };
    for x in 0..bw {
        let c = red_to_blue(x as f64 / (bw - 1).max(1) as f64);
        let to = |v: f32| (linear_to_srgb(v as f64) * 255.0).round() as u8;
        for y in 0..bh {
            put(x0 + x, y0 + y, [to(c[0]), to(c[1]), to(c[2])]);
        }
    }
    for x in -1..=bw {
        for y in [y0 - 1, y0 + bh] {
            put(x0 + x, y, [20, 20, 20]);
        }
    }
    let title_x = x0.min(w - 4 - glyph * title.chars().count() as i64).max(0);
    paint_text(img, title_x, y0 - 10 * scale - 2, title, scale, text);
    paint_text(img, x0 - glyph * 4, y0 + (bh - glyph) / 2, "low", scale, text);
    paint_text(img, x0 + bw + 4, y0 + (bh - glyph) / 2, "high", scale, text);
}

/// Left and right side by side.
pub fn side_by_side(a: &image::RgbaImage, b: &image::RgbaImage) -> image::RgbaImage {
    let mut out =
        image::RgbaImage::from_pixel(a.width() + b.width() + 8, a.height().max(b.height()), image::Rgba([255; 4]));
    image::imageops::overlay(&mut out, a, 0, 0);
    image::imageops::overlay(&mut out, b, (a.width() + 8) as i64, 0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The columns holding text-coloured pixels in rows `y0..y1`.
    fn text_columns(img: &image::RgbaImage, y0: u32, y1: u32, colour: [u8; 3]) -> Vec<u32> {
        (0..img.width()).filter(|&x| (y0..y1).any(|y| img.get_pixel(x, y).0[..3] == colour)).collect()
    }

    #[test]
    fn the_colour_bar_fits_any_image_and_its_title_stays_inside() {
        let ink = [20, 20, 20];
        // Every size the CLI accepts at its small end, and some odd ones: no panic, and an image
        // too small for a legible bar is left as it was.
        for (w, h) in [(16, 16), (17, 300), (300, 17), (60, 60), (100, 40), (119, 90), (4000, 16), (16, 4000)] {
            let mut img = image::RgbaImage::from_pixel(w, h, image::Rgba([255; 4]));
            paint_colour_bar(&mut img, "likelihood / score", ink);
            if w < 80 || h < 40 {
                assert!(img.pixels().all(|p| p.0 == [255; 4]), "{w}×{h}: a bar where none fits");
            }
        }
        // A long title on a narrow image ends inside it (it ran 36 px past the edge at 800 wide).
        for (w, h) in [(800, 600), (640, 480), (1600, 1000), (400, 300)] {
            let mut img = image::RgbaImage::from_pixel(w, h, image::Rgba([255; 4]));
            paint_colour_bar(&mut img, "likelihood / score", ink);
            let scale = if h >= 600 { 2 } else { 1 };
            let (bh, glyph) = ((h / 40).max(6), 8 * scale);
            let bar_top = h - (bh + 12);
            let title = text_columns(&img, bar_top - 10 * scale - 2, bar_top - 2, ink);
            let chars = 18;
            assert!(title.len() as u32 >= chars * scale, "{w}×{h}: the title is drawn");
            let (first, last) = (title[0], *title.last().unwrap());
            assert!(last + 4 <= w, "{w}×{h}: the title ends at column {last}");
            assert!(last - first + 1 >= (chars - 1) * glyph, "{w}×{h}: the whole title is drawn ({first}..{last})");
            // The bar: red at its left end, blue at its right end.
            let bw = (w / 5).max(20);
            let x0 = w - (bw + 12 + glyph * 5);
            let (left, right) = (img.get_pixel(x0, bar_top + bh / 2).0, img.get_pixel(x0 + bw - 1, bar_top + bh / 2).0);
            assert!(left[0] > 200 && left[2] < 60, "{w}×{h}: left end {left:?}");
            assert!(right[2] > 200 && right[0] < 60, "{w}×{h}: right end {right:?}");
        }
    }
}
