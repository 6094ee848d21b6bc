//! What every render shares: the filter, method and engine from their names, the thread
//! pools, the GIL released while a render runs (cancelled by Ctrl-C), and images to and
//! from numpy arrays.

use crate::errors::error;
use linesample::engine::Progress;
use linesample::filter::{FilterKind, FilterSpec};
use linesample::{Engine, Image, Method};
use numpy::ndarray::Array;
use numpy::{PyArray3, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The filter request the CLI's `--filter/--sigma/--radius` make, validated.
pub(crate) fn filter_spec(
    py: Python<'_>,
    filter: &str,
    sigma: Option<f64>,
    radius: Option<f64>,
) -> PyResult<FilterSpec> {
    let kind: FilterKind = filter
        .parse()
        .map_err(|e| error(py, "FilterError", format!("filter: {e}")))?;
    FilterSpec::checked(kind, sigma, radius)
        .map_err(|e| error(py, "FilterError", format!("filter: {e}")))
}

/// The method the CLI's `--method/--spp/--sampler` select: `point` alone takes `spp` and
/// `sampler`; any other name is parsed by the registry.
pub(crate) fn method_of(
    py: Python<'_>,
    method: &str,
    spp: Option<u32>,
    sampler: Option<&str>,
) -> PyResult<Method> {
    let bad =
        |e: &dyn std::fmt::Display, what: &str| error(py, "MethodError", format!("{what}: {e}"));
    match method {
        "point" => Ok(Method::Point {
            spp: spp.unwrap_or(linesample::render::DEFAULT_SPP),
            sampler: sampler
                .unwrap_or("stratified")
                .parse()
                .map_err(|e| bad(&e, "sampler"))?,
        }),
        m => m.parse::<Method>().map_err(|e| bad(&e, "method")),
    }
}

pub(crate) fn engine_of(py: Python<'_>, engine: Option<&str>) -> PyResult<Option<Engine>> {
    engine
        .map(str::parse::<Engine>)
        .transpose()
        .map_err(|e| error(py, "MethodError", format!("engine: {e}")))
}

/// A rayon pool of `threads` threads for renders called from this (Python) thread, built
/// once per calling thread and count. One pool per calling thread, not one per count for the
/// whole process: two Python threads rendering with `threads=1` each shared one pool of one
/// thread, so their renders ran one after the other (measured 1.00× on an idle 2-core
/// machine; `python/bench/gil.py`). The pools go with their thread.
pub(crate) fn pool(threads: usize) -> Result<Arc<rayon::ThreadPool>, String> {
    thread_local! {
        static POOLS: std::cell::RefCell<HashMap<usize, Arc<rayon::ThreadPool>>> =
            Default::default();
    }
    POOLS.with(|pools| {
        if let Some(p) = pools.borrow().get(&threads) {
            return Ok(p.clone());
        }
        let p = Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| format!("cannot start {threads} threads: {e}"))?,
        );
        pools.borrow_mut().insert(threads, p.clone());
        Ok(p)
    })
}

/// The payload of the panic with which a progress callback cancels a render.
pub(crate) struct Cancelled;

/// Runs `job` with the GIL released, on `threads` worker threads (`None` or 0: all cores),
/// on a helper thread while this one waits; a pending signal (Ctrl-C) raises its exception
/// here and cancels the job through its progress callback within one chunk of rows.
pub(crate) fn run_released<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    job: impl FnOnce(Progress<'_>) -> T + Send,
) -> PyResult<T> {
    // More threads than cores are not started (`useful_threads`): the image is the same.
    let threads = threads.map(|n| {
        if n == 0 {
            0
        } else {
            linesample::render::useful_threads(n)
        }
    });
    let pool = match threads.filter(|&n| n > 0) {
        Some(n) => Some(pool(n).map_err(|e| error(py, "ArgumentError", format!("threads: {e}")))?),
        None => None,
    };
    let cancel = AtomicBool::new(false);
    let check = |_rows: u64| {
        if cancel.load(Ordering::Relaxed) {
            std::panic::resume_unwind(Box::new(Cancelled));
        }
    };
    let mut interrupt: Option<PyErr> = None;
    let outcome = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = std::sync::mpsc::channel();
            let (job, check, pool) = (job, &check, &pool);
            s.spawn(move || {
                let run = || job(Some(check));
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match pool {
                    Some(p) => p.install(run),
                    None => run(),
                }));
                let _ = tx.send(r);
            });
            loop {
                match rx.recv_timeout(Duration::from_millis(50)) {
                    Ok(r) => return r,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if interrupt.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                interrupt = Some(e);
                                cancel.store(true, Ordering::Relaxed);
                            }
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                        unreachable!("the helper thread always sends its outcome")
                    }
                }
            }
        })
    });
    match (outcome, interrupt) {
        (_, Some(e)) => Err(e),
        (Ok(v), None) => Ok(v),
        (Err(p), None) => std::panic::resume_unwind(p),
    }
}

/// An image as a float32 numpy array (H, W, 3), handed over without a copy.
pub(crate) fn to_numpy(py: Python<'_>, image: Image) -> Bound<'_, PyArray3<f32>> {
    let (w, h) = (image.width as usize, image.height as usize);
    let flat: Vec<f32> = bytemuck::cast_vec(image.pixels);
    let a = Array::from_shape_vec((h, w, 3), flat).expect("three channels per pixel");
    PyArray3::from_owned_array(py, a)
}

/// An image from a float32 C-order array (H, W, 3) (checked by the Python half).
pub(crate) fn from_numpy(py: Python<'_>, a: &PyReadonlyArray3<'_, f32>) -> PyResult<Image> {
    let shape = a.shape();
    let (h, w) = (shape[0], shape[1]);
    let data = a
        .as_slice()
        .map_err(|e| error(py, "ImageError", e.to_string()))?;
    let pixels = data.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let dim = |n: usize| u32::try_from(n).map_err(|_| error(py, "ImageError", "image too large"));
    Ok(Image {
        width: dim(w)?,
        height: dim(h)?,
        pixels,
    })
}
