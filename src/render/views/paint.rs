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

/// A red → blue colour bar in the lower right corner (low values red, high blue), labelled.
pub fn paint_colour_bar(img: &mut image::RgbaImage, title: &str, text: [u8; 3]) {
    let (w, h) = (img.width(), img.height());
    let (bw, bh) = ((w / 5).max(20), (h / 40).max(6));
    let text_w = 8 * if h >= 600 { 2 } else { 1 } * 5;
    let (x0, y0) = (w.saturating_sub(bw + 12 + text_w), h.saturating_sub(bh + 12));
    for x in 0..bw {
        let c = red_to_blue(x as f64 / (bw - 1).max(1) as f64);
        let to = |v: f32| (linear_to_srgb(v as f64) * 255.0).round() as u8;
        for y in 0..bh {
            img.put_pixel(x0 + x, y0 + y, image::Rgba([to(c[0]), to(c[1]), to(c[2]), 255]));
        }
    }
    for x in 0..bw + 2 {
        for y in [y0 - 1, y0 + bh] {
            img.put_pixel(x0 + x - 1, y, image::Rgba([20, 20, 20, 255]));
        }
    }
    let scale = if h >= 600 { 2 } else { 1 };
    let line = 10 * scale;
    let (x0, y0, bw) = (x0 as i64, y0 as i64, bw as i64);
    paint_text(img, x0, y0 - line - 2, title, scale, text);
    paint_text(img, x0 - 8 * scale * 4, y0 + (bh as i64 - 8 * scale) / 2, "low", scale, text);
    paint_text(img, x0 + bw + 4, y0 + (bh as i64 - 8 * scale) / 2, "high", scale, text);
}

/// Left and right side by side.
pub fn side_by_side(a: &image::RgbaImage, b: &image::RgbaImage) -> image::RgbaImage {
    let mut out =
        image::RgbaImage::from_pixel(a.width() + b.width() + 8, a.height().max(b.height()), image::Rgba([255; 4]));
    image::imageops::overlay(&mut out, a, 0, 0);
    image::imageops::overlay(&mut out, b, (a.width() + 8) as i64, 0);
    out
}
