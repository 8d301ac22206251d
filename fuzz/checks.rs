//! What each fuzz target checks, one function per target. The fuzz targets
//! (`fuzz/fuzz_targets/`) and the regression test (`tests/fuzz_regressions.rs`, which runs
//! every input kept in `fuzz/regressions/<target>/`) both include this file, so a crash
//! found once fails `cargo test` from then on.

use arbitrary::Unstructured;
use refshade::catalogue::{Domain, Entry, Shape, CATALOGUE};
use refshade::env::EnvFormat;
use refshade::inputs::{owed, Batch, Owed, SplitMix64};
use refshade::lut::file::{decode_table, LutFile};
use refshade::measure::error_of;
use refshade::wgsl::{self, Module};
use refshade::wrapper::{self, Signature};

/// The pixel budget of the environment target: small, so that a claimed size is refused
/// rather than decoded.
const ENV_BUDGET: u64 = 1 << 16;

/// Environment bytes (`.hdr` or `.exr` by the first byte) through the loader's decoder: an
/// error or an image within the budget whose radiance is finite and non-negative.
pub fn env_decode(data: &[u8]) {
    let Some((&first, bytes)) = data.split_first() else {
        return;
    };
    let format = if first & 1 == 0 {
        EnvFormat::Hdr
    } else {
        EnvFormat::Exr
    };
    if let Ok(image) = refshade::env::decode(bytes, format, ENV_BUDGET) {
        let pixels = image.width * image.height;
        assert!(
            pixels > 0 && pixels as u64 <= ENV_BUDGET,
            "{}x{}",
            image.width,
            image.height
        );
        assert_eq!(image.pixels.len(), pixels);
        assert!(image
            .pixels
            .iter()
            .flatten()
            .all(|c| c.is_finite() && *c >= 0.0));
    }
}

/// LUT bytes through the audit's readers (the format, and a raw file's dimensions, from the
/// first bytes): an error or a table the audit can take.
pub fn lut_decode(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let format = match u.int_in_range(0..=4u8).unwrap_or(0) {
        0 => LutFile::Png,
        1 => LutFile::Exr,
        2 => LutFile::Hdr,
        3 => LutFile::Ktx2,
        _ => LutFile::Raw {
            width: u.int_in_range(0..=40).unwrap_or(8),
            height: u.int_in_range(0..=40).unwrap_or(8),
            channels: u.int_in_range(0..=5).unwrap_or(2),
        },
    };
    let bytes = u.take_rest();
    if let Ok(table) = decode_table(bytes, format) {
        assert!((8..=4096).contains(&table.width) && (8..=4096).contains(&table.height));
        assert!((2..=4).contains(&table.channels));
        assert_eq!(
            table.values.len(),
            table.width * table.height * table.channels
        );
        assert!(table.values.iter().all(|v| v.is_finite()));
    }
}

/// One value for an argument of `range`, edges `edges` and hostile values `hostile`: raw
/// bits, a point of the range, an edge or a hostile value.
fn value(u: &mut Unstructured<'_>, range: (f64, f64), edges: &[f64], hostile: &[f64]) -> f64 {
    match u.int_in_range(0..=3u8).unwrap_or(1) {
        0 => f64::from_bits(u.arbitrary().unwrap_or(0)),
        1 => {
            let t = u.int_in_range(0..=u32::MAX).unwrap_or(0) as f64 / u32::MAX as f64;
            range.0 + (range.1 - range.0) * t
        }
        2 if !edges.is_empty() => edges[u.choose_index(edges.len()).unwrap_or(0)],
        _ if !hostile.is_empty() => hostile[u.choose_index(hostile.len()).unwrap_or(0)],
        _ => range.0,
    }
}

/// One call's reals and integers for `entry`, and whether every one lies in its domain.
fn call(u: &mut Unstructured<'_>, entry: &Entry) -> (Vec<f64>, Vec<u32>, bool) {
    let (mut reals, mut uints, mut inside) = (Vec::new(), Vec::new(), true);
    for arg in entry.args {
        if arg.shape == Shape::Uint {
            // Sample counts stay under 2¹⁶ (a call's cost is linear in its count; the cap of
            // 2²⁴ is tested apart), other integers take any value one time in eight.
            let (lo, hi) = arg.domain.accepted();
            let v = if arg.domain == Domain::SampleCount {
                u.int_in_range(0..=1u32 << 16).unwrap_or(lo)
            } else if u.ratio(1u8, 8u8).unwrap_or(false) {
                u.arbitrary().unwrap_or(0)
            } else {
                u.int_in_range(lo..=hi.min(lo.saturating_add(4096)))
                    .unwrap_or(lo)
            };
            // Inside the measured domain, where the stated bound holds.
            let (a, b) = arg.range();
            inside &= v as f64 >= a && v as f64 <= b;
            uints.push(v);
        } else {
            let range = arg.range();
            let (edges, hostile) = (arg.edges(), arg.domain.hostile());
            for _ in 0..arg.shape.len() {
                let v = value(u, range, &edges, hostile);
                inside &= v >= range.0 && v <= range.1;
                reals.push(v);
            }
        }
    }
    (reals, uints, inside)
}

/// A catalogue function drawn from `data` and one call's arguments for it ([`call`]).
fn drawn_call(data: &[u8]) -> Option<(&'static Entry, Vec<f64>, Vec<u32>, bool)> {
    let mut u = Unstructured::new(data);
    let entry = &CATALOGUE[u.choose_index(CATALOGUE.len()).ok()?];
    let (reals, uints, inside) = call(&mut u, entry);
    Some((entry, reals, uints, inside))
}

/// A catalogue call of arbitrary arguments (raw bits, domain points, edges and hostile
/// values) in both precisions: no panic, a finite result for finite inputs and no NaN for
/// NaN-free ones (docs/SPEC.md's promise).
pub fn catalogue_eval(data: &[u8]) {
    let Some((entry, reals, uints, _)) = drawn_call(data) else {
        return;
    };
    let n = entry.output.len();
    let wide = entry
        .eval_slices::<f64>(&reals, &uints)
        .expect("the slots match");
    let narrow_in: Vec<f32> = reals.iter().map(|&x| x as f32).collect();
    let narrow = entry
        .eval_slices::<f32>(&narrow_in, &uints)
        .expect("the slots match");
    let promise = |inputs: &[f64], out: &[f64], precision: &str| {
        let finite_in = inputs.iter().all(|v| v.is_finite());
        let nan_free_in = !inputs.iter().any(|v| v.is_nan());
        assert!(
            !finite_in || out.iter().all(|v| v.is_finite()),
            "{} ({precision}): finite {inputs:?} {uints:?} gave {out:?}",
            entry.name
        );
        assert!(
            !nan_free_in || !out.iter().any(|v| v.is_nan()),
            "{} ({precision}): NaN-free {inputs:?} {uints:?} gave {out:?}",
            entry.name
        );
    };
    promise(&reals, &wide[..n], "f64");
    let rounded: Vec<f64> = narrow_in.iter().map(|&x| x as f64).collect();
    let narrow: Vec<f64> = narrow[..n].iter().map(|&x| x as f64).collect();
    promise(&rounded, &narrow, "f32");
}

/// A catalogue call inside every argument's measured domain: the `f32` evaluation within
/// the function's stated bound of the `f64` one at the same (rounded) inputs.
pub fn catalogue_accuracy(data: &[u8]) {
    let Some((entry, reals, uints, inside)) = drawn_call(data) else {
        return;
    };
    let rounded: Vec<f64> = reals.iter().map(|&x| x as f32 as f64).collect();
    // Rows ill-conditioned in f32 whatever the code (a direction whose squared length leaves
    // f32's normal range) are owed a finite result, not accuracy: catalogue_eval checks that.
    if !inside || owed(entry.args, &rounded) != Owed::Tolerance {
        return;
    }
    let narrow_in: Vec<f32> = rounded.iter().map(|&x| x as f32).collect();
    let narrow = entry
        .eval_slices::<f32>(&narrow_in, &uints)
        .expect("the slots match");
    let reference = entry
        .eval_slices::<f64>(&rounded, &uints)
        .expect("the slots match");
    let tolerance = entry.tolerance;
    if ill_conditioned(entry, &rounded, &uints, &reference) {
        return;
    }
    for (got, want) in narrow.iter().zip(&reference).take(entry.output.len()) {
        let (ulp, abs, _) = error_of(*got as f64, *want);
        // Subnormal results and intermediates have fewer bits than the bound assumes: an
        // error within the smallest normal f32 is admitted, as on the GPU.
        assert!(
            tolerance.admits(ulp, abs) || abs <= f64::from(f32::MIN_POSITIVE),
            "{}: f32 {got} against f64 {want} ({ulp:.1} ULP, {abs:.1e}; bound {tolerance:?}) at {rounded:?} {uints:?}",
            entry.name
        );
    }
}

/// Whether the `f64` function itself moves by more than its bound when its inputs move by
/// four `f32` roundings (each real scaled by 1 ± 2⁻²², in sixteen sign patterns), about what
/// the roundings of a few operations inside any `f32` code amount to: there no `f32` code
/// can meet the bound (its forward error is the condition times those roundings), so the
/// row is owed a finite result, which catalogue_eval checks, not accuracy. A nearly singular
/// texture-coordinate frame in perturb_normal, or nearly parallel position derivatives,
/// make such rows.
fn ill_conditioned(entry: &Entry, reals: &[f64], uints: &[u32], reference: &[f64]) -> bool {
    let n = entry.output.len();
    (0u64..16).any(|pattern| {
        // A seeded random sign per input and pattern.
        let mut signs = SplitMix64::new(pattern);
        let moved: Vec<f64> = reals
            .iter()
            .map(|x| {
                let sign = if signs.next_u64() >> 63 == 0 {
                    1.0
                } else {
                    -1.0
                };
                x * (1.0 + sign * 2.0 * f64::from(f32::EPSILON))
            })
            .collect();
        let shifted = entry
            .eval_slices::<f64>(&moved, uints)
            .expect("the slots match");
        shifted[..n].iter().zip(&reference[..n]).any(|(a, b)| {
            let (ulp, abs, _) = error_of(*a, *b);
            !entry.tolerance.admits(ulp, abs)
        })
    })
}

/// Whether naga parses and validates `source`; the error otherwise.
fn validate(source: &str) -> Result<(), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map(|_| ())
    .map_err(|e| e.emit_to_string(source))
}

/// The WGSL the library generates: any modules composed in any order (duplicates
/// included), and every wrapper of a catalogue function, the literal one with arbitrary
/// rows: naga accepts each.
pub fn wgsl_compose(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let count = u.int_in_range(1..=4usize).unwrap_or(1);
    let modules: Vec<Module> = (0..count)
        .map(|_| *u.choose(&Module::ALL[..]).unwrap_or(&Module::Brdf))
        .collect();
    let composed = wgsl::compose(&modules);
    if let Err(e) = validate(&composed) {
        panic!("compose({modules:?}) does not validate:\n{e}");
    }
    let Ok(k) = u.choose_index(CATALOGUE.len()) else {
        return;
    };
    let entry = &CATALOGUE[k];
    let sig = Signature::of(entry);
    let library = wgsl::compose(&[entry.module]);
    for (what, source) in [
        ("compute", wrapper::compute_wrapper(&library, &sig)),
        ("fragment", wrapper::fragment_wrapper(&library, &sig)),
    ] {
        if let Err(e) = validate(&source) {
            panic!("{} {what} wrapper does not validate:\n{e}", entry.name);
        }
    }
    let mut batch = Batch::new(entry.args);
    for _ in 0..u.int_in_range(0..=4usize).unwrap_or(1) {
        let (reals, uints, _) = call(&mut u, entry);
        batch.reals.extend(reals);
        batch.uints.extend(uints);
    }
    let (source, _) = wrapper::literal_wrapper(&library, &sig, &batch);
    if let Err(e) = validate(&source) {
        panic!("{} literal wrapper does not validate:\n{e}", entry.name);
    }
}
