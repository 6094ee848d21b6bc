//! The memory budget (`--max-memory`): its parser, the estimate of a render's parts and the
//! refusal of one that would exceed it, for every command that renders.

use linesample::{RenderOptions, Scene};

/// A byte count: an integer with an optional binary suffix K, M, G or T (`8G` = 8 GiB).
pub fn parse_bytes(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let (digits, shift) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => {
            let shift = match c.to_ascii_uppercase() {
                'K' => 10,
                'M' => 20,
                'G' => 30,
                'T' => 40,
                _ => return Err(format!("'{s}': the suffix must be K, M, G or T")),
            };
            (&t[..i], shift)
        }
        _ => (t, 0),
    };
    let n: u64 = digits
        .parse()
        .map_err(|_| format!("'{s}' is not a size (an integer, optionally with K, M, G or T)"))?;
    n.checked_mul(1 << shift)
        .ok_or_else(|| format!("'{s}' is too large"))
}

/// Refuses a render of `scene` with `options` whose estimated memory exceeds `budget`
/// bytes, naming the estimate and its parts ([`linesample::render::memory_estimate`]: what
/// the method's engine builds): the whole image in memory, or with `stream` the bands of
/// `band_rows` rows held at once ([`linesample::frame::MemoryEstimate::in_bands`]). A
/// refused in-memory render that would fit streamed says so.
pub fn check_memory(
    scene: &Scene,
    options: &RenderOptions,
    budget: u64,
    stream: bool,
    band_rows: u32,
) -> Result<(), String> {
    let e = linesample::render::memory_estimate(scene, options);
    let streamed = e.in_bands(scene.width, band_rows);
    if stream {
        let mut parts = estimate_parts(&streamed, 1);
        parts[0].0 = "bands";
        return check_budget("the streamed render", &parts, budget);
    }
    check_budget("the render", &estimate_parts(&e, 1), budget).map_err(|refusal| {
        if streamed.total() <= budget {
            let mib = streamed.total() as f64 / (1u64 << 20) as f64;
            format!("{refusal}; with --stream it would need about {mib:.0} MiB")
        } else {
            refusal
        }
    })
}

/// The parts of `copies` renders' memory at once, for [`check_budget`] (the hybrid's mask
/// only where there is one).
pub fn estimate_parts(
    e: &linesample::frame::MemoryEstimate,
    copies: u64,
) -> Vec<(&'static str, u64)> {
    let mut parts = vec![
        ("image", e.image * copies),
        ("triangles", e.triangles * copies),
        ("lists", e.lists * copies),
    ];
    if e.mask > 0 {
        parts.push(("mask", e.mask * copies));
    }
    parts
}

/// Refuses work (`what`: "the render", "the study") whose estimated memory, the sum of
/// `parts`, exceeds `budget` bytes (`--max-memory`), naming the estimate and its parts.
pub fn check_budget(what: &str, parts: &[(&str, u64)], budget: u64) -> Result<(), String> {
    let total: u64 = parts.iter().map(|p| p.1).fold(0, u64::saturating_add);
    if total <= budget {
        return Ok(());
    }
    let mib = |b: u64| b as f64 / (1u64 << 20) as f64;
    let parts: Vec<String> = parts
        .iter()
        .map(|(name, b)| format!("{name} {:.0}", mib(*b)))
        .collect();
    Err(format!(
        "{what} would need about {:.0} MiB ({}), more than --max-memory {:.0} MiB",
        mib(total),
        parts.join(", "),
        mib(budget)
    ))
}
