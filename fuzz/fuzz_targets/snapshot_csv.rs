//! The snapshot CSV parser (`parse_snapshot`) and the bands of what it accepts: no panic;
//! errors are one bounded line; accepted rows are valid states with distinct ids, and their
//! conflict bands (`snapshot_bands`, what `deconflict bands` prints) are finite.
#![no_main]

mod common;

use deconflict::Params;
use deconflict_sim::{parse_snapshot, snapshot_bands};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let rows = match parse_snapshot(text) {
        Ok(rows) => rows,
        Err(e) => return common::check_error(&e),
    };
    let mut ids = std::collections::HashSet::new();
    for r in &rows {
        assert!(r.state.validate().is_ok(), "{r:?}");
        assert!(r.u_desired.is_none_or(f64::is_finite), "{r:?}");
        assert!(ids.insert(r.id), "duplicate id {}", r.id);
    }
    if rows.len() > 64 {
        return;
    }
    for range in [None, Some(5.0)] {
        match snapshot_bands(&rows, Params::default(), range) {
            Ok(bands) => {
                assert_eq!(bands.len(), rows.len());
                for b in &bands {
                    assert!(
                        b.gamma_plus.is_finite() && b.gamma_minus.is_finite(),
                        "{b:?}"
                    );
                    assert!(b.u.is_finite() && b.u.abs() <= 1.0, "{b:?}");
                    for &(lo, hi) in &b.bands {
                        assert!(lo.is_finite() && hi.is_finite() && lo <= hi, "{b:?}");
                    }
                }
            }
            Err(e) => {
                assert!(range.is_some(), "valid rows refused: {e}");
                common::check_error(&e.to_string());
            }
        }
    }
});
