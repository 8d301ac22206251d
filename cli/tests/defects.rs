//! The known driver defects: each reproducer still shows its defect on the driver it names.
//! When one stops showing it (a new Mesa, say), this test fails: drop the defect from
//! `refshade::catalogue::KNOWN_DEFECTS` and let the check measure those rows again.

use refshade::catalogue::{find, KNOWN_DEFECTS, LLVMPIPE_LOOP_LIMIT};
use refshade::gpu::{self, Plan};

mod support;
use support::adapter;

#[test]
fn every_known_defect_still_shows_on_its_driver() {
    let Some(gpu) = adapter() else { return };
    let name = gpu.adapter().name.clone();
    for defect in KNOWN_DEFECTS {
        let [got, owed] = gpu.run_reproducer(defect.reproducer).unwrap();
        if name.contains(defect.adapter) {
            assert_ne!(
                got, owed,
                "{} no longer shows on {name}: remove it from KNOWN_DEFECTS",
                defect.name
            );
        } else {
            assert_eq!(got, owed, "{} shows on {name} too", defect.name);
        }
    }
}

#[test]
fn the_loop_limit_is_65535_iterations_per_invocation() {
    let Some(gpu) = adapter() else { return };
    if !gpu.adapter().name.contains("llvmpipe") {
        return;
    }
    let [got, _] = gpu.run_reproducer(KNOWN_DEFECTS[0].reproducer).unwrap();
    // The first loop runs its 40,000 iterations, the second what is left of the limit (the
    // last iteration or two depend on where the counter is tested).
    let got = got as u64;
    assert!(
        (LLVMPIPE_LOOP_LIMIT - 4..=LLVMPIPE_LOOP_LIMIT).contains(&got),
        "{got} iterations"
    );
}

#[test]
fn the_check_leaves_out_the_rows_a_defect_affects_by_name() {
    let Some(gpu) = adapter() else { return };
    let dfg = find("dfg").unwrap();
    let report = gpu
        .check_entry(
            dfg,
            &Plan {
                count: 2_000,
                ..Plan::default()
            },
        )
        .unwrap();
    if gpu.adapter().name.contains("llvmpipe") {
        // The edge cases hold 100,000 samples, past the limit.
        assert_eq!(report.defects.len(), 1, "{:?}", report.defects);
        assert_eq!(report.defects[0].name, "llvmpipe-loop-limit");
        assert!(report.defects[0].rows > 0);
    } else {
        assert!(report.defects.is_empty());
    }
    assert!(report.pass, "{report:?}");
    let _ = gpu::gpu_required_by_env();
}
