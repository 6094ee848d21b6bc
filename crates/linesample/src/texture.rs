//! Textures as the renderer holds them: decoded texels (linear RGB), a sampler's wrap and
//! filter modes, and a mip chain for minification. Decoding image files is not done here
//! (the core has no I/O and no codecs): `linesample-mesh` decodes and hands over texels.
//!
//! Conventions (glTF 2.0, §3.8 "Textures", and the sampler's OpenGL semantics): texture
//! coordinate `(0, 0)` is the top-left corner of the image (its first texel row), `u` runs
//! right and `v` down; `(1, 1)` is the bottom-right corner. Texel `(i, j)` covers
//! `[i, i + 1)/w × [j, j + 1)/h` and its centre is at `((i + 0.5)/w, (j + 0.5)/h)`. Nearest
//! filtering takes the texel that covers the point; linear filtering interpolates between
//! the four texel centres around it (bilinear). Wrap modes extend the texel grid beyond the
//! image: repeat (`i mod w`), clamp to edge, mirrored repeat (period `2w`, reflected).
//!
//! Mip level `l + 1` halves level `l` in each direction (at least 1 texel), each texel the
//! mean of the 2×2 texels it covers (an odd last column or row is averaged with a copy of
//! itself), so every level keeps the image's mean of a power-of-two texture exactly.

use glam::DVec3;

/// The most texels a texture (level 0) may have: 4096² (192 MiB of f32 RGB; the mip chain
/// adds a third). Checked before anything is allocated.
pub const MAX_TEXELS: u64 = 1 << 24;

/// The longest side of a texture, in texels.
pub const MAX_SIDE: u32 = 16384;

/// How texel indices beyond the image are wrapped (glTF sampler `wrapS` / `wrapT`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Wrap {
    /// `i mod size` (glTF's default, 10497 REPEAT).
    #[default]
    Repeat,
    /// The nearest edge texel (33071 CLAMP_TO_EDGE).
    ClampToEdge,
    /// Reflected every other period (33648 MIRRORED_REPEAT).
    MirroredRepeat,
}

impl Wrap {
    /// Texel index `i` wrapped into `0..size` (`size ≥ 1`).
    pub fn index(self, i: i64, size: u32) -> u32 {
        let n = i64::from(size);
        let k = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::ClampToEdge => i.clamp(0, n - 1),
            Wrap::MirroredRepeat => {
                let k = i.rem_euclid(2 * n);
                if k >= n {
                    2 * n - 1 - k
                } else {
                    k
                }
            }
        };
        k as u32
    }

    /// The indices of texels `i` and `i + 1` (a bilinear read's pair), the same as
    /// `(self.index(i, size), self.index(i + 1, size))`: for `Repeat` with one remainder
    /// instead of two, a mask where `size` is a power of two (two's complement makes
    /// `i & (n − 1)` the Euclidean remainder for negative `i` too). Bilinear reads are most
    /// of a textured line render's time (issue 29).
    #[inline]
    pub fn pair(self, i: i64, size: u32) -> (u32, u32) {
        match self {
            Wrap::Repeat => {
                let n = i64::from(size);
                let a = if size.is_power_of_two() {
                    (i & (n - 1)) as u32
                } else {
                    i.rem_euclid(n) as u32
                };
                (a, if a + 1 == size { 0 } else { a + 1 })
            }
            _ => (self.index(i, size), self.index(i + 1, size)),
        }
    }
}

/// `x.floor()` for finite `x`, without the library call that `f64::floor` is on targets
/// without SSE4.1 (6 % of a textured line render): truncation, one down for negative
/// non-integers; beyond 2⁵², where every `f64` is an integer, `x` itself. Differs from
/// `floor` only in the sign of a zero result for `x = −0`, which the bilinear read, the one
/// caller, never passes (`u·W − 0.5` is never `−0`).
#[inline]
fn floor_finite(x: f64) -> f64 {
    if x.abs() >= 4_503_599_627_370_496.0 {
        return x;
    }
    let t = x as i64 as f64;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

/// How a texture is filtered when magnified (glTF sampler `magFilter`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TexelFilter {
    /// The texel covering the point (9728 NEAREST): blocky.
    Nearest,
    /// Bilinear between the four nearest texel centres (9729 LINEAR): smooth.
    #[default]
    Linear,
}

/// A sampler: wrap modes in `u` and `v` and the magnification filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sampler {
    /// Wrap mode along `u` (glTF `wrapS`).
    pub wrap_u: Wrap,
    /// Wrap mode along `v` (glTF `wrapT`).
    pub wrap_v: Wrap,
    /// Magnification filter.
    pub mag: TexelFilter,
}

/// Why a texture could not be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TextureError {
    /// A side is zero or longer than [`MAX_SIDE`], or the texel count exceeds [`MAX_TEXELS`].
    #[error("a {width}×{height} texture exceeds the limits (sides 1 to {MAX_SIDE}, at most {MAX_TEXELS} texels)")]
    TooLarge {
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
    },
    /// The texel list does not hold `width × height` texels.
    #[error("a {width}×{height} texture needs {} texels, got {got}", u64::from(*width) * u64::from(*height))]
    WrongLength {
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
        /// Texels given.
        got: usize,
    },
    /// A texel is negative or not finite.
    #[error("texel {0} is negative or not finite")]
    BadTexel(usize),
}

/// Checks a texture's size before its texels are allocated.
pub fn check_size(width: u32, height: u32) -> Result<(), TextureError> {
    let ok = (1..=MAX_SIDE).contains(&width)
        && (1..=MAX_SIDE).contains(&height)
        && u64::from(width) * u64::from(height) <= MAX_TEXELS;
    if ok {
        Ok(())
    } else {
        Err(TextureError::TooLarge { width, height })
    }
}

/// One mip level: `width × height` texels, row-major from the top row.
#[derive(Clone, Debug, PartialEq)]
struct Level {
    width: u32,
    height: u32,
    texels: Vec<[f32; 3]>,
}

impl Level {
    fn texel(&self, i: u32, j: u32) -> DVec3 {
        let t = self.texels[(j as usize) * (self.width as usize) + i as usize];
        DVec3::new(t[0].into(), t[1].into(), t[2].into())
    }

    /// The next smaller level (see the module doc).
    fn halved(&self) -> Level {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut texels = Vec::with_capacity(w as usize * h as usize);
        for j in 0..h {
            for i in 0..w {
                let (i0, j0) = (2 * i, 2 * j);
                let (i1, j1) = ((i0 + 1).min(self.width - 1), (j0 + 1).min(self.height - 1));
                let (i0, j0) = (i0.min(self.width - 1), j0.min(self.height - 1));
                let mean = (self.texel(i0, j0)
                    + self.texel(i1, j0)
                    + self.texel(i0, j1)
                    + self.texel(i1, j1))
                    / 4.0;
                texels.push(mean.as_vec3().to_array());
            }
        }
        Level {
            width: w,
            height: h,
            texels,
        }
    }
}

/// A decoded texture: linear RGB texels, its sampler, and its mip chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    levels: Vec<Level>,
    /// How it is sampled.
    pub sampler: Sampler,
}

impl Texture {
    /// A texture of `width × height` linear-RGB texels (row-major from the top row, each
    /// finite and non-negative), with its mip chain built.
    pub fn new(
        width: u32,
        height: u32,
        texels: Vec<[f32; 3]>,
        sampler: Sampler,
    ) -> Result<Texture, TextureError> {
        check_size(width, height)?;
        if texels.len() as u64 != u64::from(width) * u64::from(height) {
            return Err(TextureError::WrongLength {
                width,
                height,
                got: texels.len(),
            });
        }
        if let Some(k) = texels
            .iter()
            .position(|t| t.iter().any(|c| !c.is_finite() || *c < 0.0))
        {
            return Err(TextureError::BadTexel(k));
        }
        let mut levels = vec![Level {
            width,
            height,
            texels,
        }];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = last.halved();
            levels.push(next);
        }
        Ok(Texture { levels, sampler })
    }

    /// Width and height of level 0, in texels.
    pub fn size(&self) -> (u32, u32) {
        (self.levels[0].width, self.levels[0].height)
    }

    /// The number of mip levels (1 for a 1×1 texture).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Width and height of mip level `level` (clamped to the last level), in texels.
    pub fn level_size(&self, level: usize) -> (u32, u32) {
        let l = &self.levels[level.min(self.levels.len() - 1)];
        (l.width, l.height)
    }

    /// The texture at `(u, v)` on level 0 with the sampler's magnification filter: what a
    /// point sample sees (see the module doc for the conventions).
    pub fn sample(&self, u: f64, v: f64) -> DVec3 {
        self.sample_level(0, u, v, self.sampler.mag)
    }

    /// The texture at `(u, v)` at level of detail `lod` (log₂ of the footprint in level-0
    /// texels): at `lod ≤ 0` as [`Texture::sample`]; above, bilinear on the two levels
    /// around `lod`, blended linearly between them (trilinear, OpenGL's
    /// LINEAR_MIPMAP_LINEAR).
    pub fn sample_lod(&self, u: f64, v: f64, lod: f64) -> DVec3 {
        if lod.is_nan() || lod <= 0.0 {
            return self.sample(u, v);
        }
        let top = (self.levels.len() - 1) as f64;
        let lod = lod.min(top);
        let l0 = lod.floor();
        let f = lod - l0;
        let a = self.sample_level(l0 as usize, u, v, TexelFilter::Linear);
        if f == 0.0 {
            return a;
        }
        let b = self.sample_level(l0 as usize + 1, u, v, TexelFilter::Linear);
        a * (1.0 - f) + b * f
    }

    fn sample_level(&self, level: usize, u: f64, v: f64, filter: TexelFilter) -> DVec3 {
        let l = &self.levels[level];
        let (wu, wv) = (self.sampler.wrap_u, self.sampler.wrap_v);
        let (x, y) = (u * f64::from(l.width), v * f64::from(l.height));
        if !(x.is_finite() && y.is_finite()) {
            return DVec3::ZERO;
        }
        // Beyond ±2⁶² texels every wrap is meaningless; clamp so the casts cannot overflow.
        let cast = |t: f64| t.clamp(-4.6e18, 4.6e18) as i64;
        match filter {
            TexelFilter::Nearest => l.texel(
                wu.index(cast(x.floor()), l.width),
                wv.index(cast(y.floor()), l.height),
            ),
            TexelFilter::Linear => {
                let (x, y) = (x - 0.5, y - 0.5);
                let (x0, y0) = (floor_finite(x), floor_finite(y));
                let (fx, fy) = (x - x0, y - y0);
                let (i0, j0) = (cast(x0), cast(y0));
                let (ia, ib) = wu.pair(i0, l.width);
                let (ja, jb) = wv.pair(j0, l.height);
                let top = l.texel(ia, ja) * (1.0 - fx) + l.texel(ib, ja) * fx;
                let bottom = l.texel(ia, jb) * (1.0 - fx) + l.texel(ib, jb) * fx;
                top * (1.0 - fy) + bottom * fy
            }
        }
    }
}

/// An 8-bit sRGB-encoded value as linear (the sRGB transfer function, IEC 61966-2-1), as
/// glTF specifies for base colour textures.
pub fn srgb_to_linear(byte: u8) -> f32 {
    let c = f64::from(byte) / 255.0;
    let l = if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    };
    l as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gray(w: u32, h: u32, f: impl Fn(u32, u32) -> f32, sampler: Sampler) -> Texture {
        let texels = (0..h)
            .flat_map(|j| (0..w).map(move |i| (i, j)))
            .map(|(i, j)| [f(i, j); 3])
            .collect();
        Texture::new(w, h, texels, sampler).unwrap()
    }

    #[test]
    fn wrap_modes_follow_the_sampler_definitions() {
        let idx = |w: Wrap| (-5..9).map(|i| w.index(i, 3)).collect::<Vec<_>>();
        assert_eq!(
            idx(Wrap::Repeat),
            [1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2]
        );
        assert_eq!(
            idx(Wrap::ClampToEdge),
            [0, 0, 0, 0, 0, 0, 1, 2, 2, 2, 2, 2, 2, 2]
        );
        assert_eq!(
            idx(Wrap::MirroredRepeat),
            [1, 2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0, 1, 2]
        );
    }

    proptest::proptest! {
        /// `Wrap::pair` is the two `index` calls it replaces, for every wrap mode, sizes
        /// powers of two and not, indices far out on both sides; `floor_finite` is `floor`
        /// (bit for bit, zero's sign included, away from −0) over magnitudes up to 2⁶².
        #[test]
        fn the_fast_paths_of_bilinear_reads_are_their_definitions(
            i in -(1i64 << 62)..(1i64 << 62),
            near in -70i64..70,
            size in 1u32..70,
            shift in 0u32..7,
            x in -4.6e18f64..4.6e18,
            small in -300.0f64..300.0,
        ) {
            for w in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat] {
                for n in [size, 1 << shift] {
                    for k in [i, near] {
                        proptest::prop_assert_eq!(w.pair(k, n), (w.index(k, n), w.index(k + 1, n)));
                    }
                }
            }
            for t in [x, small, small.round(), small.round() - 0.5] {
                if t != 0.0 {
                    proptest::prop_assert_eq!(floor_finite(t).to_bits(), t.floor().to_bits());
                }
            }
        }
    }

    /// Nearest takes the covering texel; linear is exact at texel centres and halfway
    /// between them (the mean of the two); both see (0, 0) as the top-left corner.
    #[test]
    fn nearest_and_linear_filters() {
        let ramp = |mag| {
            gray(
                4,
                2,
                |i, j| (i + 10 * j) as f32,
                Sampler {
                    wrap_u: Wrap::ClampToEdge,
                    wrap_v: Wrap::ClampToEdge,
                    mag,
                },
            )
        };
        let (n, l) = (ramp(TexelFilter::Nearest), ramp(TexelFilter::Linear));
        assert_eq!(n.sample(0.01, 0.01).x, 0.0);
        assert_eq!(n.sample(0.49, 0.01).x, 1.0);
        assert_eq!(n.sample(0.51, 0.99).x, 12.0);
        // Centres of texels (1, 0) and (2, 0), and halfway.
        assert_eq!(l.sample(1.5 / 4.0, 0.25).x, 1.0);
        assert_eq!(l.sample(2.0 / 4.0, 0.25).x, 1.5);
        // Halfway between the rows, at texel column 3's centre.
        assert_eq!(l.sample(3.5 / 4.0, 0.5).x, 8.0);
        // Clamped beyond the corner.
        assert_eq!(l.sample(-1.0, -1.0).x, 0.0);
    }

    /// A 1-texel checkerboard's mip levels: level 1 and above are its mean, 0.5, exactly;
    /// trilinear sampling far out is the mean too.
    #[test]
    fn mip_levels_keep_the_mean() {
        let t = gray(16, 16, |i, j| ((i + j) % 2) as f32, Sampler::default());
        assert_eq!(t.level_count(), 5);
        for lod in [1.0, 1.5, 2.0, 3.7, 4.0, 9.0] {
            for (u, v) in [(0.1, 0.2), (0.77, 0.31)] {
                assert_eq!(t.sample_lod(u, v, lod), DVec3::splat(0.5), "lod {lod}");
            }
        }
        assert!(t.sample_lod(0.5 / 16.0, 0.5 / 16.0, 0.0).x == 0.0);
    }

    #[test]
    fn sizes_and_texels_are_checked_before_use() {
        assert_eq!(
            check_size(100_000, 100_000),
            Err(TextureError::TooLarge {
                width: 100_000,
                height: 100_000
            })
        );
        assert!(check_size(0, 4).is_err());
        assert!(check_size(4096, 4096).is_ok());
        assert!(check_size(4097, 4096).is_err());
        let e = Texture::new(2, 2, vec![[0.0; 3]; 3], Sampler::default()).unwrap_err();
        assert_eq!(e.to_string(), "a 2×2 texture needs 4 texels, got 3");
        let e = Texture::new(
            1,
            2,
            vec![[0.0; 3], [f32::NAN, 0.0, 0.0]],
            Sampler::default(),
        );
        assert_eq!(e.unwrap_err(), TextureError::BadTexel(1));
    }

    /// The sRGB curve's fixed points and its published midpoint (0.5 ↦ 0.214).
    #[test]
    fn srgb_decodes_to_linear() {
        assert_eq!(srgb_to_linear(0), 0.0);
        assert_eq!(srgb_to_linear(255), 1.0);
        assert!((srgb_to_linear(128) - 0.2158605).abs() < 1e-6);
        assert!((srgb_to_linear(10) - 10.0 / 255.0 / 12.92).abs() < 1e-9);
    }
}
