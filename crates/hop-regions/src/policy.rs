//! A control policy of one foothold section: its domain `D` and feasible goal set `G_f`.
//!
//! Domain (the paper's eq. 1 with the minimum apex height of III-C), for a section `[a, b]` whose
//! virtual surface is at `z_v`:
//! ```text
//! D = { (y, z, yd) : yd in R_V,  z - z_v >= h_min,  H = (z - z_v) + yd^2/(2g) in R_E,
//!                    y_td = y + yd sqrt(2 (z - z_v) / g) in [a', b'],  descent in free space }
//! ```
//! `[a', b']` is the section `[a, b]` shrunk by [`EDGE_MARGIN`] at an end where its flat ground
//! ends ([`Section::touchdown_range`]), so that a state of `D` really lands on its foothold; and
//! "in free space" means keeping [`CORNER_MARGIN`] from every higher piece, for the same reason.
//! Feasible goal set: the apexes `X* = (y*, z*, yd*)` that the deadbeat control reaches from every
//! state of `D` with a control in `U`, with `yd*` in the kind's outgoing range and the ascent (and
//! the stance shift) in free space. With `s = sqrt(2 g (z* - z_v))`, `v' = (yd*, s)` and
//! `y_lo = y* - yd* s / g`, and `S` the touchdown-velocity set of `D` (see [`TouchdownSet`]):
//! ```text
//! k <= k_hi  for all v in S  <=>  min_{v in S} |v - c_hi v'| >= r_hi |v'|
//! k >= k_lo  for all v in S  <=>  max_{v in S} |v - c_lo v'| <= r_lo |v'|
//!            c = (k_b - 1) / (2 k_b),  r = sqrt(c^2 + 1 / k_b)
//! theta in [th_lo, th_hi]    <=>  th_lo <= atan2(vy - yd*, s + w) <= th_hi  for all (vy, w) in S
//! dy in [dy_lo, dy_hi]       <=   y_lo in [b + dy_lo, a + dy_hi]
//! ```
//! The liftoff range is taken over the span `[a, b]`, not over `[a', b']`: up to `EDGE_MARGIN`
//! narrower than exact at an end where the flat ground ends (sound), and then the goal side does
//! not depend on where the neighbouring ground lies. Otherwise these are exact when the descent
//! check of `D` removes no touchdown velocity from `S` ([`Policy::goal_is_exact`]); when it does,
//! `S` is a superset of the true one and `G_f` a subset of the true feasible goal set: still
//! sound, slightly conservative.

use hop_dynamics::map::{liftoff_position, liftoff_velocity};
use hop_dynamics::{Apex, Control, ControlBounds, Interval, Params, Real, Vector2, deadbeat};
use hop_terrain::Terrain;
use rand::Rng;

use crate::aabb::Aabb;
use crate::params::Kind;
use crate::touchdown_set::TouchdownSet;

/// Slack of the envelope bounds in [`Policy::domain_contains`] and [`Policy::goal_contains`]
/// (m, m/s): far below anything the simulator resolves (it locates events to 1e-9 m).
pub const BOUND_SLACK: Real = 1e-12;

/// How far inside an end of its flat ground (a wall's foot, a hole's edge, the map's end) the
/// touchdown point of a state of `D` must lie, m. The simulator locates a touchdown by bisection to
/// `f64` resolution, so its touchdown point differs from the model's by round-off only (below
/// 1e-12 m on the paper's maps); at the flat ground's end that round-off decides between landing
/// and hitting the wall's face or missing the edge. 1e-9 m is a thousand times that round-off and
/// far below any physical resolution (see `docs/method.md`).
pub const EDGE_MARGIN: Real = 1e-9;

/// How far the descent of a state of `D` and the ascent of a goal of `G_f` must keep from every
/// piece higher than the section's virtual surface, in each coordinate, m (above its top, beside
/// its faces: `Terrain::arc_clears`). An arc that grazes a corner, or whose apex lies a rounding
/// error before a wall's face, is in free space exactly, but the simulator's round-off (about
/// 1e-14 m) decides whether it passes or hits the face, or lands on the higher piece instead of
/// the section beyond it: found by simulating states and goals bisected onto these boundaries
/// (2.6 % of them on fig7), all of which the margin removes. The same size as [`EDGE_MARGIN`],
/// for the same reason.
pub const CORNER_MARGIN: Real = 1e-9;

/// The planner's model of the world: hopper parameters and the *virtual* sensed terrain.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    params: Params,
    ground: Terrain,
    surface: Terrain,
}

impl Model {
    /// The model of a hopper over the sensed ground (real heights; raised by `l0` here). The
    /// ground keeps its pieces (sections are cut per piece); the virtual terrain has equal
    /// neighbours joined (`Terrain::joined`: the same geometry, fewer pieces for the flights'
    /// tests to walk, as on a map kept on its section lattice).
    pub fn new(params: Params, sensed_ground: &Terrain) -> Self {
        Self {
            params,
            ground: sensed_ground.clone(),
            surface: sensed_ground.joined().raised(params.leg_length()),
        }
    }

    /// Hopper parameters.
    #[inline]
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The sensed ground (real heights).
    #[inline]
    pub fn ground(&self) -> &Terrain {
        &self.ground
    }

    /// The virtual terrain (sensed ground raised by the leg length).
    #[inline]
    pub fn surface(&self) -> &Terrain {
        &self.surface
    }

    /// Gravity `g`.
    #[inline]
    pub fn gravity(&self) -> Real {
        self.params.gravity()
    }
}

/// A foothold section: a stretch `[start, end]` of one ground piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Index of the section, counted over the whole map from the left.
    pub index: usize,
    /// Index of the ground piece it belongs to (into `Terrain::pieces`).
    pub piece: usize,
    /// Left end, m.
    pub start: Real,
    /// Right end, m.
    pub end: Real,
    /// Ground height (real, not raised), m.
    pub height: Real,
    /// The flat ground this section is part of: the maximal stretch of ground at the same height
    /// around it (a touchdown anywhere on it is safe; beyond it lies a wall or a hole).
    pub ground: Interval,
}

impl Section {
    /// `[start, end]`.
    #[inline]
    pub fn span(&self) -> Interval {
        Interval::new(self.start, self.end)
    }

    /// The touchdown points of the domain `[a', b']`: the span, shrunk by [`EDGE_MARGIN`] at an
    /// end where the flat ground ends (`a' = a + m` when `a = G.lo`, `b' = b - m` when `b = G.hi`,
    /// `G` = [`Section::ground`]); closed at an end inside the flat ground, where a miss lands on
    /// the neighbouring section at the same height. Empty (`lo > hi`) for a section narrower than
    /// the margins.
    pub fn touchdown_range(&self) -> Interval {
        let lo = if self.start <= self.ground.lo {
            self.start + EDGE_MARGIN
        } else {
            self.start
        };
        let hi = if self.end >= self.ground.hi {
            self.end - EDGE_MARGIN
        } else {
            self.end
        };
        Interval::new(lo, hi)
    }
}

/// One control policy `Phi`: a section, a kind, an energy level and the sets they define.
#[derive(Debug, Clone, PartialEq)]
pub struct Policy {
    id: usize,
    name: String,
    section: Section,
    kind: Kind,
    level: usize,
    speed_in: Interval,
    speed_out: Interval,
    energy: Interval,
    min_height: Real,
    controls: ControlBounds,
    envelope: Envelope,
    /// Virtual surface height `z_v = z_g + l0`.
    surface_height: Real,
    touchdowns: TouchdownSet,
    /// Allowed liftoff positions `[b + dy_lo, a + dy_hi]` over the span `[a, b]` (may be empty:
    /// `lo > hi`); see [`liftoff_range_of`].
    liftoff: Interval,
    goal_exact: bool,
    domain_box: Option<Aabb>,
    goal_box: Option<Aabb>,
}

/// Everything that defines a policy, as generation chooses it.
#[derive(Debug, Clone, PartialEq)]
pub struct PolicySpec {
    /// Dense id.
    pub id: usize,
    /// The foothold section.
    pub section: Section,
    /// The kind.
    pub kind: Kind,
    /// Energy level index.
    pub level: usize,
    /// Apex speed range of the domain `R_V`, m/s.
    pub speed_in: Interval,
    /// Apex speed range of the goals, m/s.
    pub speed_out: Interval,
    /// Energy range `R_E` as equivalent height above `z_v`, m.
    pub energy: Interval,
    /// Minimum apex flight height `h_min` above `z_v`, m.
    pub min_height: Real,
    /// Allowed controls `U`.
    pub controls: ControlBounds,
    /// The limits shared by all policies of the map.
    pub envelope: Envelope,
}

/// The limits that no policy of the map goes beyond: outside them no domain holds a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Apex speeds of all kinds, m/s.
    pub speed: Interval,
    /// Equivalent heights of all energy levels, m.
    pub energy: Interval,
}

/// The descent checks made for the policies of one model ([`Policy::goal_is_exact`]), to share
/// among the policies with the same domain side: the kinds of a section that enter the same
/// way differ only in their goal side, and the check reads the domain side only (the touchdown
/// velocities, the section and its virtual surface).
#[derive(Debug, Clone, Default)]
pub struct DescentChecks(Vec<([u64; 8], bool)>);

impl DescentChecks {
    /// What the descent check of `policy`'s domain side says on `model`, made once per domain
    /// side.
    fn cuts(&mut self, policy: &Policy, model: &Model) -> bool {
        let bits = |x: Real| x.to_bits();
        let key = [
            bits(policy.speed_in.lo),
            bits(policy.speed_in.hi),
            bits(policy.min_height),
            bits(policy.energy.lo),
            bits(policy.energy.hi),
            bits(policy.section.start),
            bits(policy.section.end),
            bits(policy.surface_height),
        ];
        if let Some(&(_, cuts)) = self.0.iter().find(|(k, _)| *k == key) {
            return cuts;
        }
        let cuts = policy.descent_cuts_touchdowns(model);
        self.0.push((key, cuts));
        cuts
    }
}

impl Policy {
    /// Builds the policy and precomputes its sets over the model.
    pub fn new(model: &Model, spec: PolicySpec) -> Self {
        Self::new_sharing(model, spec, &mut DescentChecks::default())
    }

    /// [`Policy::new`], with the descent checks made so far for other policies of the same
    /// `model` (kept small: one section's). The same policy, bit for bit.
    pub fn new_sharing(model: &Model, spec: PolicySpec, checks: &mut DescentChecks) -> Self {
        let g = model.gravity();
        let z_v = model.params().virtual_height(spec.section.height);
        let r = |h: Real| (2.0 * g * h.max(0.0)).sqrt();
        let touchdowns = TouchdownSet::new(
            spec.speed_in,
            r(spec.min_height),
            r(spec.energy.lo),
            r(spec.energy.hi),
        );
        let liftoff = liftoff_range_of(&spec.section, &spec.controls);
        let name = policy_name(spec.section.index, spec.kind, spec.level);
        let mut policy = Policy {
            id: spec.id,
            name,
            section: spec.section,
            kind: spec.kind,
            level: spec.level,
            speed_in: spec.speed_in,
            speed_out: spec.speed_out,
            energy: spec.energy,
            min_height: spec.min_height,
            controls: spec.controls,
            envelope: spec.envelope,
            surface_height: z_v,
            touchdowns,
            liftoff,
            goal_exact: true,
            domain_box: None,
            goal_box: None,
        };
        policy.domain_box = policy.compute_domain_box(g);
        policy.goal_box = policy
            .compute_goal_box(g)
            .filter(|_| policy.some_stance_shift_is_free(model));
        policy.goal_exact = !checks.cuts(&policy, model);
        policy
    }

    /// The same policy under a new id and section numbering, after the map around it changed
    /// without touching what its sets read: `section` must have the same span and height (its
    /// flat ground may differ: only the touchdown range of `D` ([`Section::touchdown_range`], read
    /// afresh by [`Policy::domain_contains`], [`Policy::domain_depth`]) and
    /// [`Policy::safety_depth`] read it; the liftoff range and the domain and goal boxes are
    /// computed over the span).
    pub fn renumbered(&self, id: usize, section: Section) -> Policy {
        debug_assert!(
            section.start == self.section.start
                && section.end == self.section.end
                && section.height == self.section.height
        );
        let mut policy = self.clone();
        if section.index != self.section.index {
            policy.name = policy_name(section.index, self.kind, self.level);
        }
        policy.id = id;
        policy.section = section;
        policy
    }

    /// Dense id (index in the policy table).
    #[inline]
    pub fn id(&self) -> usize {
        self.id
    }
    /// Stable readable name, `s<section>.<kind>.e<level>`.
    #[inline]
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The foothold section.
    #[inline]
    pub fn section(&self) -> &Section {
        &self.section
    }
    /// The kind.
    #[inline]
    pub fn kind(&self) -> Kind {
        self.kind
    }
    /// Energy level index.
    #[inline]
    pub fn level(&self) -> usize {
        self.level
    }
    /// Apex speed range of the domain `R_V`.
    #[inline]
    pub fn speed_in(&self) -> Interval {
        self.speed_in
    }
    /// Apex speed range of the goals.
    #[inline]
    pub fn speed_out(&self) -> Interval {
        self.speed_out
    }
    /// Energy range `R_E`, as equivalent height above the virtual surface, m.
    #[inline]
    pub fn energy(&self) -> Interval {
        self.energy
    }
    /// Minimum apex flight height `h_min` above the virtual surface, m.
    #[inline]
    pub fn min_height(&self) -> Real {
        self.min_height
    }
    /// Allowed controls `U`.
    #[inline]
    pub fn controls(&self) -> &ControlBounds {
        &self.controls
    }
    /// Height of the virtual surface `z_v`.
    #[inline]
    pub fn surface_height(&self) -> Real {
        self.surface_height
    }
    /// Allowed liftoff positions `[b + dy_lo, a + dy_hi]`, reached with a shift in `U` from every
    /// touchdown point of the span `[a, b]` (so from every one of `D`); `None` when empty.
    #[inline]
    pub fn liftoff_range(&self) -> Option<Interval> {
        (self.liftoff.lo <= self.liftoff.hi).then_some(self.liftoff)
    }
    /// `true` when `G_f` is the exact feasible goal set (see the module docs).
    #[inline]
    pub fn goal_is_exact(&self) -> bool {
        self.goal_exact
    }
    /// A box holding the domain; `None` when the domain is empty.
    #[inline]
    pub fn domain_box(&self) -> Option<Aabb> {
        self.domain_box
    }
    /// A box holding the feasible goal set; `None` when it is provably empty.
    #[inline]
    pub fn goal_box(&self) -> Option<Aabb> {
        self.goal_box
    }
    /// The touchdown-velocity set of the domain.
    #[inline]
    pub fn touchdowns(&self) -> &TouchdownSet {
        &self.touchdowns
    }

    /// Exact test of `x in D`. The envelope bounds (speed, minimum height, energy) are compared
    /// with a slack of [`BOUND_SLACK`], so that a state given exactly on a bound is held despite
    /// round-off (`0.6 - 0.4 < 0.2`); the touchdown and free-space conditions are exact, the
    /// touchdown on [`Section::touchdown_range`] (kept [`EDGE_MARGIN`] off a flat ground's end),
    /// the descent [`CORNER_MARGIN`] clear of every higher piece.
    pub fn domain_contains(&self, model: &Model, x: &Apex) -> bool {
        if !x.is_finite() || !self.speed_in.contains_with(x.yd, BOUND_SLACK) {
            return false;
        }
        let g = model.gravity();
        let h = x.z - self.surface_height;
        if !(h >= self.min_height - BOUND_SLACK && h >= 0.0) {
            return false;
        }
        let equivalent_height = h + x.yd * x.yd / (2.0 * g);
        if !self.energy.contains_with(equivalent_height, BOUND_SLACK) {
            return false;
        }
        let touchdown_y = x.y + x.yd * (2.0 * h / g).sqrt();
        if !self.section.touchdown_range().contains(touchdown_y) {
            return false;
        }
        model
            .surface()
            .arc_clears(x.y, x.z, x.yd, self.surface_height, g, CORNER_MARGIN)
    }

    /// Exact test of `x in G_f`.
    pub fn goal_contains(&self, model: &Model, x: &Apex) -> bool {
        if !x.is_finite()
            || !self.speed_out.contains_with(x.yd, BOUND_SLACK)
            || self.touchdowns.is_empty()
        {
            return false;
        }
        let params = model.params();
        let Some(liftoff_v) = liftoff_velocity(params, x, self.surface_height) else {
            return false;
        };
        let liftoff_y = liftoff_position(params, x, liftoff_v);
        if !self.liftoff.contains(liftoff_y) {
            return false;
        }
        if !self.velocity_feasible(liftoff_v) {
            return false;
        }
        let surface = model.surface();
        self.stance_shift_is_free(surface, liftoff_y) && self.ascent_is_free(model, x)
    }

    /// The ascent to the goal apex `x` keeps [`CORNER_MARGIN`] from every piece higher than the
    /// virtual surface (`G_f`'s free-space test of the rising arc).
    fn ascent_is_free(&self, model: &Model, x: &Apex) -> bool {
        model.surface().arc_clears(
            x.y,
            x.z,
            -x.yd,
            self.surface_height,
            model.gravity(),
            CORNER_MARGIN,
        )
    }

    /// The part of `x in G_f` that depends on the goal's speed and height only: `yd*` in the
    /// outgoing range and `v' = (yd*, s)` reached from every touchdown velocity of `D` within `U`.
    /// Necessary for `goal_contains`; the position conditions come on top.
    pub fn goal_velocity_contains(&self, model: &Model, yd: Real, z: Real) -> bool {
        if !self.speed_out.contains(yd) || self.touchdowns.is_empty() {
            return false;
        }
        let probe = Apex::new(0.0, z, yd);
        liftoff_velocity(model.params(), &probe, self.surface_height)
            .is_some_and(|v| self.velocity_feasible(v))
    }

    /// The rest of `x in G_f` beside [`Policy::goal_velocity_contains`]: `x` finite, its liftoff
    /// point in the liftoff range, the stance shift and the rising arc free, so that
    /// `goal_contains(x) == goal_velocity_contains(x.yd, x.z) && goal_position_contains(x)`
    /// (except for `yd*` within `BOUND_SLACK` outside the outgoing range, which only
    /// `goal_contains` holds).
    pub fn goal_position_contains(&self, model: &Model, x: &Apex) -> bool {
        if !x.is_finite() {
            return false;
        }
        let params = model.params();
        let Some(liftoff_v) = liftoff_velocity(params, x, self.surface_height) else {
            return false;
        };
        let liftoff_y = liftoff_position(params, x, liftoff_v);
        let surface = model.surface();
        self.liftoff.contains(liftoff_y)
            && self.stance_shift_is_free(surface, liftoff_y)
            && self.ascent_is_free(model, x)
    }

    /// A signed margin of the velocity part of `G_f` at the liftoff velocity `v' = (yd*, s)`:
    /// `>= 0` exactly when `v'` is reached from every touchdown velocity of `D` within `U`
    /// (what [`Policy::goal_velocity_contains`] tests, without the speed range), and 1-Lipschitz
    /// in `v'`, so that `margin(v') < -r` proves the disc of radius `r` about `v'` infeasible:
    /// ```text
    /// margin = min( (min_S |v - c_hi v'| - r_hi |v'|) / (|c_hi| + r_hi),
    ///               (r_lo |v'| - max_S |v - c_lo v'|) / (|c_lo| + r_lo),
    ///               (yd* + t s - max_S (vy - t w)) / sqrt(1 + t^2)  for t = tan th_hi,  ... )
    /// ```
    /// `None` when the touchdown set is empty.
    pub fn goal_velocity_margin(&self, liftoff_v: Vector2) -> Option<Real> {
        let s = &self.touchdowns;
        if s.is_empty() {
            return None;
        }
        let speed = liftoff_v.length();
        let centre = |c: Real| Vector2::new(c * liftoff_v.x, -c * liftoff_v.y);
        let k = self.controls.k;
        let (c_hi, r_hi) = disc(k.hi);
        let mut margin = (s.min_distance(centre(c_hi)) - r_hi * speed) / (c_hi.abs() + r_hi);
        let (c_lo, r_lo) = disc(k.lo);
        margin = margin.min((r_lo * speed - s.max_distance(centre(c_lo))) / (c_lo.abs() + r_lo));
        let theta = self.controls.theta;
        let limit = std::f64::consts::FRAC_PI_2;
        if theta.hi < limit {
            let t = theta.hi.tan();
            let m = liftoff_v.x + t * liftoff_v.y - s.max_linear(Vector2::new(1.0, -t));
            margin = margin.min(m / (1.0 + t * t).sqrt());
        }
        if theta.lo > -limit {
            let t = theta.lo.tan();
            let m = s.min_linear(Vector2::new(1.0, -t)) - liftoff_v.x - t * liftoff_v.y;
            margin = margin.min(m / (1.0 + t * t).sqrt());
        }
        Some(margin)
    }

    /// Some allowed liftoff point can be reached by stance shifts in free space (else `G_f` is
    /// empty: for example forward steps on the last section before a step up, whose `dy >= 0`
    /// pushes the body into the wall). The shortest shift is the easiest: the liftoff point of the
    /// allowed range nearest the section.
    fn some_stance_shift_is_free(&self, model: &Model) -> bool {
        // The liftoff range is the span's whatever the flat ground (the goal box then stays
        // valid under `renumbered`).
        let range = self.liftoff;
        if range.lo > range.hi {
            return false;
        }
        let span = self.section.span();
        let nearest = match span.intersect(&range) {
            Some(both) => both.mid(),
            None if range.lo > span.hi => range.lo,
            None => range.hi,
        };
        self.stance_shift_is_free(model.surface(), nearest)
    }

    /// The stance shifts from every touchdown point of `D` to `liftoff_y` stay in free space.
    ///
    /// Touchdowns of `D` fill the section `[a, b]` except an end where a higher piece stands
    /// (landing at a wall's foot is not free), so the shifts sweep `(a, b)` plus the stretch out to
    /// `liftoff_y`, closed and [`EDGE_MARGIN`] beyond `liftoff_y`: a liftoff point closer than
    /// that to a wall's foot is refused, since the simulator's shift, a rounding error longer,
    /// would enter the wall.
    fn stance_shift_is_free(&self, surface: &Terrain, liftoff_y: Real) -> bool {
        let (a, b) = (self.section.start, self.section.end);
        let (lo, hi) = (liftoff_y - EDGE_MARGIN, liftoff_y + EDGE_MARGIN);
        let (left, left_closed) = if lo < a { (lo, true) } else { (a, false) };
        let (right, right_closed) = if hi > b { (hi, true) } else { (b, false) };
        surface.max_height_between(left, right, left_closed, right_closed) <= self.surface_height
    }

    /// The liftoff velocity `v' = (yd*, s)` is reached from every touchdown velocity of `S` with
    /// `k` and `theta` in `U`.
    fn velocity_feasible(&self, liftoff_v: Vector2) -> bool {
        let s = &self.touchdowns;
        let speed = liftoff_v.length();
        // Disc centres c v' in (vy, w) coordinates: w = -vz.
        let centre = |c: Real| Vector2::new(c * liftoff_v.x, -c * liftoff_v.y);
        let k = self.controls.k;
        let (c_hi, r_hi) = disc(k.hi);
        if s.min_distance(centre(c_hi)) < r_hi * speed {
            return false;
        }
        let (c_lo, r_lo) = disc(k.lo);
        if s.max_distance(centre(c_lo)) > r_lo * speed {
            return false;
        }
        let theta = self.controls.theta;
        let limit = std::f64::consts::FRAC_PI_2;
        // tan(theta) = (vy - yd*) / (s + w): theta <= th_hi <=> vy - t w <= yd* + t s.
        if theta.hi < limit {
            let t = theta.hi.tan();
            if s.max_linear(Vector2::new(1.0, -t)) > liftoff_v.x + t * liftoff_v.y {
                return false;
            }
        }
        if theta.lo > -limit {
            let t = theta.lo.tan();
            if s.min_linear(Vector2::new(1.0, -t)) < liftoff_v.x + t * liftoff_v.y {
                return false;
            }
        }
        true
    }

    /// The deadbeat control from `x` to `goal` over this policy's surface.
    #[inline]
    pub fn control(&self, model: &Model, x: &Apex, goal: &Apex) -> Option<Control> {
        deadbeat(model.params(), x, goal, self.surface_height)
    }

    /// How deep `x` lies inside `D`, in `(0, 0.5]` inside (`<= 0` outside): the smallest slack of
    /// the domain's interval constraints, each normalised by the width of its interval
    /// (speed in `R_V`, equivalent height in `R_E`, flight height over `[h_min, max R_E]`,
    /// touchdown point on [`Section::touchdown_range`]).
    pub fn domain_depth(&self, model: &Model, x: &Apex) -> Real {
        let g = model.gravity();
        let h = x.z - self.surface_height;
        if h < 0.0 {
            return h;
        }
        let touchdown_y = x.y + x.yd * (2.0 * h / g).sqrt();
        let equivalent_height = h + x.yd * x.yd / (2.0 * g);
        let heights = Interval::new(self.min_height, self.energy.hi.max(self.min_height));
        let mut depth = self
            .energy
            .normalised_depth(equivalent_height)
            .min(heights.normalised_depth(h).min(0.5))
            .min(self.section.touchdown_range().normalised_depth(touchdown_y));
        // A zero-width speed range (never generated) would make every depth 0.
        if self.speed_in.width() > 0.0 {
            depth = depth.min(self.speed_in.normalised_depth(x.yd));
        }
        depth
    }

    /// How safely `x` (a state of `D`) hands over to this policy, in `(0, 0.5]`: the smaller of
    /// [`Policy::domain_depth`] and the touchdown point's distance to the ends of its flat ground
    /// (the walls and holes around it) over four section lengths. A miss across a section edge
    /// inside the same flat ground lands on a neighbouring section, which other policies cover;
    /// a miss across the end of the flat ground hits a wall or falls into a hole.
    pub fn safety_depth(&self, model: &Model, x: &Apex) -> Real {
        let g = model.gravity();
        let h = x.z - self.surface_height;
        if h < 0.0 {
            return h;
        }
        let touchdown_y = x.y + x.yd * (2.0 * h / g).sqrt();
        let ground = self.section.ground;
        let landing = (touchdown_y - ground.lo).min(ground.hi - touchdown_y)
            / (4.0 * self.section.span().width());
        self.domain_depth(model, x).min(landing).min(0.5)
    }

    /// A state drawn uniformly from `D` by rejection in its box; `None` after `tries` misses.
    pub fn sample_domain<R: Rng + ?Sized>(
        &self,
        model: &Model,
        rng: &mut R,
        tries: usize,
    ) -> Option<Apex> {
        let b = self.domain_box?;
        (0..tries)
            .map(|_| b.at([rng.random(), rng.random(), rng.random()]))
            .find(|x| self.domain_contains(model, x))
    }

    /// A goal drawn uniformly from `G_f` by rejection in its box; `None` after `tries` misses.
    pub fn sample_goal<R: Rng + ?Sized>(
        &self,
        model: &Model,
        rng: &mut R,
        tries: usize,
    ) -> Option<Apex> {
        let b = self.goal_box?;
        (0..tries)
            .map(|_| b.at([rng.random(), rng.random(), rng.random()]))
            .find(|x| self.goal_contains(model, x))
    }

    fn compute_domain_box(&self, g: Real) -> Option<Aabb> {
        let vy = self.touchdowns.speed_range()?;
        let w = self.touchdowns.downward_speed_range()?;
        // y = y_td - vy w / g with y_td in the touchdown range, inside the span (the box is
        // taken over the span so that it does not depend on the flat ground: see `renumbered`); vy w over S lies in the product of the two ranges.
        let products = [vy.lo * w.lo, vy.lo * w.hi, vy.hi * w.lo, vy.hi * w.hi];
        let (p_lo, p_hi) = min_max(&products);
        // Grown by a few BOUND_SLACK so that the states `domain_contains` admits on a bound
        // (and round-off in the box's own formulas) stay inside.
        let m = 10.0 * BOUND_SLACK;
        Some(Aabb {
            y: Interval::new(
                self.section.start - p_hi / g - m,
                self.section.end - p_lo / g + m,
            ),
            z: Interval::new(
                self.surface_height + w.lo * w.lo / (2.0 * g) - m,
                self.surface_height + w.hi * w.hi / (2.0 * g) + m,
            ),
            yd: Interval::new(vy.lo - m, vy.hi + m),
        })
    }

    /// A box holding `G_f`, from necessary conditions only: `|v'| <= max(1, k_hi) min |v|` and
    /// `|v'| >= min(1, k_lo) max |v|` (the tangential part is kept, the normal part scaled by k).
    fn compute_goal_box(&self, g: Real) -> Option<Aabb> {
        let norms = self.touchdowns.norm_range()?;
        let liftoff = self.liftoff_range()?;
        let k = self.controls.k;
        let out = self.speed_out;
        let out_max2 = out.lo.abs().max(out.hi.abs()).powi(2);
        let s_hi = k.hi.max(1.0) * norms.lo;
        let s_lo = ((k.lo.min(1.0) * norms.hi).powi(2) - out_max2)
            .max(0.0)
            .sqrt();
        if s_lo > s_hi {
            return None;
        }
        let products = [out.lo * s_lo, out.lo * s_hi, out.hi * s_lo, out.hi * s_hi];
        let (p_lo, p_hi) = min_max(&products);
        Some(Aabb {
            y: Interval::new(liftoff.lo + p_lo / g, liftoff.hi + p_hi / g),
            z: Interval::new(
                self.surface_height + s_lo * s_lo / (2.0 * g),
                self.surface_height + s_hi * s_hi / (2.0 * g),
            ),
            yd: out,
        })
    }

    /// Whether the descent check removes touchdown velocities from `S` (then `G_f` is computed
    /// over a superset of the domain's velocities). Checked on a grid of `S` with the touchdown
    /// at the section end that gives the descent the most room.
    fn descent_cuts_touchdowns(&self, model: &Model) -> bool {
        let (Some(vy), Some(w)) = (
            self.touchdowns.speed_range(),
            self.touchdowns.downward_speed_range(),
        ) else {
            return false;
        };
        let g = model.gravity();
        // Every descent of the grid below lies over `[end - P / g, end]` (forward) or
        // `[start, start - p / g]` (backward), `P` and `p` the extremes of `vy w` over `S`: when no
        // piece of the surface near those stretches (a margin far above round-off) is higher than
        // the policy's surface, every arc of the grid is free and the scan would find none cut.
        let products = [vy.lo * w.lo, vy.lo * w.hi, vy.hi * w.lo, vy.hi * w.hi];
        let (p_lo, p_hi) = min_max(&products);
        let margin = 1e-6;
        let surface = model.surface();
        let mut blocked = false;
        if vy.hi > 0.0 {
            let lo = self.section.end - p_hi.max(0.0) / g - margin;
            blocked |= surface.max_height_between(lo, self.section.end + margin, true, true)
                > self.surface_height;
        }
        if vy.lo < 0.0 {
            let hi = self.section.start - p_lo.min(0.0) / g + margin;
            blocked |= surface.max_height_between(self.section.start - margin, hi, true, true)
                > self.surface_height;
        }
        if !blocked {
            return false;
        }
        // The descents stay within this stretch: search its pieces only (the same answers).
        let window = surface.window(
            (self.section.end - p_hi.max(0.0) / g).min(self.section.start) - margin,
            (self.section.start - p_lo.min(0.0) / g).max(self.section.end) + margin,
        );
        const N: usize = 48;
        for i in 0..=N {
            for j in 0..=N {
                let v = Vector2::new(
                    vy.lerp(i as Real / N as Real),
                    w.lerp(j as Real / N as Real),
                );
                if !self.touchdowns.contains(v) || v.x == 0.0 {
                    continue;
                }
                let touchdown_y = if v.x > 0.0 {
                    self.section.end
                } else {
                    self.section.start
                };
                let t_fall = v.y / g;
                let apex_y = touchdown_y - v.x * t_fall;
                let apex_z = self.surface_height + v.y * v.y / (2.0 * g);
                if !window.arc_clears(apex_y, apex_z, v.x, self.surface_height, g, CORNER_MARGIN) {
                    return true;
                }
            }
        }
        false
    }
}

/// A policy's name: `s<section>.<kind>.e<level>`.
fn policy_name(section: usize, kind: Kind, level: usize) -> String {
    format!("s{section}.{}.e{level}", kind.name())
}

/// The liftoff points reached with a stance shift `dy` in `U` from every touchdown point of the
/// section's span `[a, b]`: `[b + dy_lo, a + dy_hi]`. Over the touchdown range `[a', b']`
/// ([`Section::touchdown_range`]) it would be up to `EDGE_MARGIN` longer where the flat ground
/// ends; over the span it does not depend on the flat ground, so a map change beside the section
/// leaves its goal side (and its outgoing edges) as they were.
fn liftoff_range_of(section: &Section, controls: &ControlBounds) -> Interval {
    Interval::new(section.end + controls.dy.lo, section.start + controls.dy.hi)
}

/// Centre factor and radius factor of the disc for the gain bound `k_b`:
/// `c = (k_b - 1) / (2 k_b)`, `r = sqrt(c^2 + 1 / k_b)`.
#[inline]
fn disc(k_bound: Real) -> (Real, Real) {
    let c = (k_bound - 1.0) / (2.0 * k_bound);
    (c, (c * c + 1.0 / k_bound).sqrt())
}

fn min_max(values: &[Real]) -> (Real, Real) {
    values
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// The apex reached by the hopper's model from `x` under `u` over the policy's surface.
pub fn model_step(params: &Params, policy: &Policy, x: &Apex, u: &Control) -> Option<Apex> {
    hop_dynamics::return_map(params, x, u, policy.surface_height())
}
