//! Desired (outer-loop) controllers: what a vehicle would do if it were alone (Sec. II's u_d).

use deconflict::angle::wrap_to_pi;
use deconflict::{Vec2, VehicleState};

/// An outer-loop controller producing the desired turn rate u_d.
///
/// `desired` must be a pure function of its inputs so that vehicles can be stepped in
/// parallel; progress along a mission (e.g. the next waypoint) is updated in `advance`,
/// which the simulator calls once per step for each vehicle, after integration (vehicles in
/// parallel, each controller on its own vehicle only). A vehicle holds its controller as a
/// [`Desired`]: the built-in controllers inline, yours through [`Desired::custom`].
pub trait DesiredController: Send + Sync + core::fmt::Debug {
    /// u_d in rad/s for the vehicle in `own` at time `t`. Not yet saturated.
    fn desired(&self, own: &VehicleState, t: f64) -> f64;

    /// Updates mission progress after a step. Default: nothing.
    fn advance(&mut self, _own: &VehicleState, _t: f64) {}

    /// Signed distance from the desired path (positive to its left), if there is one.
    fn cross_track(&self, _own: &VehicleState) -> Option<f64> {
        None
    }

    /// Progress toward the task, in length units, if it has a measure: along-path distance
    /// for path following, distance closed toward the goal for goal seeking.
    fn progress(&self, _start: &VehicleState, _now: &VehicleState) -> Option<f64> {
        None
    }

    /// Time at which the task was completed (goal reached), if it has been.
    fn completed_at(&self) -> Option<f64> {
        None
    }

    /// The vehicle's state when the task was completed, so that path efficiency is measured
    /// up to the goal and not over the flight after it.
    fn completion_state(&self) -> Option<VehicleState> {
        None
    }

    /// The straight desired path as a segment, for drawing.
    fn path_segment(&self, _length: f64) -> Option<[(f64, f64); 2]> {
        None
    }
}

/// Path following of Sec. V: hold the straight line through `origin` with heading `heading`.
///
/// ```text
/// printed:      u_d = k2 (ψ − ψ(0) − arctan(d / k1))                          (43)
/// implemented:  u_d = −k2 (wrap(ψ − ψ(0)) + arctan(d / k1)),  d > 0 left of the path
/// ```
/// As printed, eq. (43) is positive feedback on the heading error (∂u_d/∂ψ = k2 > 0), which
/// turns a vehicle away from its path; the implemented law is the stable one with the
/// paper's gains (k1 = 1 unit, k2 = 5 Hz): it steers toward the line and asymptotically onto
/// it, with the intercept angle arctan(d/k1) < π/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathFollowing {
    /// A point of the path (the vehicle's initial position in the paper).
    pub origin: Vec2,
    /// Direction ψ(0) of the path, rad.
    pub heading: f64,
    /// k1 > 0: length scale of the intercept law, units (paper: 1).
    pub k1: f64,
    /// k2 > 0: gain, 1/s (paper: 5).
    pub k2: f64,
}

impl PathFollowing {
    /// The paper's path follower for a vehicle starting in `start`: k1 = 1, k2 = 5.
    pub fn paper(start: &VehicleState) -> Self {
        PathFollowing {
            origin: start.position,
            heading: start.heading,
            k1: 1.0,
            k2: 5.0,
        }
    }

    fn signed_distance(&self, p: Vec2) -> f64 {
        Vec2::from_angle(self.heading).cross(p - self.origin)
    }
}

impl DesiredController for PathFollowing {
    fn desired(&self, own: &VehicleState, _t: f64) -> f64 {
        let d = self.signed_distance(own.position);
        -self.k2 * (wrap_to_pi(own.heading - self.heading) + (d / self.k1).atan())
    }

    fn cross_track(&self, own: &VehicleState) -> Option<f64> {
        Some(self.signed_distance(own.position))
    }

    fn progress(&self, start: &VehicleState, now: &VehicleState) -> Option<f64> {
        let dir = Vec2::from_angle(self.heading);
        Some(dir.dot(now.position - start.position))
    }

    fn path_segment(&self, length: f64) -> Option<[(f64, f64); 2]> {
        let end = self.origin + Vec2::from_angle(self.heading) * length;
        Some([(self.origin.x, self.origin.y), (end.x, end.y)])
    }
}

/// Goal seeking through waypoints: turn toward the bearing of the current waypoint,
/// u_d = k · wrap(∠(p_w − r) − ψ); a waypoint is reached within `radius`. After the last,
/// u_d = 0 (fly on straight).
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoints {
    /// The waypoints in order.
    pub points: Vec<Vec2>,
    /// Capture radius, units (> 0).
    pub radius: f64,
    /// Gain k, 1/s (> 0).
    pub gain: f64,
    next: usize,
    done_at: Option<f64>,
    done_state: Option<VehicleState>,
}

impl Waypoints {
    /// A waypoint follower starting at the first point.
    pub fn new(points: Vec<Vec2>, radius: f64, gain: f64) -> Self {
        Waypoints {
            points,
            radius,
            gain,
            next: 0,
            done_at: None,
            done_state: None,
        }
    }
}

impl DesiredController for Waypoints {
    fn desired(&self, own: &VehicleState, _t: f64) -> f64 {
        match self.points.get(self.next) {
            Some(&goal) => {
                let bearing = (goal - own.position).angle();
                self.gain * wrap_to_pi(bearing - own.heading)
            }
            None => 0.0,
        }
    }

    fn advance(&mut self, own: &VehicleState, t: f64) {
        if let Some(&goal) = self.points.get(self.next) {
            if (goal - own.position).length() <= self.radius {
                self.next += 1;
                if self.next == self.points.len() {
                    self.done_at = Some(t);
                    self.done_state = Some(*own);
                }
            }
        }
    }

    fn progress(&self, start: &VehicleState, now: &VehicleState) -> Option<f64> {
        let goal = *self.points.last()?;
        Some((goal - start.position).length() - (goal - now.position).length())
    }

    fn completed_at(&self) -> Option<f64> {
        self.done_at
    }

    fn completion_state(&self) -> Option<VehicleState> {
        self.done_state
    }
}

/// A constant desired turn rate (0 flies straight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantTurn {
    /// u_d, rad/s.
    pub rate: f64,
}

impl DesiredController for ConstantTurn {
    fn desired(&self, _own: &VehicleState, _t: f64) -> f64 {
        self.rate
    }

    fn path_segment(&self, _length: f64) -> Option<[(f64, f64); 2]> {
        None
    }
}

/// A vehicle's desired controller: the built-in ones stored inline (so the world's spatial
/// sort moves them with their vehicles and a step reads them without chasing a pointer), or
/// any [`DesiredController`] of your own behind a box.
///
/// `Desired` itself implements [`DesiredController`], dispatching statically to the
/// built-in arms. `From` converts each controller (and a box) into the matching arm:
///
/// ```
/// use deconflict_sim::{ConstantTurn, Desired, DesiredController};
/// use deconflict::VehicleState;
///
/// #[derive(Debug)]
/// struct Weave;
/// impl DesiredController for Weave {
///     fn desired(&self, _own: &VehicleState, t: f64) -> f64 {
///         (t * 0.5).sin()
///     }
/// }
///
/// let own = VehicleState::at(0.0, 0.0);
/// let inline = Desired::from(ConstantTurn { rate: 0.1 });
/// let custom = Desired::custom(Weave);
/// assert_eq!(inline.desired(&own, 0.0), 0.1);
/// assert_eq!(custom.desired(&own, 0.0), 0.0);
/// ```
#[derive(Debug)]
pub enum Desired {
    /// Path following, eq. (43).
    Path(PathFollowing),
    /// A constant turn rate.
    Constant(ConstantTurn),
    /// Waypoints, boxed: the list and the completion record are larger than every other
    /// arm together, and would grow every vehicle.
    Waypoints(Box<Waypoints>),
    /// Any other controller.
    Custom(Box<dyn DesiredController>),
}

impl Desired {
    /// Boxes a controller of your own.
    pub fn custom(controller: impl DesiredController + 'static) -> Self {
        Desired::Custom(Box::new(controller))
    }

    /// Whether `cross_track` can ever return `Some` (path following, or a custom controller,
    /// which might), so that runs without paths keep no cross-track accumulators.
    pub(crate) fn may_have_path(&self) -> bool {
        matches!(self, Desired::Path(_) | Desired::Custom(_))
    }
}

impl From<PathFollowing> for Desired {
    fn from(c: PathFollowing) -> Self {
        Desired::Path(c)
    }
}

impl From<ConstantTurn> for Desired {
    fn from(c: ConstantTurn) -> Self {
        Desired::Constant(c)
    }
}

impl From<Waypoints> for Desired {
    fn from(c: Waypoints) -> Self {
        Desired::Waypoints(Box::new(c))
    }
}

impl From<Box<dyn DesiredController>> for Desired {
    fn from(c: Box<dyn DesiredController>) -> Self {
        Desired::Custom(c)
    }
}

/// Calls `$call` on the controller in any arm (static dispatch for the built-in ones).
macro_rules! each_arm {
    ($self:expr, $c:ident => $call:expr) => {
        match $self {
            Desired::Path($c) => $call,
            Desired::Constant($c) => $call,
            Desired::Waypoints($c) => $call,
            Desired::Custom($c) => $call,
        }
    };
}

impl DesiredController for Desired {
    #[inline]
    fn desired(&self, own: &VehicleState, t: f64) -> f64 {
        each_arm!(self, c => c.desired(own, t))
    }

    #[inline]
    fn advance(&mut self, own: &VehicleState, t: f64) {
        each_arm!(self, c => c.advance(own, t))
    }

    #[inline]
    fn cross_track(&self, own: &VehicleState) -> Option<f64> {
        each_arm!(self, c => c.cross_track(own))
    }

    fn progress(&self, start: &VehicleState, now: &VehicleState) -> Option<f64> {
        each_arm!(self, c => c.progress(start, now))
    }

    fn completed_at(&self) -> Option<f64> {
        each_arm!(self, c => c.completed_at())
    }

    fn completion_state(&self) -> Option<VehicleState> {
        each_arm!(self, c => c.completion_state())
    }

    fn path_segment(&self, length: f64) -> Option<[(f64, f64); 2]> {
        each_arm!(self, c => c.path_segment(length))
    }
}

/// Heading of the bearing from `from` to `to` (used by generators): e.g. "toward the centre".
pub fn bearing(from: Vec2, to: Vec2) -> f64 {
    let d = to - from;
    if d.length_squared() == 0.0 {
        0.0
    } else {
        d.angle()
    }
}
