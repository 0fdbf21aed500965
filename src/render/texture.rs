//! The object's texture, made here (no image file): saturated patches of a few hues with dark
//! dots, so that stereo matching would find features and so that textured pixels are easy to
//! tell from the neutral grey table.

/// A 256 × 256 sRGB texture, tiled by the mesh shader.
pub fn object_texture() -> image::RgbaImage {
    let palette: [[u8; 3]; 6] =
        [[214, 40, 40], [247, 127, 0], [252, 191, 73], [42, 157, 143], [38, 70, 173], [141, 60, 160]];
    image::RgbaImage::from_fn(256, 256, |x, y| {
        let (cx, cy) = (x / 32, y / 32);
        // A fixed scramble of the patch index (no RNG: the same texture everywhere).
        let k = ((cx * 7 + cy * 13 + (cx * cy) % 5) % 6) as usize;
        let c = palette[k];
        let (dx, dy) = (x % 32, y % 32);
        let dot = (dx as i32 - 16).pow(2) + (dy as i32 - 16).pow(2) < 25;
        let stripe = (dx + 2 * dy) % 16 < 2;
        let f = if dot {
            0.2
        } else if stripe {
            0.6
        } else {
            1.0
        };
        image::Rgba([(c[0] as f32 * f) as u8, (c[1] as f32 * f) as u8, (c[2] as f32 * f) as u8, 255])
    })
}
