//! What a vehicle senses: the vehicles around it, each with the separation to keep from it.
//!
//! ```text
//! sensed j:  r_j (eq. (3)), ψ_j, v_j, v_j = v_j e(ψ_j) (eq. (4)), d_sep for the pair i–j
//! ```
//! A [`Sensed`] vehicle is built from its state once; its velocity and unit heading vector
//! are derived inside and cannot disagree with its heading and speed. A [`Sensing`] view
//! hands a controller either a vehicle's own list or one list shared by every vehicle with
//! the own entry skipped (all-to-all sensing from one broadcast).

use crate::geometry::Vec2;
use crate::state::VehicleState;

/// A sensed vehicle with the separation to keep from it (e.g. the sum of two radii).
///
/// Fields are read through methods: the velocity v e(ψ) and e(ψ) are computed once, from the
/// state, so that a simulator pays one `sin_cos` per vehicle per step, not one per pair, and
/// no caller can hand the law a velocity that contradicts the heading.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(from = "SensedRecord", into = "SensedRecord"))]
pub struct Sensed {
    pub(crate) position: Vec2,
    pub(crate) heading: f64,
    pub(crate) speed: f64,
    /// e(ψ_j), from `heading`. The velocity is `direction * speed`, computed where it is
    /// used: two multiplications are cheaper than 16 more bytes per sensed vehicle.
    pub(crate) direction: Vec2,
    pub(crate) d_sep: f64,
}

impl Sensed {
    /// Vehicle `state`, to be kept `d_sep` away from (d_sep > 0; checked by
    /// [`Controller::decide`](crate::Controller::decide), which names the vehicle and field
    /// of any bad value).
    #[inline]
    pub fn new(state: &VehicleState, d_sep: f64) -> Self {
        Sensed {
            position: state.position,
            heading: state.heading,
            speed: state.speed,
            direction: Vec2::from_angle(state.heading),
            d_sep,
        }
    }

    /// Vehicle `state` with its heading vector already computed (no trigonometry): the
    /// same bits as [`Sensed::new`]`(state, d_sep)` when `heading` is
    /// [`Heading::new`]`(state.heading)`. The heading ψ_j is taken from `heading`, not from
    /// `state`, so that the entry's heading and e(ψ_j) always agree.
    #[inline]
    pub fn with_heading(state: &VehicleState, heading: Heading, d_sep: f64) -> Self {
        Sensed {
            position: state.position,
            heading: heading.angle,
            speed: state.speed,
            direction: heading.direction,
            d_sep,
        }
    }

    /// The same vehicle with another separation (no trigonometry: a simulator makes one
    /// `Sensed` per vehicle and step, then sets each pair's d_sep).
    #[inline]
    pub fn with_d_sep(self, d_sep: f64) -> Self {
        Sensed { d_sep, ..self }
    }

    /// Its state.
    pub fn state(&self) -> VehicleState {
        VehicleState {
            position: self.position,
            heading: self.heading,
            speed: self.speed,
        }
    }

    /// Position r_j (eq. (3)).
    #[inline]
    pub fn position(&self) -> Vec2 {
        self.position
    }

    /// Heading ψ_j, rad.
    pub fn heading(&self) -> f64 {
        self.heading
    }

    /// Speed v_j ≥ 0.
    #[inline]
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Unit heading vector e(ψ_j).
    #[inline]
    pub fn direction(&self) -> Vec2 {
        self.direction
    }

    /// Velocity v_j e(ψ_j), eq. (4) (the same bits as [`VehicleState::velocity`]).
    #[inline]
    pub fn velocity(&self) -> Vec2 {
        self.direction * self.speed
    }

    /// Separation to keep from it.
    #[inline]
    pub fn d_sep(&self) -> f64 {
        self.d_sep
    }
}

/// A heading ψ with its unit vector e(ψ) = (cos ψ, sin ψ), computed once: what a simulator
/// keeps per vehicle and step to build [`Sensed`] entries without trigonometry
/// ([`Sensed::with_heading`]), in 24 bytes instead of a whole 56-byte entry. Both are
/// derived from ψ inside, so they cannot disagree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heading {
    angle: f64,
    direction: Vec2,
}

impl Heading {
    /// ψ (rad) and e(ψ), the same bits as [`Vec2::from_angle`] (one `sin_cos`).
    #[inline]
    pub fn new(angle: f64) -> Self {
        Heading {
            angle,
            direction: Vec2::from_angle(angle),
        }
    }

    /// ψ, rad.
    #[inline]
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// e(ψ).
    #[inline]
    pub fn direction(&self) -> Vec2 {
        self.direction
    }
}

/// The serialized form of [`Sensed`]: the state and d_sep (derived fields are rebuilt).
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct SensedRecord {
    state: VehicleState,
    d_sep: f64,
}

#[cfg(feature = "serde")]
impl From<SensedRecord> for Sensed {
    fn from(r: SensedRecord) -> Self {
        Sensed::new(&r.state, r.d_sep)
    }
}

#[cfg(feature = "serde")]
impl From<Sensed> for SensedRecord {
    fn from(s: Sensed) -> Self {
        SensedRecord {
            state: s.state(),
            d_sep: s.d_sep,
        }
    }
}

/// What one vehicle senses in one control step: a list of the others, or a list shared by
/// every vehicle that includes the own entry, which is skipped.
///
/// Indices in a [`Decision`](crate::Decision)'s diagnostics are positions in the list.
#[derive(Clone, Copy, Debug)]
pub struct Sensing<'a> {
    vehicles: &'a [Sensed],
    own_index: Option<usize>,
    own: Option<&'a Sensed>,
}

impl<'a> Sensing<'a> {
    /// The vehicle's own list of the others.
    pub fn list(others: &'a [Sensed]) -> Self {
        Sensing {
            vehicles: others,
            own_index: None,
            own: None,
        }
    }

    /// A list of every vehicle, the own one at `own_index`, which is skipped: all-to-all
    /// sensing from one list per step instead of a copy of it per vehicle. The same decision
    /// as [`Sensing::list`] on the list without the own entry. An `own_index` past the end
    /// skips nothing.
    pub fn shared(all: &'a [Sensed], own_index: usize) -> Self {
        Sensing {
            vehicles: all,
            own_index: Some(own_index),
            own: all.get(own_index),
        }
    }

    /// Hands over the own vehicle as sensed, so that the controller takes e(ψ_i) from it
    /// instead of computing a `sin_cos`. Used only when its heading has the same bits as the
    /// own state's: a stale or different entry costs the `sin_cos`, never a wrong decision.
    /// ([`Sensing::shared`] does this with the own entry.)
    pub fn with_own(self, own: &'a Sensed) -> Self {
        Sensing {
            own: Some(own),
            ..self
        }
    }

    /// The list as given (with the own entry, if shared).
    pub fn vehicles(&self) -> &'a [Sensed] {
        self.vehicles
    }

    /// Index of the skipped own entry, if the list is shared.
    pub fn own_index(&self) -> Option<usize> {
        self.own_index
    }

    /// The sensed vehicles without the own entry, with their positions in the list.
    pub fn others(&self) -> impl Iterator<Item = (usize, &'a Sensed)> + Clone + 'a {
        let skip = self.own_index;
        self.vehicles
            .iter()
            .enumerate()
            .filter(move |&(j, _)| Some(j) != skip)
    }

    /// The two runs of the list around the own entry, and the index of the second's first
    /// element.
    pub(crate) fn runs(&self) -> (&'a [Sensed], &'a [Sensed], usize) {
        match self.own_index {
            Some(i) if i < self.vehicles.len() => {
                (&self.vehicles[..i], &self.vehicles[i + 1..], i + 1)
            }
            _ => (self.vehicles, &[][..], self.vehicles.len()),
        }
    }

    /// e(ψ_i) for `own`: from the own entry when it has the own heading, else computed.
    #[inline]
    pub(crate) fn own_direction(&self, own: &VehicleState) -> Vec2 {
        match self.own {
            Some(entry) if entry.heading.to_bits() == own.heading.to_bits() => entry.direction,
            _ => Vec2::from_angle(own.heading),
        }
    }
}

impl<'a> From<&'a [Sensed]> for Sensing<'a> {
    fn from(others: &'a [Sensed]) -> Self {
        Sensing::list(others)
    }
}

impl<'a> From<&'a Vec<Sensed>> for Sensing<'a> {
    fn from(others: &'a Vec<Sensed>) -> Self {
        Sensing::list(others)
    }
}

impl<'a, const N: usize> From<&'a [Sensed; N]> for Sensing<'a> {
    fn from(others: &'a [Sensed; N]) -> Self {
        Sensing::list(others)
    }
}
