//! Little-endian serialisation of a scene, exact (every `f64` as its bits), for pickling.
//!
//! Textures travel too (a textured scene pickles whole, so Dask workers render it as the
//! client would): after the triangles (each with a texture tag, 0 for none or `k + 1`, and
//! its three uv pairs), the texture count, and per texture its width, height, wrap modes,
//! magnification filter and level-0 texels as `f32` bits (the mip chain is rebuilt from
//! them, deterministically). Every count is checked against the bytes left before anything
//! is allocated, and texture sizes against the core's limits.

use glam::{DVec2, DVec3};
use linesample::camera::{Camera, Projection};
use linesample::scene::{Scene, TexCoords, Triangle};
use linesample::texture::{Sampler, TexelFilter, Texture, Wrap};
use std::sync::Arc;

const MAGIC: &[u8; 8] = b"lsscene2";

/// Bytes per triangle: 18 `f64` (vertices, colours), the texture tag, 6 `f64` (uv).
const TRIANGLE_BYTES: usize = 25 * 8;

fn wrap_code(w: Wrap) -> u64 {
    match w {
        Wrap::Repeat => 0,
        Wrap::ClampToEdge => 1,
        Wrap::MirroredRepeat => 2,
    }
}

fn wrap_of(k: u64) -> Option<Wrap> {
    [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat]
        .get(usize::try_from(k).ok()?)
        .copied()
}

/// Level-0 texels, row-major from the top: each read back exactly by a nearest,
/// clamped lookup at its centre (`f32` → `f64` → `f32` is exact).
fn texels(t: &Texture) -> Vec<[f32; 3]> {
    let mut exact = t.clone();
    exact.sampler = Sampler {
        wrap_u: Wrap::ClampToEdge,
        wrap_v: Wrap::ClampToEdge,
        mag: TexelFilter::Nearest,
    };
    let (w, h) = t.size();
    let (fw, fh) = (f64::from(w), f64::from(h));
    (0..h)
        .flat_map(|j| (0..w).map(move |i| (i, j)))
        .map(|(i, j)| {
            let c = exact.sample((f64::from(i) + 0.5) / fw, (f64::from(j) + 0.5) / fh);
            [c.x as f32, c.y as f32, c.z as f32]
        })
        .collect()
}

pub fn encode(s: &Scene) -> Vec<u8> {
    let mut b = Vec::with_capacity(64 + s.triangles.len() * TRIANGLE_BYTES);
    b.extend_from_slice(MAGIC);
    let u = |b: &mut Vec<u8>, x: u64| b.extend_from_slice(&x.to_le_bytes());
    let f = |b: &mut Vec<u8>, x: f64| b.extend_from_slice(&x.to_le_bytes());
    let v = |b: &mut Vec<u8>, x: DVec3| x.to_array().iter().for_each(|&c| f(b, c));
    u(&mut b, s.width as u64);
    u(&mut b, s.height as u64);
    v(&mut b, s.background);
    u(&mut b, s.cull_backfaces as u64);
    match &s.camera {
        None => u(&mut b, 0),
        Some(c) => {
            match c.projection {
                Projection::Perspective { tan_half_fov, near } => {
                    u(&mut b, 1);
                    f(&mut b, tan_half_fov);
                    f(&mut b, near);
                }
                Projection::Orthographic { half_height } => {
                    u(&mut b, 2);
                    f(&mut b, half_height);
                    f(&mut b, 0.0);
                }
            }
            for x in [c.eye, c.forward, c.right, c.up] {
                v(&mut b, x);
            }
            f(&mut b, c.aspect);
            u(&mut b, c.size.0 as u64);
            u(&mut b, c.size.1 as u64);
        }
    }
    u(&mut b, s.triangles.len() as u64);
    for t in &s.triangles {
        t.v.iter().chain(&t.colors).for_each(|&x| v(&mut b, x));
        let (tag, uv) = match &t.tex {
            None => (0, [DVec2::ZERO; 3]),
            Some(tc) => (u64::from(tc.texture) + 1, tc.uv),
        };
        u(&mut b, tag);
        uv.iter().for_each(|p| {
            f(&mut b, p.x);
            f(&mut b, p.y);
        });
    }
    u(&mut b, s.textures.len() as u64);
    for t in &s.textures {
        let (w, h) = t.size();
        u(&mut b, w.into());
        u(&mut b, h.into());
        u(&mut b, wrap_code(t.sampler.wrap_u));
        u(&mut b, wrap_code(t.sampler.wrap_v));
        u(&mut b, (t.sampler.mag == TexelFilter::Nearest).into());
        for c in texels(t).iter().flatten() {
            b.extend_from_slice(&c.to_bits().to_le_bytes());
        }
    }
    b
}

struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn u(&mut self) -> Option<u64> {
        let (head, rest) = self.0.split_first_chunk::<8>()?;
        self.0 = rest;
        Some(u64::from_le_bytes(*head))
    }
    fn f(&mut self) -> Option<f64> {
        self.u().map(f64::from_bits)
    }
    fn v(&mut self) -> Option<DVec3> {
        Some(DVec3::new(self.f()?, self.f()?, self.f()?))
    }
    fn f32(&mut self) -> Option<f32> {
        let (head, rest) = self.0.split_first_chunk::<4>()?;
        self.0 = rest;
        Some(f32::from_bits(u32::from_le_bytes(*head)))
    }
    fn texture(&mut self) -> Option<Texture> {
        let w = u32::try_from(self.u()?).ok()?;
        let h = u32::try_from(self.u()?).ok()?;
        let sampler = Sampler {
            wrap_u: wrap_of(self.u()?)?,
            wrap_v: wrap_of(self.u()?)?,
            mag: if self.u()? == 1 {
                TexelFilter::Nearest
            } else {
                TexelFilter::Linear
            },
        };
        linesample::texture::check_size(w, h).ok()?;
        let n = usize::try_from(u64::from(w) * u64::from(h)).ok()?;
        if self.0.len() < n.checked_mul(12)? {
            return None;
        }
        let mut texels = Vec::with_capacity(n);
        for _ in 0..n {
            texels.push([self.f32()?, self.f32()?, self.f32()?]);
        }
        Texture::new(w, h, texels, sampler).ok()
    }
}

pub fn decode(bytes: &[u8]) -> Option<Scene> {
    let mut r = Reader(bytes.strip_prefix(MAGIC)?);
    let width = u32::try_from(r.u()?).ok()?;
    let height = u32::try_from(r.u()?).ok()?;
    let background = r.v()?;
    let cull_backfaces = r.u()? != 0;
    let camera = match r.u()? {
        0 => None,
        k => {
            let (a, b) = (r.f()?, r.f()?);
            let projection = match k {
                1 => Projection::Perspective {
                    tan_half_fov: a,
                    near: b,
                },
                _ => Projection::Orthographic { half_height: a },
            };
            Some(Camera {
                eye: r.v()?,
                forward: r.v()?,
                right: r.v()?,
                up: r.v()?,
                projection,
                aspect: r.f()?,
                size: (u32::try_from(r.u()?).ok()?, u32::try_from(r.u()?).ok()?),
            })
        }
    };
    let n = usize::try_from(r.u()?).ok()?;
    if r.0.len() < n.checked_mul(TRIANGLE_BYTES)? {
        return None;
    }
    let mut triangles = Vec::with_capacity(n);
    for _ in 0..n {
        let (v, colors) = ([r.v()?, r.v()?, r.v()?], [r.v()?, r.v()?, r.v()?]);
        let tag = r.u()?;
        let mut uv = [DVec2::ZERO; 3];
        for p in &mut uv {
            *p = DVec2::new(r.f()?, r.f()?);
        }
        let tex = match tag {
            0 => None,
            k => Some(TexCoords {
                texture: u32::try_from(k - 1).ok()?,
                uv,
            }),
        };
        triangles.push(Triangle {
            v,
            colors,
            tex,
            v_end: None,
        });
    }
    let count = usize::try_from(r.u()?).ok()?;
    // Each texture takes at least its five words and one texel.
    if r.0.len() < count.checked_mul(5 * 8 + 12)? {
        return None;
    }
    let mut textures = Vec::with_capacity(count);
    for _ in 0..count {
        textures.push(Arc::new(r.texture()?));
    }
    let refs_ok = triangles.iter().all(|t| {
        t.tex
            .is_none_or(|tc| (tc.texture as usize) < count && tc.uv.iter().all(|p| p.is_finite()))
    });
    if !r.0.is_empty() || !refs_ok {
        return None;
    }
    Some(Scene {
        width,
        height,
        background,
        camera,
        cull_backfaces,
        triangles,
        textures,
    })
}
