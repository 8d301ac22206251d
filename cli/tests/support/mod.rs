//! What the GPU tests share.

use refshade::gpu::{self, Gpu};

/// The default adapter; without one, None after saying why, unless REFSHADE_REQUIRE_GPU=1
/// makes that a failure. Where [`required_backend`] names a backend, an adapter of another
/// is a failure too.
pub fn adapter() -> Option<Gpu> {
    match Gpu::new(None) {
        Ok(g) => {
            if let Some(backend) = required_backend() {
                assert_eq!(
                    g.adapter().backend,
                    backend,
                    "REFSHADE_REQUIRE_BACKEND={backend}, but the adapter is {:?}",
                    g.adapter()
                );
            }
            Some(g)
        }
        Err(e) if gpu::gpu_required_by_env() => panic!("REFSHADE_REQUIRE_GPU=1, but {e}"),
        Err(e) => {
            eprintln!("skipping: {e}");
            None
        }
    }
}

/// The backend the tests must run on, as wgpu names it (`Vulkan`, `Gl`), where
/// `REFSHADE_REQUIRE_BACKEND` says: CI runs the tests once on lavapipe and once, with the
/// Vulkan driver hidden, on Mesa's GL, and each run must not fall back to the other.
// Each test file uses what it needs.
#[allow(dead_code)]
pub fn required_backend() -> Option<String> {
    std::env::var("REFSHADE_REQUIRE_BACKEND")
        .ok()
        .filter(|b| !b.is_empty())
}
