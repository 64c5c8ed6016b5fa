//! Conflict bands: the headings that would put a vehicle in conflict, after union — what the
//! paper's Fig. 9 shades, and what `deconflict bands` prints for a snapshot.
//!
//! ```text
//! united cones (Sec. IV, "all overlapping cones must be united"), as offsets from ψ_i:
//!     (start, end),  start ∈ [0, 2π), end > start
//! absolute headings, counter-clockwise from +x:
//!     lo = wrap_to_tau(ψ_i + start) ∈ [0, 2π),   hi = lo + (end − start)   (hi may pass 2π)
//! ```
//! Each vehicle is evaluated with one [`deconflict::Controller::decide`] call on the
//! snapshot — the same call the simulator makes — so γ±, u and the bands agree with a run.
//! A snapshot vehicle without a `u_desired` column follows the line along its own heading
//! (eq. (43)); at its own start that gives u_d = 0, since heading error and cross-track
//! distance are both 0.

use std::borrow::Borrow;

use deconflict::angle::wrap_to_tau;
use deconflict::{Controller, Decision, Params, Sensed, Sensing, UnitedArc, VehicleState};
use rayon::prelude::*;

use crate::desired::DesiredController;
use crate::error::SimError;
use crate::snapshot::SnapshotRow;
use crate::world::World;

/// One vehicle's conflicting headings and the control the law computes for it.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleBands {
    /// Vehicle id.
    pub id: u32,
    /// The own heading is inside a united cone.
    pub in_conflict: bool,
    /// γ⁺, rad (see [`deconflict::reference::gammas_of_arcs`]).
    pub gamma_plus: f64,
    /// γ⁻, rad.
    pub gamma_minus: f64,
    /// The turn rate the law commands, rad/s.
    pub u: f64,
    /// The united conflicting arcs `(lo, hi)` in absolute headings (rad): `lo` in [0, 2π),
    /// `hi = lo + width` (may exceed 2π), sorted by `lo`. Empty when no heading conflicts.
    pub bands: Vec<(f64, f64)>,
}

/// Bands of `own` against `sensed`, with desired turn rate `u_desired`, through `controller`.
///
/// Errors are the controller's (a non-finite value, a negative speed, d_sep ≤ 0).
///
/// # Runtime
/// O(k log k) in the number k of sensed vehicles (one control call).
pub fn bands_of(
    controller: &mut Controller,
    id: u32,
    own: &VehicleState,
    u_desired: f64,
    sensed: impl IntoIterator<Item = Sensed>,
) -> Result<VehicleBands, deconflict::Error> {
    let sensed: Vec<Sensed> = sensed.into_iter().collect();
    let decision = controller.decide(own, u_desired, &sensed)?;
    let bands = absolute(own.heading, controller.united());
    Ok(VehicleBands {
        id,
        in_conflict: decision.in_conflict(),
        gamma_plus: decision.gammas.gamma_plus,
        gamma_minus: decision.gammas.gamma_minus,
        u: decision.u,
        bands,
    })
}

/// Every snapshot vehicle's bands, in file order. All vehicles keep `params.d_sep` from each
/// other; with `sensing_range = Some(R)` a vehicle senses only those closer than R (strictly,
/// as in the simulator). Vehicles with a `u_desired` value use it; the others u_d = 0.
///
/// # Runtime
/// O(n² + n k log k) for n vehicles sensing k each (a direct scan; snapshots are small).
pub fn snapshot_bands(
    rows: &[SnapshotRow],
    params: Params,
    sensing_range: Option<f64>,
) -> Result<Vec<VehicleBands>, SimError> {
    check_range(sensing_range, params.d_sep, rows.len())?;
    let mut controller = Controller::new(params).map_err(|e| SimError::law("params", e))?;
    rows.iter()
        .enumerate()
        .map(|(i, row)| {
            let own = row.state;
            let sensed = rows
                .iter()
                .enumerate()
                .filter(|&(j, other)| j != i && senses(&own, &other.state, sensing_range))
                .map(|(_, other)| Sensed::new(&other.state, params.d_sep));
            // Path following at its own start: u_d = 0 (+0.0, not −0.0).
            let u_desired = row.u_desired.unwrap_or(0.0);
            bands_of(&mut controller, row.id, &own, u_desired, sensed)
                .map_err(|e| SimError::law(format!("vehicle {}", row.id), e))
        })
        .collect()
}

/// One traffic picture decided at once: the decision of every vehicle of `states`, sensing
/// every other (or, with `sensing_range = Some(R)`, those closer than R, strictly, as in the
/// simulator), all pairs `params.d_sep` apart, vehicle i flying `u_desired[i]`.
///
/// Each decision is the one [`snapshot_bands`] computes for the same snapshot, bit for bit
/// (the same [`Controller::decide`] call on the same sensed list), without the bands. Vehicles
/// are decided in parallel; each result depends on its own inputs only, so the output is the
/// same whatever the thread count.
///
/// Errors: `u_desired` of another length than `states`, a sensing range that is not finite
/// and > 0 or below d_sep, or the first vehicle (in index order) the law refuses, named by
/// its index (a non-finite value or a negative speed).
///
/// # Runtime
/// O(n² + n k log k): for each vehicle a scan of all others and one control call.
pub fn decide_snapshot(
    states: &[VehicleState],
    u_desired: &[f64],
    params: Params,
    sensing_range: Option<f64>,
) -> Result<Vec<Decision>, SimError> {
    if u_desired.len() != states.len() {
        return Err(SimError::invalid(
            "u_desired",
            format!(
                "has {} values for {} vehicles",
                u_desired.len(),
                states.len()
            ),
        ));
    }
    check_range(sensing_range, params.d_sep, states.len())?;
    let controller = Controller::new(params).map_err(|e| SimError::law("params", e))?;
    for (i, s) in states.iter().enumerate() {
        s.validate()
            .map_err(|e| SimError::law(format!("vehicle {i}"), e))?;
    }
    let all: Vec<Sensed> = states
        .iter()
        .map(|s| Sensed::new(s, params.d_sep))
        .collect();
    const CHUNK: usize = 256;
    let chunks: Vec<Result<Vec<Decision>, SimError>> = (0..states.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut controller = controller.clone();
            let mut near: Vec<Sensed> = Vec::new();
            let range = c * CHUNK..((c + 1) * CHUNK).min(states.len());
            range
                .map(|i| {
                    let own = &states[i];
                    let decision = match sensing_range {
                        None => controller.decide(
                            own,
                            u_desired[i],
                            Sensing::shared(&all, i).with_own(&all[i]),
                        ),
                        Some(r) => {
                            near.clear();
                            near.extend(
                                all.iter()
                                    .enumerate()
                                    .filter(|&(j, o)| {
                                        j != i
                                            && (o.position() - own.position).length_squared()
                                                < r * r
                                    })
                                    .map(|(_, o)| *o),
                            );
                            controller.decide(own, u_desired[i], near.as_slice())
                        }
                    };
                    decision.map_err(|e| SimError::law(format!("vehicle {i}"), e))
                })
                .collect()
        })
        .collect();
    let mut decisions = Vec::with_capacity(states.len());
    for chunk in chunks {
        decisions.extend(chunk?);
    }
    Ok(decisions)
}

/// United cones (offsets from `heading`, as [`Controller::united`] gives them) as absolute
/// conflicting headings `(lo, hi)`, as in [`VehicleBands::bands`]: `lo` in [0, 2π),
/// `hi = lo + width`, sorted by `lo`.
pub fn absolute_bands(heading: f64, united: &[UnitedArc]) -> Vec<(f64, f64)> {
    absolute(heading, united)
}

/// Bands of vehicle `index` of `world` at the world's current time: it senses what it senses
/// in the run (everyone, or those within the sensing range), keeps each pair's separation
/// (sum of radii) and uses its desired controller's u_d now.
///
/// # Runtime
/// O(n + k log k): a scan of all vehicles plus one control call.
pub fn world_bands(world: &World, index: usize) -> Result<VehicleBands, SimError> {
    let vehicles = world.vehicles();
    let states = world.states();
    let vehicle = vehicles.get(index).ok_or_else(|| {
        SimError::invalid(
            "index",
            format!("{index} is not a vehicle index (n = {})", vehicles.len()),
        )
    })?;
    let settings = world.settings();
    let own = states[index];
    let u_desired = vehicle.desired.desired(&own, world.time());
    let range = settings.sensing_range;
    let sensed = states
        .iter()
        .zip(vehicles)
        .enumerate()
        .filter(|&(j, (s, _))| j != index && senses(&own, s, range))
        .map(|(_, (s, v))| Sensed::new(s, vehicle.radius + v.radius));
    let mut controller =
        Controller::new(settings.params).map_err(|e| SimError::law("params", e))?;
    bands_of(&mut controller, vehicle.id, &own, u_desired, sensed)
        .map_err(|e| SimError::law(format!("vehicle {}", vehicle.id), e))
}

/// United arcs (offsets from `heading`) as absolute `(lo, hi)`, sorted by `lo`. Generic over
/// the item so that it takes the controller's united cones by value or by reference.
fn absolute<A: Borrow<UnitedArc>>(
    heading: f64,
    united: impl IntoIterator<Item = A>,
) -> Vec<(f64, f64)> {
    let mut bands: Vec<(f64, f64)> = united
        .into_iter()
        .map(|a| {
            let a = a.borrow();
            let lo = wrap_to_tau(heading + a.start);
            (lo, lo + (a.end - a.start))
        })
        .collect();
    bands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    bands
}

fn senses(own: &VehicleState, other: &VehicleState, range: Option<f64>) -> bool {
    range.is_none_or(|r| (other.position - own.position).length_squared() < r * r)
}

/// A sensing range as `deconflict run` accepts it: finite, > 0, and (for two vehicles or
/// more) at least the pair separation d_sep, so that no colliding pair goes unsensed.
fn check_range(range: Option<f64>, d_sep: f64, vehicles: usize) -> Result<(), SimError> {
    match range {
        Some(r) if !(r.is_finite() && r > 0.0) => Err(SimError::invalid(
            "sensing_range",
            format!("{r} must be finite and > 0"),
        )),
        Some(r) if vehicles >= 2 && r < d_sep => Err(SimError::invalid(
            "sensing_range",
            format!(
                "{r} is below the pair separation d_sep = {d_sep}: a colliding pair would go \
                 unsensed; use a range of at least {d_sep}"
            ),
        )),
        _ => Ok(()),
    }
}

/// The guarantee monitor's verdict for every vehicle of a snapshot ([`deconflict::premises`]):
/// each sensing every other (or those closer than `sensing_range`, as in
/// [`snapshot_bands`]), all pairs `params.d_sep` apart, with control step `dt` (`None`:
/// continuous time). In row order, one per row of `rows`; `deconflict bands --monitor`
/// prints them beside the bands.
///
/// Errors: a bad sensing range, or the first vehicle the monitor refuses (a non-finite
/// value, a negative speed), named by its id; a non-positive `dt`.
///
/// # Runtime
/// O(n²): a scan of all others per vehicle.
pub fn snapshot_premises(
    rows: &[SnapshotRow],
    params: Params,
    sensing_range: Option<f64>,
    dt: Option<f64>,
) -> Result<Vec<deconflict::Premises>, SimError> {
    check_range(sensing_range, params.d_sep, rows.len())?;
    let mut sensed = Vec::with_capacity(rows.len());
    rows.iter()
        .enumerate()
        .map(|(i, row)| {
            let own = row.state;
            sensed.clear();
            sensed.extend(
                rows.iter()
                    .enumerate()
                    .filter(|&(j, other)| j != i && senses(&own, &other.state, sensing_range))
                    .map(|(_, other)| Sensed::new(&other.state, params.d_sep)),
            );
            deconflict::premises(&own, Sensing::list(&sensed), &params, dt)
                .map_err(|e| SimError::law(format!("vehicle {}", row.id), e))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{PI, TAU};

    /// Regression (issue 11): `bands` accepted a sensing range below d_sep, which `run`
    /// rejects; both now refuse it the same way.
    #[test]
    fn a_range_below_the_separation_is_refused() {
        let rows = [row(0, 0.0, 0.0, 0.0), row(1, 5.0, 0.0, PI)];
        let err = snapshot_bands(&rows, Params::default(), Some(1.5)).unwrap_err();
        assert!(
            err.to_string().contains("below the pair separation"),
            "{err}"
        );
        assert!(snapshot_bands(&rows, Params::default(), Some(2.0)).is_ok());
    }

    /// `decide_snapshot` makes the call `snapshot_bands` makes: the same bits, with and
    /// without a sensing range, on random crowded snapshots (and with several chunks).
    #[test]
    fn decide_snapshot_matches_snapshot_bands_bit_for_bit() {
        let mut rng = crate::rng::SplitMix64::new(7);
        for (n, range) in [(5, None), (40, None), (600, Some(6.0)), (300, None)] {
            let rows: Vec<SnapshotRow> = (0..n)
                .map(|i| SnapshotRow {
                    id: i as u32,
                    state: VehicleState::at(rng.range(-30.0, 30.0), rng.range(-30.0, 30.0))
                        .with_heading(rng.range(-PI, PI))
                        .with_speed(rng.range(0.5, 1.5)),
                    u_desired: Some(rng.range(-1.0, 1.0)),
                })
                .collect();
            let states: Vec<VehicleState> = rows.iter().map(|r| r.state).collect();
            let u_d: Vec<f64> = rows.iter().map(|r| r.u_desired.unwrap()).collect();
            let fast = decide_snapshot(&states, &u_d, Params::default(), range).unwrap();
            let slow = snapshot_bands(&rows, Params::default(), range).unwrap();
            for (f, s) in fast.iter().zip(&slow) {
                assert_eq!(f.u.to_bits(), s.u.to_bits(), "n {n} vehicle {}", s.id);
                assert_eq!(f.gammas.gamma_plus.to_bits(), s.gamma_plus.to_bits());
                assert_eq!(f.gammas.gamma_minus.to_bits(), s.gamma_minus.to_bits());
                assert_eq!(f.in_conflict(), s.in_conflict);
            }
        }
    }

    #[test]
    fn decide_snapshot_names_the_bad_input() {
        let good = VehicleState::at(0.0, 0.0);
        let bad = VehicleState::at(f64::NAN, 0.0);
        let err = decide_snapshot(&[good, bad], &[0.0, 0.0], Params::default(), None)
            .unwrap_err()
            .to_string();
        assert!(err.contains("vehicle 1"), "{err}");
        let err = decide_snapshot(&[good], &[0.0, 0.0], Params::default(), None)
            .unwrap_err()
            .to_string();
        assert!(err.contains("u_desired"), "{err}");
    }

    fn row(id: u32, x: f64, y: f64, heading: f64) -> SnapshotRow {
        SnapshotRow {
            id,
            state: VehicleState::at(x, y).with_heading(heading),
            u_desired: None,
        }
    }

    #[test]
    fn head_on_band_matches_closed_form() {
        let rows = [row(0, 0.0, 0.0, 0.0), row(1, 10.0, 0.0, PI)];
        let b = snapshot_bands(&rows, Params::default(), None).unwrap();
        let alpha = (0.2f64).asin();
        assert!(b[0].in_conflict);
        assert_eq!(b[0].bands.len(), 1);
        let (lo, hi) = b[0].bands[0];
        assert!((lo - (TAU - 2.0 * alpha)).abs() < 1e-12, "{lo}");
        assert!((hi - (TAU + 2.0 * alpha)).abs() < 1e-12, "{hi}");
    }

    #[test]
    fn flying_apart_has_no_bands() {
        let rows = [row(0, 0.0, 0.0, PI), row(1, 10.0, 0.0, 0.0)];
        let b = snapshot_bands(&rows, Params::default(), None).unwrap();
        assert!(b.iter().all(|v| v.bands.is_empty() && !v.in_conflict));
    }

    #[test]
    fn out_of_range_vehicles_are_not_sensed() {
        let rows = [row(0, 0.0, 0.0, 0.0), row(1, 10.0, 0.0, PI)];
        let b = snapshot_bands(&rows, Params::default(), Some(5.0)).unwrap();
        assert!(b.iter().all(|v| v.bands.is_empty()));
        assert!(snapshot_bands(&rows, Params::default(), Some(f64::NAN)).is_err());
    }
}
