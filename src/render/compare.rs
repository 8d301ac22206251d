//! Rendered images, and the comparison of two: PSNR, the largest 8-bit difference, and a
//! difference image.

/// Rendered pixels: display RGB (linear for the `linear` output transfer) and alpha.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Row-major RGBA, top row first.
    pub pixels: Vec<[f64; 4]>,
}

impl Image {
    /// 8-bit RGB, each channel round(saturate(c) · 255).
    pub fn to_rgb8(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|p| [p[0], p[1], p[2]].map(quantize))
            .collect()
    }

    /// The mean of each RGB channel.
    pub fn mean(&self) -> [f64; 3] {
        let mut m = [0.0; 3];
        for p in &self.pixels {
            for c in 0..3 {
                m[c] += p[c];
            }
        }
        m.map(|x| x / self.pixels.len().max(1) as f64)
    }
}

#[inline]
fn quantize(c: f64) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// How two renders of the same size differ, on their 8-bit RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// 10 log10(255² / MSE) over every channel; [`PSNR_IDENTICAL`] when they are identical.
    pub psnr_db: f64,
    /// The largest difference of a channel, in 8-bit steps.
    pub max_abs_8bit: u8,
    /// Channels that differ at all.
    pub differing: usize,
}

/// The PSNR reported for identical images (the true value is infinite).
pub const PSNR_IDENTICAL: f64 = 999.0;

/// Compares `a` and `b` (same size) on their 8-bit RGB.
pub fn compare(a: &Image, b: &Image) -> Comparison {
    let (qa, qb) = (a.to_rgb8(), b.to_rgb8());
    let (mut sum, mut max, mut differing) = (0.0f64, 0u8, 0usize);
    for (x, y) in qa.iter().zip(&qb) {
        let d = x.abs_diff(*y);
        sum += f64::from(d) * f64::from(d);
        max = max.max(d);
        differing += usize::from(d > 0);
    }
    let mse = sum / qa.len().max(1) as f64;
    Comparison {
        psnr_db: if mse == 0.0 {
            PSNR_IDENTICAL
        } else {
            10.0 * (255.0 * 255.0 / mse).log10()
        },
        max_abs_8bit: max,
        differing,
    }
}

/// The 8-bit difference |a − b| × `gain` per channel, as an image to look at.
pub fn difference_image(a: &Image, b: &Image, gain: f64) -> Image {
    let pixels = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| {
            let d = |c: usize| {
                (f64::from(quantize(p[c]).abs_diff(quantize(q[c]))) * gain / 255.0).min(1.0)
            };
            [d(0), d(1), d(2), 1.0]
        })
        .collect();
    Image {
        width: a.width,
        height: a.height,
        pixels,
    }
}
