//! HDR environments for image-based lighting: equirectangular images, cube maps with the face
//! order and orientation of WebGPU and Vulkan, the built-in procedural sky and loading from
//! files. GGX prefiltering into roughness levels is `prefilter`'s job, nine-coefficient
//! spherical-harmonic irradiance `irradiance`'s; both are re-exported here.
//!
//! Directions are right-handed with +Y up. Cube faces are in the order +X, −X, +Y, −Y, +Z, −Z
//! (array layers 0 to 5 of a WebGPU or Vulkan cube texture); texel (x, y) of a face has
//! y = 0 at the top, and its centre direction is that of the Vulkan specification's
//! cube-map face selection (§16.5.4), so a face written here can be uploaded as it is.
//! Equirectangular images map u = 0.5 + atan2(x, −z) / 2π across and v = acos(y) / π down
//! (the top row is +Y; the centre column looks along −Z).

use core::f64::consts::PI;
use std::fmt;

use glam::{DVec2, DVec3};

pub(crate) mod convolve;
mod irradiance;
#[cfg(feature = "io")]
mod load;
pub(crate) mod prefilter;
mod resample;

pub use irradiance::{irradiance_cube, project_sh9, sh9_irradiance_at};
#[cfg(feature = "io")]
pub use load::{decode, load, load_with, EnvFormat, DEFAULT_MAX_PIXELS};
pub use prefilter::{
    check_prefilter, level_roughness, prefilter, prefilter_cells, prefilter_owned,
    prefilter_texels, PrefilterMethod, PREFILTER_DEFAULT_SAMPLES,
};

/// Linear RGB radiance.
pub type Rgb = [f32; 3];

/// Why an environment could not be had.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EnvError {
    /// The file could not be read (missing, unreadable).
    Read {
        /// The file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The file was read but is not a valid `.hdr` or `.exr` image (malformed, truncated).
    Decode {
        /// The file.
        path: String,
        /// The decoder's reason.
        reason: String,
    },
    /// An environment specification that is neither `builtin`, `uniform:R,G,B` with three
    /// finite numbers ≥ 0, nor a file.
    Spec(String),
    /// A prefilter level count outside `[1, 16]`.
    Levels(usize),
    /// An importance-sampled prefilter with no samples or more than 2²⁴.
    Samples(u32),
    /// A cube to prefilter whose size is not a power of two (its mips must nest).
    Size(usize),
    /// A file over a budget: more pixels than the budget, or more bytes than the budget's
    /// largest file.
    TooLarge {
        /// The file.
        path: String,
        /// What is over which budget.
        reason: String,
    },
}

impl fmt::Display for EnvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EnvError::Read { path, reason } => {
                write!(f, "cannot read environment {path}: {reason}")
            }
            EnvError::Decode { path, reason } => write!(
                f,
                "environment {path} is not a valid .hdr or .exr image: {reason}"
            ),
            EnvError::Spec(spec) => write!(
                f,
                "expected uniform:R,G,B with three finite numbers >= 0, got '{spec}'"
            ),
            EnvError::Levels(levels) => {
                write!(f, "levels must be in [1, 16], got {levels}")
            }
            EnvError::Samples(samples) => write!(
                f,
                "samples must be in [1, {}], got {samples}",
                crate::ibl::MAX_SAMPLES
            ),
            EnvError::Size(size) => write!(
                f,
                "a cube to prefilter needs a power-of-two size, got {size}"
            ),
            EnvError::TooLarge { path, reason } => write!(f, "environment {path} {reason}"),
        }
    }
}

impl std::error::Error for EnvError {}

/// a + (b − a) t per channel.
fn lerp_rgb(a: Rgb, b: Rgb, t: f32) -> Rgb {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// The weighted mean of radiances, given as (weight, radiance), accumulated in f64.
pub(crate) fn weighted_mean(items: impl IntoIterator<Item = (f64, Rgb)>) -> Rgb {
    let (mut sum, mut total) = ([0.0f64; 3], 0.0);
    for (w, t) in items {
        for (s, c) in sum.iter_mut().zip(t) {
            *s += c as f64 * w;
        }
        total += w;
    }
    sum.map(|s| (s / total) as f32)
}

/// Per-channel minimum, maximum and weighted mean of radiances given as (weight, radiance).
fn weighted_stats(items: impl IntoIterator<Item = (f64, Rgb)>) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let (mut lo, mut hi, mut sum) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3], [0.0; 3]);
    let mut total = 0.0;
    for (w, t) in items {
        for c in 0..3 {
            lo[c] = lo[c].min(t[c] as f64);
            hi[c] = hi[c].max(t[c] as f64);
            sum[c] += t[c] as f64 * w;
        }
        total += w;
    }
    (lo, hi, sum.map(|s| s / total))
}

/// The bilinear blend of the four taps at (x0, y0) … (x0 + 1, y0 + 1) with weights (tx, ty).
fn bilinear(tap: impl Fn(f64, f64) -> Rgb, x0: f64, y0: f64, tx: f32, ty: f32) -> Rgb {
    let top = lerp_rgb(tap(x0, y0), tap(x0 + 1.0, y0), tx);
    let bottom = lerp_rgb(tap(x0, y0 + 1.0), tap(x0 + 1.0, y0 + 1.0), tx);
    lerp_rgb(top, bottom, ty)
}

/// An equirectangular HDR image.
#[derive(Clone, Debug, PartialEq)]
pub struct Equirect {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Row-major linear RGB, top row first.
    pub pixels: Vec<Rgb>,
}

impl Equirect {
    /// The direction at image coordinates (u, v) ∈ [0, 1]².
    pub fn direction(u: f64, v: f64) -> DVec3 {
        let phi = (u - 0.5) * 2.0 * PI;
        let theta = v * PI;
        DVec3::new(
            theta.sin() * phi.sin(),
            theta.cos(),
            -theta.sin() * phi.cos(),
        )
    }

    /// Image coordinates (u, v) of a direction (any length but zero).
    pub fn coordinates(d: DVec3) -> DVec2 {
        let d = d.normalize_or(DVec3::Y);
        DVec2::new(
            0.5 + d.x.atan2(-d.z) / (2.0 * PI),
            d.y.clamp(-1.0, 1.0).acos() / PI,
        )
    }

    /// Bilinear radiance towards `d`: wrapping across, clamped at the poles.
    pub fn sample(&self, d: DVec3) -> Rgb {
        let uv = Self::coordinates(d);
        let fx = uv.x * self.width as f64 - 0.5;
        let fy = (uv.y * self.height as f64 - 0.5).clamp(0.0, (self.height - 1) as f64);
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = ((fx - x0) as f32, (fy - y0) as f32);
        let w = self.width as i64;
        let at = |x: f64, y: f64| {
            let xi = (x as i64).rem_euclid(w) as usize;
            let yi = (y as usize).min(self.height - 1);
            self.pixels[yi * self.width + xi]
        };
        bilinear(at, x0, y0, tx, ty)
    }

    /// Per-channel minimum, maximum and solid-angle-weighted mean, each pixel weighted by its
    /// exact solid angle, Δφ (cos θ_top − cos θ_bottom).
    pub fn stats(&self) -> ([f64; 3], [f64; 3], [f64; 3]) {
        weighted_stats(
            self.pixels
                .chunks(self.width)
                .enumerate()
                .flat_map(|(y, row)| {
                    let band = (PI * y as f64 / self.height as f64).cos()
                        - (PI * (y + 1) as f64 / self.height as f64).cos();
                    row.iter().map(move |&t| (band, t))
                }),
        )
    }

    /// The image of a cube map, `width` × `width / 2`, by bilinear cube sampling.
    pub fn from_cube(cube: &Cube, width: usize) -> Equirect {
        let height = (width / 2).max(1);
        let mut pixels = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                let d = Self::direction(
                    (x as f64 + 0.5) / width as f64,
                    (y as f64 + 0.5) / height as f64,
                );
                pixels.push(cube.sample(d));
            }
        }
        Equirect {
            width,
            height,
            pixels,
        }
    }
}

/// A cube map: six square faces of `size` × `size` texels, in the order +X, −X, +Y, −Y, +Z, −Z.
#[derive(Clone, Debug, PartialEq)]
pub struct Cube {
    /// Texels per side of a face.
    pub size: usize,
    /// Row-major linear RGB per face, top row first.
    pub faces: [Vec<Rgb>; 6],
}

/// The unit direction through face coordinates (sc, tc) ∈ [−1, 1]² of `face` (Vulkan's table,
/// inverted). Values outside [−1, 1] continue the face's plane.
pub fn face_direction(face: usize, sc: f64, tc: f64) -> DVec3 {
    let d = match face {
        0 => DVec3::new(1.0, -tc, -sc),
        1 => DVec3::new(-1.0, -tc, sc),
        2 => DVec3::new(sc, 1.0, tc),
        3 => DVec3::new(sc, -1.0, -tc),
        4 => DVec3::new(sc, -tc, 1.0),
        _ => DVec3::new(-sc, -tc, -1.0),
    };
    d.normalize()
}

/// The face of a direction and its coordinates (sc, tc) ∈ [−1, 1]² (Vulkan's selection).
pub fn face_of(d: DVec3) -> (usize, f64, f64) {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 {
            (0, -d.z / a.x, -d.y / a.x)
        } else {
            (1, d.z / a.x, -d.y / a.x)
        }
    } else if a.y >= a.z {
        if d.y >= 0.0 {
            (2, d.x / a.y, d.z / a.y)
        } else {
            (3, d.x / a.y, -d.z / a.y)
        }
    } else if d.z >= 0.0 {
        (4, d.x / a.z, -d.y / a.z)
    } else {
        (5, -d.x / a.z, -d.y / a.z)
    }
}

/// The solid angle of the square [x0, x1] × [y0, y1] of a face at unit distance.
fn square_solid_angle(x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
    let area = |x: f64, y: f64| (x * y).atan2((x * x + y * y + 1.0).sqrt());
    area(x1, y1) - area(x0, y1) - area(x1, y0) + area(x0, y0)
}

impl Cube {
    /// A cube whose texel centres take `radiance` of their direction.
    pub fn from_fn(size: usize, radiance: impl Fn(DVec3) -> Rgb + Sync) -> Cube {
        Cube::from_fn_texel(size, |face, x, y| {
            radiance(Self::texel_direction(size, face, x, y))
        })
    }

    /// A cube whose texel (x, y) of `face` takes `texel(face, x, y)`, the faces in parallel.
    pub(crate) fn from_fn_texel(
        size: usize,
        texel: impl Fn(usize, usize, usize) -> Rgb + Sync,
    ) -> Cube {
        let faces: Vec<Vec<Rgb>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..6)
                .map(|face| {
                    let texel = &texel;
                    scope.spawn(move || {
                        (0..size * size)
                            .map(|k| texel(face, k % size, k / size))
                            .collect()
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a cube face thread panicked"))
                .collect()
        });
        Cube {
            size,
            faces: faces.try_into().expect("six faces"),
        }
    }

    /// The cube of an equirectangular image: each texel the mean of the bilinear image over
    /// its solid angle, read on a grid no coarser than the image's pixels, so that the cube
    /// keeps the image's mean ([`Equirect::stats`]) however much finer the image is.
    pub fn from_equirect(image: &Equirect, size: usize) -> Cube {
        // A texel spans at most 2/size radians, read at half a pixel or finer; a pixel spans
        // at least min(π/h, 2π/w) at the equator (the image's pixels narrow towards its
        // poles, which hold little area).
        let pixel = (PI / image.height as f64).min(2.0 * PI / image.width as f64);
        let readings = (4.0 / size as f64 / pixel).ceil() as usize;
        Cube::averaged(size, readings.max(1), |d| image.sample(d))
    }

    /// The direction through the centre of texel (x, y) of `face`.
    pub fn texel_direction(size: usize, face: usize, x: usize, y: usize) -> DVec3 {
        let s = size as f64;
        face_direction(
            face,
            2.0 * (x as f64 + 0.5) / s - 1.0,
            2.0 * (y as f64 + 0.5) / s - 1.0,
        )
    }

    /// The exact solid angle of texel (x, y) of any face.
    pub fn texel_solid_angle(size: usize, x: usize, y: usize) -> f64 {
        let s = size as f64;
        let c = |i: usize| 2.0 * i as f64 / s - 1.0;
        square_solid_angle(c(x), c(y), c(x + 1), c(y + 1))
    }

    /// The texel nearest to a direction.
    pub fn fetch(&self, d: DVec3) -> Rgb {
        let (face, sc, tc) = face_of(d);
        let s = self.size as f64;
        let x = (((sc + 1.0) * 0.5 * s) as usize).min(self.size - 1);
        let y = (((tc + 1.0) * 0.5 * s) as usize).min(self.size - 1);
        self.faces[face][y * self.size + x]
    }

    /// Bilinear radiance towards `d`, without seams: a tap that falls off its face is taken
    /// from the neighbouring face, through the direction of that tap's texel centre.
    pub fn sample(&self, d: DVec3) -> Rgb {
        let (face, sc, tc) = face_of(d);
        let s = self.size as f64;
        let fx = (sc + 1.0) * 0.5 * s - 0.5;
        let fy = (tc + 1.0) * 0.5 * s - 0.5;
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = ((fx - x0) as f32, (fy - y0) as f32);
        let tap = |x: f64, y: f64| {
            if x >= 0.0 && y >= 0.0 && x < s && y < s {
                self.faces[face][y as usize * self.size + x as usize]
            } else {
                self.fetch(face_direction(
                    face,
                    2.0 * (x + 0.5) / s - 1.0,
                    2.0 * (y + 0.5) / s - 1.0,
                ))
            }
        };
        bilinear(tap, x0, y0, tx, ty)
    }

    /// Half the size, each texel the solid-angle-weighted mean of the four it covers (the next
    /// mip level), so that the mean radiance over the sphere is kept; a 1-texel cube stays.
    /// An odd size drops its last row and column.
    pub fn downsample(&self) -> Cube {
        if self.size == 1 {
            return self.clone();
        }
        let n = self.size / 2;
        let solid_angle: Vec<f64> = (0..self.size * self.size)
            .map(|k| Self::texel_solid_angle(self.size, k % self.size, k / self.size))
            .collect();
        let faces = self.faces.each_ref().map(|face| {
            let mut out = Vec::with_capacity(n * n);
            for y in 0..n {
                for x in 0..n {
                    out.push(weighted_mean([(0, 0), (1, 0), (0, 1), (1, 1)].map(
                        |(dx, dy)| {
                            let k = (2 * y + dy) * self.size + 2 * x + dx;
                            (solid_angle[k], face[k])
                        },
                    )));
                }
            }
            out
        });
        Cube { size: n, faces }
    }

    /// Every texel with its direction and solid angle.
    pub fn texels(&self) -> impl Iterator<Item = (DVec3, f64, Rgb)> + '_ {
        (0..6).flat_map(move |face| {
            (0..self.size * self.size).map(move |k| {
                let (x, y) = (k % self.size, k / self.size);
                (
                    Self::texel_direction(self.size, face, x, y),
                    Self::texel_solid_angle(self.size, x, y),
                    self.faces[face][k],
                )
            })
        })
    }

    /// Per-channel minimum, maximum and solid-angle-weighted mean.
    pub fn stats(&self) -> ([f64; 3], [f64; 3], [f64; 3]) {
        weighted_stats(self.texels().map(|(_, w, t)| (w, t)))
    }
}

/// The built-in sun: its direction, its disc's angular radius and its disc's radiance.
const SUN: ([f64; 3], f64, [f64; 3]) = ([0.3, 0.57, -0.76], 1.5, [1000.0, 900.0, 700.0]);

/// Radiance of the built-in environment: a sky from a pale horizon to a deep zenith, a sun of
/// radiance 1000 (a disc of 1.5° radius at 35° elevation, large enough for a 128-texel cube to
/// see, with a soft glow), and a warm grey ground.
pub fn builtin_sky(d: DVec3) -> Rgb {
    let d = d.normalize_or(DVec3::Y);
    let mut rgb = builtin_sky_without_disc(d);
    if sun_disc_cosine(d) > SUN.1.to_radians().cos() {
        for (c, sun) in rgb.iter_mut().zip(SUN.2) {
            *c += sun as f32;
        }
    }
    rgb
}

/// The cosine of the angle between unit `d` and the built-in sun.
fn sun_disc_cosine(d: DVec3) -> f64 {
    d.dot(DVec3::from(SUN.0).normalize())
}

/// [`builtin_sky`] without the sun's disc: continuous but at the horizon.
fn builtin_sky_without_disc(d: DVec3) -> Rgb {
    let glow = 8.0 * ((sun_disc_cosine(d) - 1.0) * 40.0).exp();
    let rgb = if d.y >= 0.0 {
        let t = d.y.sqrt();
        let horizon = DVec3::new(1.6, 1.7, 1.9);
        let zenith = DVec3::new(0.35, 0.6, 1.4);
        horizon * (1.0 - t) + zenith * t + DVec3::new(1.0, 0.9, 0.7) * glow
    } else {
        let t = (-d.y).min(1.0);
        DVec3::new(0.35, 0.3, 0.25) * (1.0 - 0.5 * t) + DVec3::splat(1.6 * (1.0 - t).powi(8) * 0.2)
    };
    [rgb.x as f32, rgb.y as f32, rgb.z as f32]
}

/// The built-in sky as a cube of texel means: the sky read on a 2 × 2 grid per texel (the
/// horizon falls on texel edges of an even-sized cube), the disc added by the fraction of
/// each texel near it that it covers, counted on a 64 × 64 grid.
fn builtin_sky_cube(size: usize) -> Cube {
    let mut cube = Cube::averaged(size, 2, |d| builtin_sky_without_disc(d.normalize()));
    let cos_disc = SUN.1.to_radians().cos();
    // A texel's centre lies within its circumradius (< 2√2/size radians) of any of its points.
    let reach = (SUN.1.to_radians() + 2.0 * core::f64::consts::SQRT_2 / size as f64).min(PI);
    const GRID: usize = 64;
    for face in 0..6 {
        for k in 0..size * size {
            let (x, y) = (k % size, k / size);
            if sun_disc_cosine(Cube::texel_direction(size, face, x, y)) < reach.cos() {
                continue;
            }
            let (mut covered, mut total) = (0.0, 0.0);
            for (d, w) in resample::sub_texels(size, face, x, y, GRID) {
                if sun_disc_cosine(d) > cos_disc {
                    covered += w;
                }
                total += w;
            }
            let texel = &mut cube.faces[face][k];
            for (c, sun) in texel.iter_mut().zip(SUN.2) {
                *c += (sun * covered / total) as f32;
            }
        }
    }
    cube
}

/// An environment to light with.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// The built-in procedural sky ([`builtin_sky`]).
    Builtin,
    /// A constant radiance.
    Uniform(Rgb),
    /// An equirectangular image.
    Image(Equirect),
}

impl Source {
    /// Radiance towards `d`.
    pub fn radiance(&self, d: DVec3) -> Rgb {
        match self {
            Source::Builtin => builtin_sky(d),
            Source::Uniform(c) => *c,
            Source::Image(e) => e.sample(d),
        }
    }

    /// The environment as a cube map of `size`, each texel the mean radiance over its solid
    /// angle: an image by [`Cube::from_equirect`], the built-in sky with its sun's disc
    /// integrated apart, so that the cube's mean is the sky's (within 1e-4 at 64 texels and
    /// more, tests/env.rs).
    pub fn to_cube(&self, size: usize) -> Cube {
        match self {
            Source::Builtin => builtin_sky_cube(size),
            Source::Uniform(c) => Cube::from_fn(size, |_| *c),
            Source::Image(e) => Cube::from_equirect(e, size),
        }
    }

    /// `builtin`, `uniform:R,G,B` (each ≥ 0 and finite); a file needs [`load`] (feature `io`).
    pub fn parse(spec: &str) -> Option<Result<Source, EnvError>> {
        if spec == "builtin" {
            return Some(Ok(Source::Builtin));
        }
        let rgb = spec.strip_prefix("uniform:")?;
        let parts: Vec<Option<f32>> = rgb
            .split(',')
            .map(|p| {
                p.trim()
                    .parse::<f32>()
                    .ok()
                    .filter(|v| v.is_finite() && *v >= 0.0)
            })
            .collect();
        Some(match parts.as_slice() {
            [Some(r), Some(g), Some(b)] => Ok(Source::Uniform([*r, *g, *b])),
            _ => Err(EnvError::Spec(spec.to_string())),
        })
    }
}
