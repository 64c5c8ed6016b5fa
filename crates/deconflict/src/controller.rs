//! One control step of one vehicle: cones → union → γ± → F (eqs. (21)–(29)).
//!
//! ```text
//! u_i = F(γ_i^+, γ_i^-)   with u_d saturated by (28) or (42)                  (26)
//! ```
//! Decentralized by construction: the call sees only the own state, the own u_d and the
//! states it senses; it keeps no state between calls except reusable buffers.

use crate::error::{check, Error};
use crate::geometry::Vec2;
use crate::law::{control_function, Piece};
use crate::live::{cone as live_cone, exits_left, pair_sense_left, widened, Exit, Live};
use crate::params::Params;
use crate::pseudo_angle::{
    cone_pass, pseudo_angle_gammas, tagged, unite, Cones, Kernel, PseudoArc, Run,
};
use crate::sensing::{Sensed, Sensing};
use crate::state::VehicleState;
use crate::union::{exit_gammas, gammas_of_arcs, Gammas, Situation, TaggedArc, UnitedArc};
use core::f64::consts::TAU;

/// The turn rate to fly and why.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Decision {
    /// u: commanded turn rate, rad/s, in [−u_max, u_max] (eq. (2)). Positive turns left.
    pub u: f64,
    /// u_d after saturation by eq. (28) or (42), rad/s.
    pub u_desired: f64,
    /// `true` when saturation changed u_d.
    pub desired_limited: bool,
    /// γ± and the case that produced them.
    pub gammas: Gammas,
    /// Which piece of F fired.
    pub piece: Piece,
    /// Number of sensed vehicles already closer than their d_sep (a collision, Definition 1).
    pub separation_violations: usize,
}

impl Decision {
    /// `true` when the own heading is inside a united cone.
    pub fn in_conflict(&self) -> bool {
        self.gammas.in_conflict()
    }

    /// `true` when u equals the (saturated) desired control.
    pub fn follows_desired(&self) -> bool {
        self.piece == Piece::Desired
    }
}

/// The avoidance controller of one vehicle: parameters plus reusable buffers.
///
/// Create one per vehicle or per thread and call [`Controller::decide`] each control step.
/// After the first calls with the largest neighbour count, calls do not allocate.
/// `Send + Sync`, no global state, no randomness.
#[derive(Clone, Debug)]
pub struct Controller {
    params: Params,
    /// `params.live.is_paper()`, decided once: the parameters never change after `new`.
    paper: bool,
    /// The largest list length the buffers have room for (see `reserve`).
    reserved: Reserved,
    kernel: Kernel,
    own_heading: f64,
    cones: Cones,
    united: Vec<PseudoArc>,
    keys: Vec<u128>,
    outside: Vec<u32>,
    /// Indices of the neighbours that may have a cone (scratch of `push_all`).
    candidates: Vec<usize>,
    /// Cones of the last call under `params.live` (empty for the paper's law).
    live_arcs: Vec<TaggedArc>,
    live_widened: Vec<TaggedArc>,
    /// Union of `live_arcs` and of `live_widened`.
    live_united: Vec<UnitedArc>,
    live_united_wide: Vec<UnitedArc>,
    /// What the last call sensed (with its index in the caller's list), kept for the
    /// surrounded fallback and the pair sense of the live law.
    live_sensed: Vec<(Sensed, usize)>,
}

impl Controller {
    /// A controller with validated parameters.
    pub fn new(params: Params) -> Result<Self, Error> {
        params.validate()?;
        Ok(Controller {
            paper: params.live.is_paper(),
            reserved: Reserved(0),
            params,
            kernel: Kernel::best(),
            own_heading: 0.0,
            cones: Cones::default(),
            united: Vec::new(),
            keys: Vec::new(),
            outside: Vec::new(),
            candidates: Vec::new(),
            live_arcs: Vec::new(),
            live_widened: Vec::new(),
            live_united: Vec::new(),
            live_united_wide: Vec::new(),
            live_sensed: Vec::new(),
        })
    }

    /// The parameters in use.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The same controller on the scalar cone pass only, even where the CPU has AVX2: for
    /// benchmarks and tests that compare them. Decisions do not depend on the pass (the
    /// vector passes give the same bits; see [`Controller::cone_pass`]).
    pub fn with_scalar_cone_pass(mut self) -> Self {
        self.kernel = Kernel::Scalar;
        self
    }

    /// Which implementation of the cone pass (eqs. (21)–(23) for every sensed vehicle)
    /// this controller runs on this CPU: `"avx2"` (four neighbours per instruction, where
    /// run-time detection on x86-64 finds AVX2) or `"scalar"`. All give the same arcs bit
    /// for bit, so the choice changes speed, never a decision.
    pub fn cone_pass(&self) -> &'static str {
        self.kernel.name()
    }

    /// One control step: the turn rate u for `own`, given its desired turn rate u_d
    /// (saturated here by eq. (28) or (42)) and what it senses — a slice of [`Sensed`]
    /// vehicles or a [`Sensing`] view (a shared list with the own entry skipped). Indices in
    /// the diagnostics are positions in that list.
    ///
    /// Errors name the field (and the sensed vehicle's index) of any non-finite value,
    /// negative speed or d_sep ≤ 0; nothing is computed from bad data.
    ///
    /// # Runtime
    /// O(k) for k sensed vehicles in the common case, O(k log k) at worst (see the union's
    /// fallback); no trigonometry per pair when speeds are equal and no pair is inside
    /// d_sep, two or three `atan2` per call.
    pub fn decide<'a>(
        &mut self,
        own: &VehicleState,
        u_desired: f64,
        sensing: impl Into<Sensing<'a>>,
    ) -> Result<Decision, Error> {
        let sensing = sensing.into();
        self.begin(own)?;
        if !self.paper {
            let mut violations = 0;
            for (index, s) in sensing.others() {
                check_sensed(s).map_err(|e| e.for_neighbour(index))?;
                violations += self.push_live(own, *s, index);
            }
            return self.finish_live(own, u_desired, violations);
        }
        let own_direction = sensing.own_direction(own);
        let (before, after, after_index) = sensing.runs();
        self.reserve(sensing.vehicles().len());
        let violations = self.push_all(own, own_direction, before, 0)?
            + self.push_all(own, own_direction, after, after_index)?;
        self.finish(u_desired, violations)
    }

    /// Pushes the cones of `sensed`, the first of which has index `first_index` in the
    /// caller's list; returns how many are closer than their d_sep.
    ///
    /// Two passes without data-dependent branches: the first checks every neighbour and
    /// packs the indices of those that can have a cone (about half on fresh geometry) into
    /// `candidates`, advancing by a flag; the second builds their arcs. Whether a neighbour
    /// has a cone is a coin flip that a branch predictor cannot learn, so the first pass
    /// turns it into a store instead of a jump, and the second pass's work is spent only on
    /// neighbours with arcs. Same arcs, in the same order, as one branching pass.
    #[inline]
    fn push_all(
        &mut self,
        own: &VehicleState,
        own_dir: Vec2,
        sensed: &[Sensed],
        first_index: usize,
    ) -> Result<usize, Error> {
        // A list's second run, and a shared list's first for vehicle 0, are empty.
        if sensed.is_empty() {
            return Ok(0);
        }
        let run = Run {
            own,
            own_dir,
            sensed,
            first_index,
        };
        cone_pass(
            self.kernel,
            &mut self.cones,
            &mut self.candidates,
            run,
            &mut |k| check_sensed(&sensed[k]).map_err(|e| e.for_neighbour(first_index + k)),
        )
    }

    /// Room for the arcs of `k` sensed vehicles; the buffers grow only past the largest k
    /// seen ([`Controller::grow`]).
    fn reserve(&mut self, k: usize) {
        if k > self.reserved.0 {
            self.grow(k);
        }
    }

    /// Room in every buffer of the hot path for the arcs of `k` sensed vehicles (at most
    /// four each), so that buffer sizes depend on the largest k seen, not on each call.
    #[cold]
    #[inline(never)]
    fn grow(&mut self, k: usize) {
        let arcs = 4 * k;
        self.cones.reserve(arcs);
        self.united.reserve(arcs.saturating_sub(self.united.len()));
        self.keys.reserve(arcs.saturating_sub(self.keys.len()));
        self.outside
            .reserve(arcs.saturating_sub(self.outside.len()));
        self.reserved = Reserved(k);
    }

    fn begin(&mut self, own: &VehicleState) -> Result<(), Error> {
        own.validate()?;
        self.own_heading = own.heading;
        self.cones.clear();
        self.live_arcs.clear();
        self.live_sensed.clear();
        Ok(())
    }

    /// Records one sensed vehicle for the live law; 1 if it is inside d_sep.
    fn push_live(&mut self, own: &VehicleState, sensed: Sensed, index: usize) -> usize {
        self.live_sensed.push((sensed, index));
        let r = sensed.position - own.position;
        usize::from(r.length_squared() < sensed.d_sep * sensed.d_sep)
    }

    /// The cones of the recorded vehicles under `live`, and γ± with the exit of
    /// [`Live::exit`] taken from the cones widened by [`Live::widening`].
    fn live_gammas(&mut self, own: &VehicleState, live: &Live) -> Gammas {
        self.live_arcs.clear();
        for &(sensed, index) in &self.live_sensed {
            let arcs = &mut self.live_arcs;
            live_cone(
                own,
                &sensed.state(),
                sensed.d_sep,
                self.params.u_max,
                live,
                &mut |arc| {
                    arcs.push(TaggedArc {
                        arc,
                        neighbour: index,
                    })
                },
            );
        }
        let truth = gammas_of_arcs(own.heading, &self.live_arcs, &mut self.live_united);
        // The exit of a true conflict: by the union's exits, or by the most urgent pair.
        let sensed = &self.live_sensed;
        let exit_left = |united: &[UnitedArc]| {
            let pair = match live.exit {
                Exit::PairSense { bias } => pair_sense_left(own, sensed, bias),
                _ => None,
            };
            pair.unwrap_or_else(|| exits_left(united, live.exit))
        };
        let true_conflict = |united: &[UnitedArc]| exit_gammas(united, exit_left(united));
        if live.widening == 0.0 || truth.situation == Situation::Surrounded {
            return match truth.situation {
                Situation::Conflict { .. } => true_conflict(&self.live_united),
                _ => truth,
            };
        }
        self.live_widened.clear();
        self.live_widened
            .extend(self.live_arcs.iter().map(|t| TaggedArc {
                arc: widened(t.arc, live.widening),
                neighbour: t.neighbour,
            }));
        let wide = gammas_of_arcs(own.heading, &self.live_widened, &mut self.live_united_wide);
        match (truth.situation, wide.situation) {
            (_, Situation::Clear | Situation::Free) => wide,
            (Situation::Conflict { .. }, Situation::Conflict { .. }) => {
                true_conflict(&self.live_united_wide)
            }
            // In a margin only: leave away from the true cone, never across it. A true cone
            // lies inside the widened arc on the right iff the free right turn γ⁺ to it is
            // shorter than the widened arc's right exit (and likewise on the left).
            (_, Situation::Conflict { .. }) => {
                let wide_united = &self.live_united_wide;
                let last = wide_united[wide_united.len() - 1];
                let cone_right = truth.gamma_plus < TAU - last.start;
                let cone_left = truth.gamma_minus < last.end - TAU;
                match (cone_right, cone_left) {
                    (true, false) => exit_gammas(wide_united, true),
                    (false, true) => exit_gammas(wide_united, false),
                    // Pinned between true cones: the paper's F on them (Theorem 1's case).
                    _ => truth,
                }
            }
            // Widened, the cones cover every heading: leave the true ones.
            (Situation::Conflict { .. }, _) => true_conflict(&self.live_united),
            _ => truth,
        }
    }

    /// γ± and F under `params.live`.
    fn finish_live(
        &mut self,
        own: &VehicleState,
        u_desired: f64,
        separation_violations: usize,
    ) -> Result<Decision, Error> {
        let (u_desired_sat, desired_limited) = self.params.saturate_desired(u_desired)?;
        // Room for the most arcs k vehicles can give (as `reserve` does for the hot path), so
        // that buffer sizes depend on the largest k seen, not on each call's geometry.
        let arcs = 4 * self.live_sensed.len();
        for buffer in [&mut self.live_arcs, &mut self.live_widened] {
            buffer.reserve(arcs.saturating_sub(buffer.len()));
        }
        for buffer in [&mut self.live_united, &mut self.live_united_wide] {
            buffer.reserve(arcs.saturating_sub(buffer.len()));
        }
        let mut live = self.params.live;
        let mut gammas = self.live_gammas(own, &live);
        // Surrounded: no heading is free of the conflicts within τ. Look for the heading that
        // stays clear longest instead of turning left blindly: drop the near field and halve
        // the horizon until a free heading appears (at most six halvings, τ/64; past that
        // the paper's tie-break stands).
        for _ in 0..6 {
            let Some(tau) = live.horizon else { break };
            if gammas.situation != Situation::Surrounded {
                break;
            }
            live.near_field = false;
            live.horizon = Some(0.5 * tau);
            gammas = self.live_gammas(own, &live);
        }
        Ok(self.decision(
            gammas,
            u_desired_sat,
            desired_limited,
            separation_violations,
        ))
    }

    /// u = F(γ⁺, γ⁻), eqs. (26)–(27), and the decision that explains it.
    fn decision(
        &self,
        gammas: Gammas,
        u_desired: f64,
        desired_limited: bool,
        separation_violations: usize,
    ) -> Decision {
        let (u, piece) = control_function(
            gammas.gamma_plus,
            gammas.gamma_minus,
            u_desired,
            &self.params,
        );
        Decision {
            u,
            u_desired,
            desired_limited,
            gammas,
            piece,
            separation_violations,
        }
    }

    fn finish(&mut self, u_desired: f64, separation_violations: usize) -> Result<Decision, Error> {
        let (u_desired_sat, desired_limited) = self.params.saturate_desired(u_desired)?;
        let gammas = pseudo_angle_gammas(
            &self.cones,
            &mut self.keys,
            &mut self.united,
            &mut self.outside,
        );
        Ok(self.decision(
            gammas,
            u_desired_sat,
            desired_limited,
            separation_violations,
        ))
    }

    /// The cones of the last call, one entry per arc, tagged with the sensed vehicle, in
    /// absolute headings (computed on demand from the hot path's edge vectors).
    pub fn cones(&self) -> impl Iterator<Item = TaggedArc> + '_ {
        self.cones
            .arcs()
            .iter()
            .map(|a| tagged(a, self.own_heading))
            .chain(self.live_arcs.iter().copied())
    }

    /// The united cones of the last call, as radian offsets from the own heading then, in
    /// increasing start (the arc containing the own heading, if any, last).
    ///
    /// Computed on demand: a conflict-free call finds γ± without uniting (see
    /// `pseudo_angle_gammas`), so the union is a diagnostic that costs only when asked for.
    pub fn united(&self) -> Vec<UnitedArc> {
        if !self.params.live.is_paper() {
            let mut united = Vec::new();
            gammas_of_arcs(self.own_heading, &self.live_arcs, &mut united);
            return united;
        }
        let (mut keys, mut arcs) = (Vec::new(), Vec::new());
        unite(self.cones.arcs(), &mut keys, &mut arcs);
        arcs.iter().map(|a| a.united()).collect()
    }
}

/// How many sensed vehicles a controller's buffers have room for. A clone starts again from
/// none: a cloned `Vec` keeps its length but not its capacity, so the clone's first call
/// makes the room anew.
#[derive(Debug)]
struct Reserved(usize);

impl Clone for Reserved {
    fn clone(&self) -> Self {
        Reserved(0)
    }
}

/// The named error for a sensed vehicle's first bad field (its velocity is derived from
/// heading and speed, so it is finite when they are).
fn check_sensed(n: &Sensed) -> Result<(), Error> {
    n.state().validate()?;
    check(
        "d_sep",
        n.d_sep,
        |d| d > 0.0 && d <= crate::state::MAX_MAGNITUDE,
        "0 < d_sep <= 1e30",
    )?;
    Ok(())
}
