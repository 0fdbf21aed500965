//! Painting on images after rendering: mask outlines and contours, the perception's matches,
//! anti-aliased labels in the bundled face (scaled with the image), the colour bar with its
//! quantity and numbered ticks, and two images side by side.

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

/// The face of every label painted on a figure: egui's bundled Ubuntu Light (a fresh machine has
/// no system fonts).
fn face() -> &'static ab_glyph::FontRef<'static> {
    static FACE: std::sync::OnceLock<ab_glyph::FontRef<'static>> = std::sync::OnceLock::new();
    FACE.get_or_init(|| {
        ab_glyph::FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).expect("egui's bundled face parses")
    })
}

/// The labels' height for an image `h` pixels tall: a 40th of it (18 px at 720, 54 px at 2160),
/// at least 11 px — the text scales with the image.
pub fn label_px(h: u32) -> f32 {
    (h as f32 / 40.0).max(11.0)
}

/// Writes `text`, anti-aliased, `px` pixels tall, its top-left corner at (x, y).
pub(super) fn paint_text(img: &mut image::RgbaImage, x: i64, y: i64, text: &str, px: f32, colour: [u8; 3]) {
    let ink = image::Rgba([colour[0], colour[1], colour[2], 255]);
    imageproc::drawing::draw_text_mut(img, ink, x as i32, y as i32, ab_glyph::PxScale::from(px), face(), text);
}

/// The width of `text` painted `px` pixels tall.
fn text_width(text: &str, px: f32) -> i64 {
    i64::from(imageproc::drawing::text_size(ab_glyph::PxScale::from(px), face(), text).0)
}

/// A value as a tick label: at most two decimals, trailing zeros dropped.
fn tick_label(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// Where a colour bar's parts go on an image (pixels, top-left origin).
struct BarLayout {
    /// The bar's left and right ends, its top and bottom rows.
    x0: i64,
    x1: i64,
    y0: i64,
    y1: i64,
    /// The labels' height and the lines' width.
    px: f32,
    line: i64,
    /// Each tick's column and label (drawn centred under it, its top at `ticks_y`).
    ticks: Vec<(i64, String)>,
    ticks_y: i64,
    /// The title's top-left corner.
    title_x: i64,
    title_y: i64,
}

/// The layout of a red → blue colour bar in the lower right corner of a `w` × `h` image: `title`
/// (the quantity and its unit) above it, ticks at 0, `top` / 2 and `top` below it (the colours
/// run from 0, red, to `top`, blue). The labels scale with the image ([`label_px`]); the title is
/// moved left as far as it must to fit. `None`: the image is too small for a legible bar.
fn bar_layout(w: i64, h: i64, title: &str, top: f64) -> Option<BarLayout> {
    let px = label_px(h as u32);
    let pxi = px.ceil() as i64;
    let margin = (px * 0.6).ceil() as i64;
    let (bw, bh) = ((w / 5).max(20), (h / 40).max(6));
    let labels: Vec<(f64, String)> = [0.0, 0.5, 1.0].iter().map(|&f| (f, tick_label(f * top))).collect();
    let last_half = text_width(&labels[2].1, px) / 2;
    // From the bottom: the tick labels, the ticks, the bar, the title.
    let x1 = w - margin - last_half;
    let x0 = x1 - bw;
    let ticks_y = h - margin - pxi;
    let y1 = ticks_y - pxi / 3;
    let y0 = y1 - bh;
    let title_y = y0 - pxi - pxi / 4;
    if x0 < margin || title_y < 0 || w < 80 || h < 40 {
        return None;
    }
    let ticks = labels.into_iter().map(|(f, l)| (x0 + ((bw - 1) as f64 * f).round() as i64, l)).collect();
    let title_x = (x1 - text_width(title, px)).min(w - 4 - text_width(title, px)).max(0);
    Some(BarLayout { x0, x1, y0, y1, px, line: (pxi / 12).max(1), ticks, ticks_y, title_x, title_y })
}

/// Paints the colour bar of [`bar_layout`] into `img`, its labels in `text`'s colour; an image
/// too small for a legible bar gets none.
pub fn paint_colour_bar(img: &mut image::RgbaImage, title: &str, top: f64, text: [u8; 3]) {
    let (w, h) = (i64::from(img.width()), i64::from(img.height()));
    let Some(l) = bar_layout(w, h, title, top) else { return };
    let (bw, bh) = (l.x1 - l.x0, l.y1 - l.y0);
    let mut put = |x: i64, y: i64, c: [u8; 3]| {
        if (0..w).contains(&x) && (0..h).contains(&y) {
            img.put_pixel(x as u32, y as u32, image::Rgba([c[0], c[1], c[2], 255]));
        }
    };
    for x in 0..bw {
        let c = bar_colour(x as f64 / (bw - 1).max(1) as f64);
        for y in 0..bh {
            put(l.x0 + x, l.y0 + y, c);
        }
    }
    for x in -l.line..bw + l.line {
        for t in 0..l.line {
            put(l.x0 + x, l.y0 - 1 - t, [20, 20, 20]);
            put(l.x0 + x, l.y1 + t, [20, 20, 20]);
        }
    }
    let pxi = l.px.ceil() as i64;
    for &(x, _) in &l.ticks {
        for y in l.y1..l.y1 + pxi / 4 {
            for t in 0..l.line {
                put(x + t, y, [20, 20, 20]);
            }
        }
    }
    for (x, label) in &l.ticks {
        paint_text(img, x - text_width(label, l.px) / 2, l.ticks_y, label, l.px, text);
    }
    paint_text(img, l.title_x, l.title_y, title, l.px, text);
}

/// The bar's colour at `t` in [0, 1] (sRGB bytes).
fn bar_colour(t: f64) -> [u8; 3] {
    let c = red_to_blue(t);
    let to = |v: f32| (linear_to_srgb(v as f64) * 255.0).round() as u8;
    [to(c[0]), to(c[1]), to(c[2])]
}

/// The colour bar of [`bar_layout`] as SVG elements for a `w` × `h` figure: the bar a gradient,
/// its lines and ticks rectangles, its title and tick labels text in the `sans-serif` family
/// (the bundled Ubuntu Light when the SVG is made a PDF), at the sizes the raster figure paints
/// them. Empty where the raster figure has no bar.
pub fn colour_bar_svg(w: u32, h: u32, title: &str, top: f64, text: [u8; 3]) -> String {
    let Some(l) = bar_layout(i64::from(w), i64::from(h), title, top) else { return String::new() };
    let rgb = |c: [u8; 3]| format!("rgb({},{},{})", c[0], c[1], c[2]);
    let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    // The raster's labels are `px` from ascent to descent (ab_glyph's scale); SVG's font size is
    // the em: the same glyphs are `px` × em / (ascent − descent) in SVG. A label's top at `y`:
    // its baseline one ascent below.
    let (ascent, size) = {
        use ab_glyph::{Font, ScaleFont};
        let f = face();
        let em = f.units_per_em().unwrap_or(1000.0);
        (f.as_scaled(ab_glyph::PxScale::from(l.px)).ascent(), l.px * em / f.height_unscaled())
    };
    let mut out = String::from("<defs><linearGradient id=\"colour-bar\" x1=\"0\" x2=\"1\" y1=\"0\" y2=\"0\">");
    for k in 0..=10 {
        let t = k as f64 / 10.0;
        out.push_str(&format!("<stop offset=\"{t}\" stop-color=\"{}\"/>", rgb(bar_colour(t))));
    }
    out.push_str("</linearGradient></defs>\n");
    let (bw, bh) = (l.x1 - l.x0, l.y1 - l.y0);
    out.push_str(&format!(
        "<rect x=\"{}\" y=\"{}\" width=\"{bw}\" height=\"{bh}\" fill=\"url(#colour-bar)\"/>\n",
        l.x0, l.y0
    ));
    let ink = "rgb(20,20,20)";
    let lw = bw + 2 * l.line;
    for y in [l.y0 - l.line, l.y1] {
        out.push_str(&format!(
            "<rect x=\"{}\" y=\"{y}\" width=\"{lw}\" height=\"{}\" fill=\"{ink}\"/>\n",
            l.x0 - l.line,
            l.line
        ));
    }
    let pxi = l.px.ceil() as i64;
    for (x, label) in &l.ticks {
        out.push_str(&format!(
            "<rect x=\"{x}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{ink}\"/>\n",
            l.y1,
            l.line,
            pxi / 4
        ));
        out.push_str(&format!(
            "<text x=\"{x}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"{:.1}\" text-anchor=\"middle\" fill=\"{}\">{}</text>\n",
            l.ticks_y as f32 + ascent,
            size,
            rgb(text),
            esc(label)
        ));
    }
    out.push_str(&format!(
        "<text x=\"{}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"{:.1}\" fill=\"{}\">{}</text>\n",
        l.title_x,
        l.title_y as f32 + ascent,
        size,
        rgb(text),
        esc(title)
    ));
    out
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

    /// The rows and columns (first, last) holding ink (dark pixels) in the rectangle.
    fn ink_extent(img: &image::RgbaImage, x: (u32, u32), y: (u32, u32)) -> Option<((u32, u32), (u32, u32))> {
        let dark = |p: &image::Rgba<u8>| p.0[..3].iter().map(|&c| u32::from(c)).sum::<u32>() < 3 * 128;
        let mut cols = (u32::MAX, 0);
        let mut rows = (u32::MAX, 0);
        for yy in y.0..y.1.min(img.height()) {
            for xx in x.0..x.1.min(img.width()) {
                if dark(img.get_pixel(xx, yy)) {
                    cols = (cols.0.min(xx), cols.1.max(xx));
                    rows = (rows.0.min(yy), rows.1.max(yy));
                }
            }
        }
        (cols.0 != u32::MAX).then_some((cols, rows))
    }

    #[test]
    fn the_colour_bar_fits_any_image_and_its_labels_stay_inside_and_scale_with_it() {
        let ink = [20, 20, 20];
        // Every size the CLI accepts at its small end, and some odd ones: no panic, and an image
        // too small for a legible bar is left as it was.
        for (w, h) in [(16, 16), (17, 300), (300, 17), (60, 60), (100, 40), (119, 90), (4000, 16), (16, 4000)] {
            let mut img = image::RgbaImage::from_pixel(w, h, image::Rgba([255; 4]));
            paint_colour_bar(&mut img, "grasp score (success probability)", 0.94, ink);
            if w < 80 || h < 40 {
                assert!(img.pixels().all(|p| p.0 == [255; 4]), "{w}×{h}: a bar where none fits");
            }
        }
        // A long title on a narrow image ends inside it; the bar runs red to blue; the text's
        // height follows the image's (a 4K figure's labels three times a 720p one's).
        let mut heights = Vec::new();
        for (w, h) in [(800, 600), (640, 480), (1280, 720), (1600, 1000), (400, 300), (3840, 2160)] {
            let mut img = image::RgbaImage::from_pixel(w, h, image::Rgba([255; 4]));
            paint_colour_bar(&mut img, "particle weight (relative to the heaviest)", 1.0, ink);
            // The bar's bottom row: the lowest holding its blue end.
            let row = (0..h).rev().find(|&y| {
                (w / 2..w).any(|x| {
                    let p = img.get_pixel(x, y).0;
                    p[2] > 200 && p[0] < 60
                })
            });
            let row = row.unwrap_or_else(|| panic!("{w}×{h}: no bar"));
            let pxi = label_px(h).ceil() as u32;
            let (bh, line) = ((h / 40).max(6), (pxi / 12).max(1));
            let y0 = row + 1 - bh;
            let ((first, last), (top, bottom)) = ink_extent(&img, (0, w), (0, y0 - line - 1)).expect("a title");
            assert!(last + 4 <= w, "{w}×{h}: the title ends at column {last}");
            assert!((last - first) as f32 > 10.0 * label_px(h), "{w}×{h}: the whole title is drawn ({first}..{last})");
            let (left, right) = (0..w).fold((None, None), |(l, r), x| {
                let p = img.get_pixel(x, row).0;
                let red = p[0] > 200 && p[2] < 60;
                (l.or(red.then_some(x)), if p[2] > 200 && p[0] < 60 { Some(x) } else { r })
            });
            assert!(left.is_some() && right > left, "{w}×{h}: red at the bar's left end, blue at its right");
            heights.push((h, bottom - top + 1));
            // The ticks' labels below the bar: "0", "0.5", "1".
            let below = ink_extent(&img, (0, w), (row + line + 1, h)).expect("tick labels");
            assert!(below.0 .1 < w && below.0 .0 > w / 2, "{w}×{h}: ticks at {:?}", below.0);
        }
        let at = |h: u32| heights.iter().find(|x| x.0 == h).unwrap().1 as f64;
        let ratio = at(2160) / at(720);
        assert!((2.5..3.5).contains(&ratio), "label height 720p {} px, 4K {} px", at(720), at(2160));
        assert_eq!(tick_label(0.94 / 2.0), "0.47");
        assert_eq!(tick_label(1.0), "1");
        assert_eq!(tick_label(0.0), "0");
    }
}
