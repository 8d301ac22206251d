//! What the GPU tests share.

use refshade::gpu::{self, Gpu};

/// The default adapter; without one, None after saying why, unless REFSHADE_REQUIRE_GPU=1
/// makes that a failure.
pub fn adapter() -> Option<Gpu> {
    match Gpu::new(None) {
        Ok(g) => Some(g),
        Err(e) if gpu::gpu_required_by_env() => panic!("REFSHADE_REQUIRE_GPU=1, but {e}"),
        Err(e) => {
            eprintln!("skipping: {e}");
            None
        }
    }
}
