//! The SLIP gait controller: the executive's choice of policy and goal apex, realised by a SLIP.
//!
//! [`SlipGait`] wraps any [`Controller`] that names a goal apex `G_s` and the virtual surface of
//! the section it aims at (the [`Executive`](crate::Executive) does). At every measured apex `X~`
//! it takes the inner controller's command, starts from the ball's control through the
//! correspondences (`hop_slip::from_ball`) and solves the SLIP deadbeat
//! `F_slip(X~, u) = G_s` over flat ground at the section's height (`z_v - l0`) within the SLIP
//! limits; the command then carries the SLIP control with the solve's residual and iterations.
//! The policy choice is the inner controller's, unchanged: the ball's domains still decide.
//!
//! The gait's map: with [`SlipGait::with_terrain`] (the pipeline passes the **sensed** map, never
//! the actual terrain, which the controller cannot know) a control is judged by [`sensed_hop`]:
//! the simulator's bounce over that map (the foot's descent must end on a ground top, the leg
//! and the foot's ascent must clear the steps), so a control whose foot would land in a hole or
//! on a wall's face is no candidate. Without a terrain, flat ground at the section's height.
//!
//! When `G_s` is out of the SLIP's reach (on the gait's map), what the reactive loop needs is
//! that the next apex lies in the domain of a later instance of the plan ([`HandOver`]). A search
//! over the controls (a grid over the limits, then a compass search) minimises the miss of `G_s`
//! subject to `depth(X') >= margin` ([`SlipGait::HAND_OVER_MARGIN`], 0 from a goal instance,
//! whose goal is the plan's), where the depth is the smallest hand-over depth over the ground
//! as mapped and moved by `-b` and `+b` ([`SlipGait::GROUND_BAND`]: the hand-over must survive a
//! ground that is not where the map says) and, with an actuation band
//! ([`SlipGait::with_actuation_band`]), over the control off by the actuator's error; failing
//! that it takes the deepest such hand-over
//! found, failing that the smallest miss of a control that hops on the gait's map, and failing
//! that the deadbeat's control.
//!
//! Recovery hops (on by default, [`SlipGait::with_recovery`]): where the method would end, at an
//! apex no domain holds, a search over the whole control limits for a next apex in a domain of
//! the plan ([`HandOver::selected_at`]) under every perturbation: a depth of at least
//! [`SlipGait::HAND_OVER_MARGIN`] first, then the lowest priority, then the deepest. The same
//! search replaces the hand-over search's choice (never an exact deadbeat) when nothing handed
//! over under every perturbation (the ground band, and the actuation band of
//! [`SlipGait::with_actuation_band`]) and either that choice is at risk (its next apex, as
//! mapped, is in no domain, or its hop fails on the gait's map under a perturbation) or the
//! recovery, with the margin, lands at a lower priority than the running instance's.

use hop_dynamics::{Apex, Params, Real, Vector2, Vector3};
use hop_sim::{Command, Controller, FnController, Observation, SlipCommand};
use hop_slip::{DeadbeatOptions, DeadbeatSolution, SlipControl, SlipParams, apex_map};
use hop_terrain::{ContactKind, Terrain};

use crate::{Executive, PlanView};

/// Where a next apex hands over to: the depth of the best later domain holding it.
pub trait HandOver {
    /// The safety depth (`<= 0.5`) of the deepest domain of an instance after `from` holding
    /// `x`; `None` when none holds it (or the controller knows no domains).
    fn hand_over_depth(&self, from: usize, x: &Apex) -> Option<Real>;

    /// `true` when `from` is a goal instance: its next apex only has to stay in a goal domain
    /// (any depth), the miss of the goal is what counts.
    fn is_goal_instance(&self, _from: usize) -> bool {
        false
    }

    /// Where a recovery hop's next apex `x` would land in the plan: the priority of the instance
    /// the controller would select at `x` and the safety depth of `x` in its domain; `None` when
    /// no domain holds `x` (the default: no recovery).
    fn selected_at(&self, _x: &Apex) -> Option<(Real, Real)> {
        None
    }

    /// The priority of `id`'s instance (`None` when it has none, the default).
    fn priority(&self, _id: usize) -> Option<Real> {
        None
    }

    /// The terrain the gait should judge hops over, when the controller keeps its own (a mapping
    /// executive's current map): it takes the place of [`SlipGait::with_terrain`]'s. `None` (the
    /// default): the gait's own.
    fn gait_terrain(&self) -> Option<&Terrain> {
        None
    }
}

impl HandOver for PlanView<'_> {
    fn hand_over_depth(&self, from: usize, x: &Apex) -> Option<Real> {
        PlanView::hand_over_depth(self, from, x)
    }

    fn is_goal_instance(&self, from: usize) -> bool {
        PlanView::is_goal_instance(self, from)
    }

    fn selected_at(&self, x: &Apex) -> Option<(Real, Real)> {
        PlanView::selected_at(self, x)
    }

    fn priority(&self, id: usize) -> Option<Real> {
        self.plan.instance(id).map(|i| i.priority)
    }
}

impl HandOver for Executive<'_> {
    fn hand_over_depth(&self, from: usize, x: &Apex) -> Option<Real> {
        self.view().hand_over_depth(from, x)
    }

    fn is_goal_instance(&self, from: usize) -> bool {
        self.view().is_goal_instance(from)
    }

    fn selected_at(&self, x: &Apex) -> Option<(Real, Real)> {
        self.view().selected_at(x)
    }

    fn priority(&self, id: usize) -> Option<Real> {
        HandOver::priority(&self.view(), id)
    }
}

impl<F> HandOver for FnController<F> {
    fn hand_over_depth(&self, _from: usize, _x: &Apex) -> Option<Real> {
        None
    }
}

/// Clearance of the foot over the ground at the start of the ascent, m (as in the simulator).
const ASCENT_CLEARANCE: Real = 1e-9;

/// The SLIP hop from `apex` with the control `u` over the terrain `terrain` as the gait controller
/// sees it (the sensed map, no wind): the simulator's bounce in closed-form flights.
///
/// The leg swung to `phi` at the apex must be in free space; the foot's descent
/// (`Terrain::first_contact` of the foot's arc) must end on the top of a ground piece, whose
/// height is the stance's ground; the leg segment stays free during the stance
/// (`Terrain::segment_is_free`); the foot, at its liftoff offset from the body, clears the
/// terrain during the ascent (`Terrain::arc_is_free`). `None` when any of these fails or the
/// stance fails. Where the foot lands on ground at height `h`, the result is bit for bit
/// [`hop_slip::apex_map`] over flat ground at `h`.
pub fn sensed_hop(
    params: &Params,
    slip: &SlipParams,
    terrain: &Terrain,
    apex: &Apex,
    u: &SlipControl,
) -> Option<Apex> {
    let l0 = params.leg_length();
    let g = params.gravity();
    let (s, c) = u.touchdown_angle.sin_cos();
    let body = Vector2::new(apex.y, apex.z);
    let foot_at_apex = body + Vector2::new(l0 * s, -l0 * c);
    if !(terrain.is_free(foot_at_apex.x, foot_at_apex.y)
        && terrain.segment_is_free(foot_at_apex, body))
    {
        return None;
    }
    let contact = terrain.first_contact(foot_at_apex.x, foot_at_apex.y, apex.yd, g);
    let ContactKind::Ground(piece) = contact.kind else {
        return None;
    };
    let ground = terrain.pieces().get(piece)?.height;
    let td = hop_slip::map::touchdown(params, apex, u.touchdown_angle, ground)?;
    let free = |f: Vector2, b: Vector2| terrain.segment_is_free(f, b);
    let stance = hop_slip::stance::integrate(params, slip, u, td.foot, td.velocity, &free, false);
    if stance.failure.is_some() {
        return None;
    }
    let liftoff = stance.end_body();
    let velocity = stance.end_velocity();
    let next = hop_slip::map::apex_after(params, liftoff, velocity)?;
    // The foot's ascent: its apex, flown backwards down to the liftoff foot, over the terrain
    // lowered by the clearance (so that the liftoff point itself is free).
    let offset = td.foot - liftoff;
    let lowered = terrain.shifted(0.0, -ASCENT_CLEARANCE);
    lowered
        .arc_is_free(
            next.y + offset.x,
            next.z + offset.y,
            -velocity.x,
            td.foot.y,
            g,
        )
        .then_some(next)
}

/// A candidate control with its next apex (over the ground as mapped), miss of `G_s` and
/// hand-over depth (the smallest over the ground band).
#[derive(Debug, Clone, Copy)]
struct Candidate {
    x: Vector3,
    apex: Apex,
    miss: Real,
    depth: Option<Real>,
}

impl Candidate {
    /// `true` when `self` is better than `other` with the margin `margin`: a hand-over with the
    /// margin (over the whole ground band) beats none, then the smaller miss; without the margin,
    /// the deeper worst-case hand-over; without any, the smaller miss.
    fn better(&self, other: &Candidate, margin: Real) -> bool {
        let ok = |c: &Candidate| c.depth.is_some_and(|d| d >= margin);
        match (ok(self), ok(other)) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => self.miss < other.miss,
            (false, false) => match (self.depth, other.depth) {
                (Some(a), Some(b)) => a > b,
                (Some(_), None) => true,
                (None, Some(_)) => false,
                (None, None) => self.miss < other.miss,
            },
        }
    }
}

/// The SLIP gait controller around an inner (ball) controller.
#[derive(Debug)]
pub struct SlipGait<C> {
    inner: C,
    params: Params,
    slip: SlipParams,
    options: DeadbeatOptions,
    terrain: Option<Terrain>,
    ground_band: Real,
    actuation_band: ActuationBand,
    recovery: bool,
    recoveries: usize,
    solves: Vec<DeadbeatSolution>,
}

impl<C> SlipGait<C> {
    /// Smallest safety depth of the next domain the search accepts without preferring depth.
    pub const HAND_OVER_MARGIN: Real = 0.2;

    /// Largest relative stiffness band of [`Self::with_actuation_band`].
    pub const MAX_STIFFNESS_BAND: Real = 0.5;

    /// Default ground band, m: a hand-over must hold with the ground under the next touchdown
    /// up to this much lower or higher than mapped ([`Self::with_ground_band`]).
    pub const GROUND_BAND: Real = 0.1;

    /// Wraps `inner` for the SLIP `slip` on the hopper `params`.
    pub fn new(inner: C, params: Params, slip: SlipParams) -> Self {
        Self {
            inner,
            params,
            slip,
            options: DeadbeatOptions::default(),
            terrain: None,
            ground_band: Self::GROUND_BAND,
            actuation_band: ActuationBand::default(),
            recovery: true,
            recoveries: 0,
            solves: Vec::new(),
        }
    }

    /// The gait's map sees `terrain` (the sensed map, never the actual terrain): candidate
    /// controls are judged by [`sensed_hop`] over it instead of flat ground at the section's
    /// height, so a foot that would land in a hole, on a wall's face or off its ground piece,
    /// or a leg or foot that would meet a step, rules a control out.
    pub fn with_terrain(mut self, terrain: Terrain) -> Self {
        self.terrain = Some(terrain);
        self
    }

    /// A hand-over must hold with the ground moved by up to `band` metres either way (the
    /// smallest depth over the ground as mapped, `-band` and `+band`; default
    /// [`Self::GROUND_BAND`]); 0 checks the ground as mapped only. Non-finite or negative values
    /// are taken as 0.
    pub fn with_ground_band(mut self, band: Real) -> Self {
        self.ground_band = if band.is_finite() && band > 0.0 {
            band
        } else {
            0.0
        };
        self
    }

    /// A hand-over must also hold with the control off by the actuator's error (default none):
    /// the touchdown angle moved by `-angle` and `+angle` radians, and the stiffnesses moved
    /// apart by the relative `stiffness` both ways (`K_c (1 + e), K_d (1 - e)` for `e = -s, +s`,
    /// the energy's worst cases), each with the ground as mapped. The depth is the smallest over
    /// these and the ground band, and a hop that fails under any of them puts the chosen control
    /// at risk. Non-finite or negative values are taken as 0, a stiffness band above
    /// [`Self::MAX_STIFFNESS_BAND`] as that (a stiffness must stay positive).
    pub fn with_actuation_band(mut self, angle: Real, stiffness: Real) -> Self {
        let clean = |v: Real| if v.is_finite() && v > 0.0 { v } else { 0.0 };
        self.actuation_band = ActuationBand {
            angle: clean(angle),
            stiffness: clean(stiffness).min(Self::MAX_STIFFNESS_BAND),
        };
        self
    }

    /// Recovery hops on (the default) or off: at an apex no domain holds, a hop whose next apex
    /// lies in a domain of the plan (module doc), instead of ending the run without a policy.
    pub fn with_recovery(mut self, on: bool) -> Self {
        self.recovery = on;
        self
    }

    /// Recovery hops made.
    pub fn recoveries(&self) -> usize {
        self.recoveries
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// The wrapped controller, the gait dropped.
    pub fn into_inner(self) -> C {
        self.inner
    }

    /// Every deadbeat solve made, in order.
    pub fn solves(&self) -> &[DeadbeatSolution] {
        &self.solves
    }
}

impl<C: HandOver> SlipGait<C> {
    /// The hand-over margin from `from`: [`Self::HAND_OVER_MARGIN`], 0 from a goal instance.
    fn margin(&self, from: usize) -> Real {
        if self.inner.is_goal_instance(from) {
            0.0
        } else {
            Self::HAND_OVER_MARGIN
        }
    }

    /// The gait's map: the inner controller's ([`HandOver::gait_terrain`]), else the one given
    /// ([`SlipGait::with_terrain`]), else none (flat ground).
    fn map(&self) -> Option<&Terrain> {
        self.inner.gait_terrain().or(self.terrain.as_ref())
    }

    /// The next apex from `measured` with `u` as the gait sees it: over the sensed terrain when
    /// it has one ([`sensed_hop`]), else over flat ground at `ground`.
    fn gait_map(&self, measured: &Apex, u: &SlipControl, ground: Real) -> Option<Apex> {
        self.gait_map_moved(measured, u, ground, 0.0)
    }

    /// [`Self::gait_map`] with the ground (the sensed terrain, or the flat ground) moved by `dz`.
    fn gait_map_moved(
        &self,
        measured: &Apex,
        u: &SlipControl,
        ground: Real,
        dz: Real,
    ) -> Option<Apex> {
        match self.map() {
            Some(t) if dz == 0.0 => sensed_hop(&self.params, &self.slip, t, measured, u),
            Some(t) => sensed_hop(&self.params, &self.slip, &t.shifted(0.0, dz), measured, u),
            None => apex_map(&self.params, &self.slip, measured, u, ground + dz),
        }
    }

    /// The perturbations a hand-over must survive besides the world as mapped: the ground band
    /// both ways, then the actuation band's angle and stiffness both ways (each only when its
    /// band is positive).
    fn perturbations(&self) -> impl Iterator<Item = Perturbation> + use<C> {
        let both = |band: Real, f: fn(Real) -> Perturbation| {
            (band > 0.0)
                .then(|| [f(-band), f(band)])
                .into_iter()
                .flatten()
        };
        let ActuationBand { angle, stiffness } = self.actuation_band;
        both(self.ground_band, Perturbation::Ground)
            .chain(both(angle, Perturbation::Angle))
            .chain(both(stiffness, Perturbation::Stiffness))
    }

    /// [`Self::gait_map_moved`] of the control `u` under `perturbation`.
    fn gait_map_perturbed(
        &self,
        measured: &Apex,
        u: &SlipControl,
        ground: Real,
        perturbation: Perturbation,
    ) -> Option<Apex> {
        let mut v = *u;
        let dz = match perturbation {
            Perturbation::Ground(dz) => dz,
            Perturbation::Angle(dphi) => {
                v.touchdown_angle += dphi;
                0.0
            }
            Perturbation::Stiffness(e) => {
                v.compression *= 1.0 + e;
                v.decompression *= 1.0 - e;
                0.0
            }
        };
        self.gait_map_moved(measured, &v, ground, dz)
    }

    /// The hand-over depth of the control `u` whose next apex is `apex` (over the ground as
    /// mapped): the smallest depth over that hop and every perturbation of
    /// [`Self::perturbations`] (the ground band, the actuation band; `None` when any of these
    /// hops hands over to no later domain).
    fn depth(
        &self,
        measured: &Apex,
        u: &SlipControl,
        ground: Real,
        from: usize,
        apex: &Apex,
    ) -> Option<Real> {
        let depth = self.inner.hand_over_depth(from, apex)?;
        self.perturbations().try_fold(depth, |acc, p| {
            let moved = self.gait_map_perturbed(measured, u, ground, p)?;
            Some(acc.min(self.inner.hand_over_depth(from, &moved)?))
        })
    }

    fn candidate(
        &self,
        measured: &Apex,
        goal: &Apex,
        ground: Real,
        from: usize,
        x: Vector3,
    ) -> Option<Candidate> {
        let u = control_at(x);
        let apex = self.gait_map(measured, &u, ground)?;
        let miss = apex.max_abs_diff(goal);
        if !miss.is_finite() {
            return None;
        }
        let depth = self.depth(measured, &u, ground, from, &apex);
        Some(Candidate {
            x,
            apex,
            miss,
            depth,
        })
    }

    /// The recovery hop at `measured`, which no domain holds (module doc); `None` when recovery
    /// is off or no control found takes the next apex into a domain.
    fn recover(&mut self, measured: &Apex) -> Option<Command> {
        if !self.recovery {
            return None;
        }
        let found = self.recovery_search(measured)?;
        let control = self.slip.clamp(&control_at(found.x));
        tracing::info!(
            ?measured,
            next = ?found.apex,
            priority = found.priority,
            depth = found.depth,
            "SLIP recovery hop"
        );
        self.recoveries += 1;
        // No goal point: no residual.
        Some(Command {
            slip: Some(SlipCommand {
                control,
                residual: Real::NAN,
                iterations: 0,
                recovery: true,
            }),
            ..Command::slip(control)
        })
    }

    /// The search for a control whose next apex hands over (module doc), from the deadbeat's
    /// best `start`; `None` when no control found hands over at all.
    fn hand_over_search(
        &self,
        measured: &Apex,
        goal: &Apex,
        ground: Real,
        from: usize,
        start: Candidate,
    ) -> Option<Candidate> {
        let margin = self.margin(from);
        let a = self.slip.limits.touchdown_angle;
        // Touchdown angle around the deadbeat's.
        let phi = ((start.x.x - 0.3).max(a.lo), (start.x.x + 0.3).min(a.hi));
        self.grid_and_compass(
            phi,
            13,
            Some(start),
            |x| self.candidate(measured, goal, ground, from, x),
            |new, old| new.better(old, margin),
            |c| c.depth.is_some() || c.miss.is_finite(),
            |c| c.x,
        )
    }

    /// The chosen control of `solution` would end the run: its next apex, as mapped, lies in no
    /// domain (or its hop fails on the gait's map), or its hop fails with the ground moved by
    /// the band (a foot in a hole, off the map, on a wall's face).
    fn at_risk(&self, measured: &Apex, solution: &DeadbeatSolution, ground: Real) -> bool {
        !solution.residual.is_finite()
            || solution
                .apex
                .is_none_or(|a| self.inner.selected_at(&a).is_none())
            || self.perturbations().any(|p| {
                self.gait_map_perturbed(measured, &solution.control, ground, p)
                    .is_none()
            })
    }

    /// The recovery search (module doc): the control whose next apex, over the ground as mapped
    /// and under every perturbation (the ground band, the actuation band), lies in a domain of
    /// the plan at least
    /// [`Self::HAND_OVER_MARGIN`] deep, at the lowest priority (nearest the goal); failing that
    /// the deepest such apex. `None` without a gait map or when no control found reaches a domain.
    fn recovery_search(&self, measured: &Apex) -> Option<Recovery> {
        self.map()?;
        let a = self.slip.limits.touchdown_angle;
        self.grid_and_compass(
            (a.lo, a.hi),
            25,
            None,
            |x| self.recovery_candidate(measured, x),
            |new, old| new.better(old, Self::HAND_OVER_MARGIN),
            |_| true,
            |r| r.x,
        )
    }

    /// A recovery candidate: the worst priority and depth over the hop as mapped and every
    /// perturbation of where the control `x` (`phi`, `ln K_c`, `ln K_d`) takes the next apex;
    /// `None` when any of these apexes is in no domain or a hop fails on the gait's map.
    fn recovery_candidate(&self, measured: &Apex, x: Vector3) -> Option<Recovery> {
        let u = control_at(x);
        let apex = self.gait_map(measured, &u, 0.0)?;
        let (mut priority, mut depth) = self.inner.selected_at(&apex)?;
        for perturbation in self.perturbations() {
            let moved = self.gait_map_perturbed(measured, &u, 0.0, perturbation)?;
            let (p, d) = self.inner.selected_at(&moved)?;
            priority = priority.max(p);
            depth = depth.min(d);
        }
        Some(Recovery {
            x,
            apex,
            priority,
            depth,
        })
    }

    /// A search over the SLIP controls `(phi, ln K_c, ln K_d)`: a grid of `phi_count` touchdown
    /// angles over `phi` by 5 by 5 stiffnesses over their limits, then a compass search around the
    /// best grid point, halving the step six times. `better(new, old)` orders the candidates that
    /// `eval` gives, `start` is the one to beat, and the search gives up (`None`) when the best
    /// after the grid is not `viable`.
    #[allow(clippy::too_many_arguments)]
    fn grid_and_compass<T: Copy>(
        &self,
        phi: (Real, Real),
        phi_count: usize,
        start: Option<T>,
        eval: impl Fn(Vector3) -> Option<T>,
        better: impl Fn(&T, &T) -> bool,
        viable: impl Fn(&T) -> bool,
        at: impl Fn(&T) -> Vector3,
    ) -> Option<T> {
        let k = self.slip.limits.stiffness;
        let lo = Vector3::new(self.slip.limits.touchdown_angle.lo, k.lo.ln(), k.lo.ln());
        let hi = Vector3::new(self.slip.limits.touchdown_angle.hi, k.hi.ln(), k.hi.ln());
        const K: usize = 5;
        debug_assert!(phi_count >= 2, "a grid of at least two touchdown angles");
        let (phi_lo, phi_hi) = phi;
        let mut best = start;
        for i in 0..phi_count {
            let phi = phi_lo + (phi_hi - phi_lo) * i as Real / (phi_count - 1) as Real;
            for c in 0..K {
                for d in 0..K {
                    let kc = lo.y + (hi.y - lo.y) * c as Real / (K - 1) as Real;
                    let kd = lo.z + (hi.z - lo.z) * d as Real / (K - 1) as Real;
                    if let Some(cand) = eval(Vector3::new(phi, kc, kd))
                        && best.as_ref().is_none_or(|b| better(&cand, b))
                    {
                        best = Some(cand);
                    }
                }
            }
        }
        let mut best = best.filter(&viable)?;
        let mut step = Vector3::new(
            (phi_hi - phi_lo) / (phi_count - 1) as Real,
            (hi.y - lo.y) / (K - 1) as Real,
            (hi.z - lo.z) / (K - 1) as Real,
        ) * 0.5;
        for _ in 0..6 {
            let mut improved = true;
            while improved {
                improved = false;
                for axis in 0..3 {
                    for sign in [-1.0, 1.0] {
                        let mut x = at(&best);
                        x[axis] += sign * step[axis];
                        if let Some(cand) = eval(x.clamp(lo, hi))
                            && better(&cand, &best)
                        {
                            best = cand;
                            improved = true;
                        }
                    }
                }
            }
            step *= 0.5;
        }
        Some(best)
    }
}

/// The SLIP control at the search's point `x = (phi, ln K_c, ln K_d)`.
fn control_at(x: Vector3) -> SlipControl {
    SlipControl::new(x.x, x.y.exp(), x.z.exp())
}

/// The actuator's error a hand-over must survive ([`SlipGait::with_actuation_band`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct ActuationBand {
    /// Touchdown angle, rad.
    angle: Real,
    /// Relative stiffness.
    stiffness: Real,
}

/// One way the world or the actuator may differ from the gait's map and command.
#[derive(Debug, Clone, Copy)]
enum Perturbation {
    /// The ground moved by this much, m.
    Ground(Real),
    /// The touchdown angle moved by this much, rad.
    Angle(Real),
    /// `K_c (1 + e)` and `K_d (1 - e)`.
    Stiffness(Real),
}

/// A recovery candidate: a control, its next apex over the ground as mapped, and the worst
/// priority and safety depth, over the hop as mapped and every perturbation, of the domains its
/// next apexes land in.
#[derive(Debug, Clone, Copy)]
struct Recovery {
    x: Vector3,
    apex: Apex,
    priority: Real,
    depth: Real,
}

impl Recovery {
    /// `true` when `self` is better than `other`: a depth of at least `margin` beats a smaller
    /// one; between two with the margin, the lower priority (nearer the goal), then the deeper;
    /// between two without, the deeper.
    fn better(&self, other: &Recovery, margin: Real) -> bool {
        match (self.depth >= margin, other.depth >= margin) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => {
                self.priority < other.priority
                    || (self.priority == other.priority && self.depth > other.depth)
            }
            (false, false) => self.depth > other.depth,
        }
    }
}

impl<C: Controller + HandOver> Controller for SlipGait<C> {
    /// What was sensed goes to the inner controller (a mapping executive updates its map).
    fn observe(&mut self, observation: &Observation) {
        self.inner.observe(observation);
    }

    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        let Some(mut command) = self.inner.decide(measured) else {
            return self.recover(measured);
        };
        let (Some(goal), Some(surface)) = (command.goal, command.surface) else {
            return Some(command);
        };
        let ground = surface - self.params.leg_length();
        let start = hop_slip::from_ball(&self.params, &self.slip, measured, &command.control);
        let mut recovery = false;
        let mut solution = hop_slip::solve(
            &self.params,
            &self.slip,
            measured,
            &goal,
            ground,
            &start,
            &self.options,
        );
        tracing::debug!(
            residual = solution.residual,
            iterations = solution.iterations,
            "SLIP deadbeat"
        );
        if let (Some(from), Some(flat)) = (command.policy, solution.apex) {
            let u = solution.control;
            let x = Vector3::new(u.touchdown_angle, u.compression.ln(), u.decompression.ln());
            // The deadbeat's control as the gait's map sees it (over the sensed terrain the
            // foot may land elsewhere, or the hop fail: then it is no hand-over at all).
            let deadbeat = match self.map() {
                None => Candidate {
                    x,
                    apex: flat,
                    miss: solution.residual,
                    depth: self.depth(measured, &u, ground, from, &flat),
                },
                Some(_) => match self.gait_map(measured, &u, ground) {
                    Some(apex) => Candidate {
                        x,
                        apex,
                        miss: apex.max_abs_diff(&goal),
                        depth: self.depth(measured, &u, ground, from, &apex),
                    },
                    None => Candidate {
                        x,
                        apex: flat,
                        miss: Real::INFINITY,
                        depth: None,
                    },
                },
            };
            solution.apex = deadbeat.miss.is_finite().then_some(deadbeat.apex);
            solution.residual = deadbeat.miss;
            let mut hand_over = deadbeat.depth;
            // An exact deadbeat (to `G_s`, on the gait's map) is kept as it is.
            let searched = deadbeat.miss > self.options.tolerance;
            if searched
                && let Some(best) = self.hand_over_search(measured, &goal, ground, from, deadbeat)
            {
                solution.control = self.slip.clamp(&control_at(best.x));
                solution.apex = Some(best.apex);
                solution.residual = best.miss;
                hand_over = best.depth;
            }
            // No control of the hand-over search hands over under every perturbation (the
            // ground band, the actuation band): a recovery hop (into a domain under every
            // perturbation) when it makes progress along the plan, or whatever its priority
            // when the chosen control is at risk: its next apex, as mapped, lies in no domain,
            // or its hop fails on the gait's map under a perturbation (a foot in a hole, off the
            // map, on a wall's face).
            if self.recovery && searched && hand_over.is_none() {
                let at_risk = self.at_risk(measured, &solution, ground);
                let current = self.inner.priority(from);
                if let Some(found) = self.recovery_search(measured).filter(|r| {
                    at_risk
                        || (r.depth >= Self::HAND_OVER_MARGIN
                            && current.is_some_and(|p| r.priority < p))
                }) {
                    self.recoveries += 1;
                    solution.control = self.slip.clamp(&control_at(found.x));
                    solution.apex = Some(found.apex);
                    solution.residual = found.apex.max_abs_diff(&goal);
                    recovery = true;
                }
            }
        }
        self.solves.push(solution);
        command.slip = Some(SlipCommand {
            control: solution.control,
            residual: solution.residual,
            iterations: solution.iterations,
            recovery,
        });
        Some(command)
    }
}

/// The SLIP open-loop baseline: replays SLIP controls whatever the state, then hops in place with
/// the neutral control (`phi = 0`, `K_c = K_d = K`).
#[derive(Debug, Clone, PartialEq)]
pub struct SlipOpenLoop {
    controls: Vec<SlipControl>,
    neutral: SlipControl,
    next: usize,
}

impl SlipOpenLoop {
    /// Replays `controls` in order, then `slip.neutral()`.
    pub fn new(controls: Vec<SlipControl>, slip: &SlipParams) -> Self {
        Self {
            controls,
            neutral: slip.neutral(),
            next: 0,
        }
    }
}

impl Controller for SlipOpenLoop {
    fn decide(&mut self, _measured: &Apex) -> Option<Command> {
        let u = self
            .controls
            .get(self.next)
            .copied()
            .unwrap_or(self.neutral);
        self.next += 1;
        Some(Command::slip(u))
    }
}
