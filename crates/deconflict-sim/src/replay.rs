//! What an animated replay of a run needs, sampled every few instants: each vehicle's state,
//! its control and γ±, and what it is doing ([`Mode`]), in a fixed vehicle order (by the
//! ids' initial order, whatever re-sorting the world does while it flies).

use std::collections::HashMap;

use crate::world::World;

/// What a vehicle is doing at an instant, as a replay colours it. The first that applies:
/// colliding, in conflict, constrained, free.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Flies its desired control u_d.
    Free = 0,
    /// Conflict-free but not flying u_d: the law (or the policy) bends its turn rate.
    Constrained = 1,
    /// Its heading is inside a united cone (the CSV's `in_conflict`).
    Conflict = 2,
    /// Closer than the pair separation to its nearest sensed vehicle (Definition 1).
    Colliding = 3,
}

impl Mode {
    /// The digit a replay file stores (0 free … 3 colliding).
    pub fn digit(self) -> char {
        char::from(b'0' + self as u8)
    }
}

/// One vehicle at one sampled instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplaySample {
    /// x, units.
    pub x: f64,
    /// y, units.
    pub y: f64,
    /// Heading ψ, rad (unwrapped, as integrated and as in trajectory.csv).
    pub heading: f64,
    /// Flown turn rate u, rad/s.
    pub u: f64,
    /// Saturated desired turn rate u_d, rad/s.
    pub u_desired: f64,
    /// γ⁺, rad.
    pub gamma_plus: f64,
    /// γ⁻, rad.
    pub gamma_minus: f64,
    /// What it is doing.
    pub mode: Mode,
}

/// Samples of a run for a replay: every `stride`-th instant, every vehicle, in the order of
/// [`ReplayRecorder::ids`].
///
/// # Runtime
/// O(n) per sampled instant (one hash look-up per vehicle only after the world re-sorted);
/// memory 64 bytes per vehicle per sample.
#[derive(Clone, Debug)]
pub struct ReplayRecorder {
    stride: usize,
    ids: Vec<u32>,
    slot: HashMap<u32, usize>,
    t: Vec<f64>,
    samples: Vec<ReplaySample>,
    order: Vec<usize>,
}

impl ReplayRecorder {
    /// An empty recorder for `world`'s vehicles (in their current order), keeping every
    /// `stride`-th instant (0 is taken as 1).
    pub fn new(world: &World, stride: usize) -> Self {
        let ids: Vec<u32> = world.vehicles().iter().map(|v| v.id).collect();
        let slot = ids.iter().enumerate().map(|(k, &id)| (id, k)).collect();
        ReplayRecorder {
            stride: stride.max(1),
            order: (0..ids.len()).collect(),
            ids,
            slot,
            t: Vec::new(),
            samples: Vec::new(),
        }
    }

    /// Samples the world's current instant if its index is a multiple of the stride. Call
    /// from [`World::run`]'s `on_frame`, like [`crate::Recording::observe`].
    pub fn observe(&mut self, world: &World) {
        if !world.step_index().is_multiple_of(self.stride) {
            return;
        }
        let vehicles = world.vehicles();
        // `order[i]`: the slot of world index i (recomputed only when the world re-sorted).
        if vehicles
            .iter()
            .zip(&self.order)
            .any(|(v, &k)| self.ids.get(k) != Some(&v.id))
        {
            self.order = vehicles
                .iter()
                .map(|v| self.slot.get(&v.id).copied().unwrap_or(usize::MAX))
                .collect();
        }
        self.t.push(world.time());
        let n = self.ids.len();
        let base = self.samples.len();
        let blank = ReplaySample {
            x: 0.0,
            y: 0.0,
            heading: 0.0,
            u: 0.0,
            u_desired: 0.0,
            gamma_plus: 0.0,
            gamma_minus: 0.0,
            mode: Mode::Free,
        };
        self.samples.resize(base + n, blank);
        for (i, ((v, state), step)) in vehicles
            .iter()
            .zip(world.states())
            .zip(world.steps())
            .enumerate()
        {
            let Some(&k) = self.order.get(i).filter(|&&k| k < n) else {
                continue;
            };
            let c = &step.command;
            let nearest = vehicles.get(step.nearest_index as usize);
            let colliding = step.collisions_above > 0
                || nearest.is_some_and(|o| step.nearest < v.radius + o.radius);
            let mode = if colliding {
                Mode::Colliding
            } else if c.in_conflict {
                Mode::Conflict
            } else if !c.follows_desired {
                Mode::Constrained
            } else {
                Mode::Free
            };
            self.samples[base + k] = ReplaySample {
                x: state.position.x,
                y: state.position.y,
                heading: state.heading,
                u: c.u,
                u_desired: c.u_desired,
                gamma_plus: c.gamma_plus,
                gamma_minus: c.gamma_minus,
                mode,
            };
        }
    }

    /// Sample every this many instants.
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Vehicle ids, in the order of each frame's samples (the world's order at creation).
    pub fn ids(&self) -> &[u32] {
        &self.ids
    }

    /// Sample times, s.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The samples of frame `f` (one per vehicle, in [`ReplayRecorder::ids`] order); empty
    /// past the last frame.
    pub fn frame(&self, f: usize) -> &[ReplaySample] {
        let n = self.ids.len();
        self.samples.get(f * n..(f + 1) * n).unwrap_or(&[])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Registry, Scenario};

    #[test]
    fn a_pair_starting_inside_its_separation_is_colliding_and_frames_follow_the_stride() {
        let scenario = Scenario::parse(
            "duration = 6.0\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n\
             [[vehicles]]\nx = 1.5\ny = 0.0\nheading = 3.14159\n",
            "pair",
            &Registry::laws(),
        )
        .unwrap();
        let mut world = scenario.world().unwrap();
        let mut rec = ReplayRecorder::new(&world, 10);
        world
            .run(|w| {
                rec.observe(w);
                Ok(())
            })
            .unwrap();
        assert_eq!(rec.times().len(), world.total_steps() / 10 + 1);
        let first = rec.frame(0);
        assert_eq!(first.len(), 2);
        assert_eq!(first[0].mode, Mode::Colliding, "starts 1.5 apart, d_sep 2");
        assert_eq!(first[1].x, 1.5);
        assert!(rec.frame(rec.times().len()).is_empty());
        let last = rec.frame(rec.times().len() - 1);
        assert!(last.iter().all(|s| s.mode != Mode::Colliding), "{last:?}");
    }
}
