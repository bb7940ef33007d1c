//! Yang & Wang 2008, Sec. IV: one mirror as an EKF over its line (alpha, rho)
//! in the map frame. Mirrors do not move, so the prediction is the identity;
//! the measurement is the line itself (`H = I`), so the update is the standard
//! one with `S = P + R`, `K = P S^-1`. The extent is kept outside the state and
//! grown by projecting the old and the new end points onto the updated line
//! and keeping the farthest pair (Eq. 12).

use nalgebra::{Matrix2, Vector2};

use super::map_frame::MapLine;
use crate::detect::{Evidence, Line2};
use crate::geom::{Point2, Pose2, normalize_angle, shortest_arc};

/// One step of a track's life, for its history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackStep {
    /// Frame of the observation.
    pub frame: usize,
    /// The observation, in the map frame and aligned with the track.
    pub observed: MapLine,
    /// The state after the update.
    pub state: MapLine,
    /// Normalised innovation squared of the observation.
    pub nis: f64,
    /// What saw it.
    pub evidence: Evidence,
}

/// A tracked mirror.
#[derive(Debug, Clone, PartialEq)]
pub struct MirrorTrack {
    /// Stable id.
    pub id: usize,
    /// State: the line and its covariance.
    pub state: MapLine,
    /// The seen extent: two points on the line.
    pub ends: [Point2; 2],
    /// Every observation's step, in order.
    pub history: Vec<TrackStep>,
    /// Per frame whose beams crossed the line: where they crossed on average
    /// (map frame), and whether they were reflections of real surfaces (else
    /// they passed through to surfaces reflections do not explain).
    pub crossing_votes: Vec<(Point2, bool)>,
    /// Frames that saw the line's surface return at a slant, as neither glass
    /// nor a mirror does (see [`crate::track::CrossingTally::opaque`]); their
    /// crossing beams passed the surface's ends and cast no vote.
    pub opaque_frames: usize,
    /// Per frame whose beams met its line at a slant (between its ends, a
    /// little past them for a head-on-only track) and returned nothing, and
    /// no beam through it returned ([`super::lost_beams()`]): where they met
    /// it on average (map frame). Glass onto open space gives them; a wall answers.
    pub lost_votes: Vec<Point2>,
    /// Its head-on observations whose run exceeded Zhu's intensity threshold
    /// ([`crate::detect::LineObservation::saturated`]): a mirror's return,
    /// brighter than glass gives.
    pub saturated_head_on: usize,
    /// Sonar readings whose axis met the line: echoes from it, and answers from beyond it.
    pub sonar: (usize, usize),
    /// The side of the line the first observation was made from (the sign of
    /// the laser's distance from the line): a mirror reflects on that side.
    pub seen_from: f64,
    /// Frames whose beams, bouncing between this mirror and another in a
    /// concave corner, grew its extent toward the corner ([`super::corner`]).
    pub corner_frames: usize,
    /// Where each observation was made from and what it saw: the laser's
    /// position and the observed ends (map frame), for cutting at the end
    /// what mirrors confirmed later hide ([`super::EkfMirrorMap::cut_where_mirrors_cross`]).
    pub sightings: Vec<(Point2, [Point2; 2])>,
    /// Where its head-on observations hit its surface, and from where
    /// ([`crate::detect::LineObservation::head_on`]): where the mirror surely
    /// is when a sightline shows it shorter, and the sightlines that show
    /// other mirrors shorter ([`super::EkfMirrorMap::cut_short_of`]).
    pub anchors: Vec<Anchor>,
    /// Times a head-on return seen past it cut its extent short
    /// ([`super::EkfMirrorMap::cut_short_of`]).
    pub sightline_cuts: usize,
    /// Observations in `history` per evidence (see [`evidence_slot`]), kept as
    /// it grows: asked about every track on every frame, which counting the
    /// history made quadratic in the recording's length.
    counts: [usize; 3],
}

/// A head-on hit on a track's surface (map frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Anchor {
    /// The frame that saw it.
    pub frame: usize,
    /// Where the laser was.
    pub laser: Point2,
    /// The point hit.
    pub hit: Point2,
}

/// The slot of `e` in [`MirrorTrack`]'s evidence counts.
fn evidence_slot(e: Evidence) -> usize {
    match e {
        Evidence::Intensity => 0,
        Evidence::Gap => 1,
        Evidence::HeadOn => 2,
    }
}

/// The innovation of `z` against `x`: `z` is first written the way round that
/// points like `x`'s normal.
pub fn align(x: &MapLine, z: &MapLine) -> MapLine {
    if shortest_arc(x.alpha, z.alpha).abs() > std::f64::consts::FRAC_PI_2 {
        z.flipped()
    } else {
        *z
    }
}

/// Innovation `nu = z - x` (angle wrapped) and its covariance `S = P + R`.
pub fn innovation(x: &MapLine, z: &MapLine) -> (Vector2<f64>, Matrix2<f64>) {
    let z = align(x, z);
    (
        Vector2::new(shortest_arc(x.alpha, z.alpha), z.rho - x.rho),
        x.covariance + z.covariance,
    )
}

/// `nu^T S^-1 nu`, or infinity when `S` is singular.
pub fn mahalanobis2(nu: &Vector2<f64>, s: &Matrix2<f64>) -> f64 {
    match s.try_inverse() {
        Some(si) => (nu.transpose() * si * nu)[(0, 0)],
        None => f64::INFINITY,
    }
}

/// The standard Kalman update of `x` by `z` (Joseph form, which keeps `P`
/// symmetric and positive definite). Returns the updated line and the NIS.
pub fn update(x: &MapLine, z: &MapLine) -> (MapLine, f64) {
    let z = align(x, z);
    let (nu, s) = innovation(x, &z);
    let Some(si) = s.try_inverse() else {
        return (*x, f64::INFINITY);
    };
    let nis = (nu.transpose() * si * nu)[(0, 0)];
    let k = x.covariance * si;
    let dx = k * nu;
    let i_k = Matrix2::identity() - k;
    let p = i_k * x.covariance * i_k.transpose() + k * z.covariance * k.transpose();
    (
        MapLine {
            alpha: normalize_angle(x.alpha + dx[0]),
            rho: x.rho + dx[1],
            covariance: 0.5 * (p + p.transpose()),
        },
        nis,
    )
}

/// [`innovation`] with both lines' offsets measured from `o` (see
/// [`MapLine::about`]): gating about a point near the mirror.
pub fn innovation_about(x: &MapLine, z: &MapLine, o: Point2) -> (Vector2<f64>, Matrix2<f64>) {
    innovation(&x.about(o), &z.about(o))
}

/// [`update`] done about `o` (see [`MapLine::about`]), a point near the
/// mirror, and written back about the map's origin: the fused line does not
/// depend on how far the mirror is from the origin.
pub fn update_about(x: &MapLine, z: &MapLine, o: Point2) -> (MapLine, f64) {
    let (local, nis) = update(&x.about(o), &z.about(o));
    (local.about([-o[0], -o[1]]), nis)
}

impl MapLine {
    /// The line in normal form.
    pub fn line(&self) -> Line2 {
        Line2 {
            normal: [self.alpha.cos(), self.alpha.sin()],
            offset: self.rho,
        }
    }
}

/// Eq. 12: the end points of `old` and `new` projected onto `line`; the farthest pair.
pub fn grow_ends(line: &MapLine, old: [Point2; 2], new: [Point2; 2]) -> [Point2; 2] {
    let l = line.line();
    let s = [old[0], old[1], new[0], new[1]].map(|p| l.along(p));
    let lo = s.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    [l.point_at(lo), l.point_at(hi)]
}

/// The beams that met an observation's ends, for crossing with the updated line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndBeams {
    /// The laser pose in the map.
    pub laser: Pose2,
    /// The beams' directions, laser frame.
    pub bearings: [f64; 2],
    /// The gap's edges in the map: the crossings are kept between them.
    pub edges: [Point2; 2],
}

/// Where the beam at `bearing` (laser frame) from `laser` meets `line`; `None`
/// when it runs away from the line or along it (within about 3 deg).
pub fn beam_crossing(laser: &Pose2, bearing: f64, line: &MapLine) -> Option<Point2> {
    let l = line.line();
    let a = laser.yaw + bearing;
    let d = [a.cos(), a.sin()];
    let o = [laser.x, laser.y];
    let nd = l.normal[0] * d[0] + l.normal[1] * d[1];
    let t = -l.distance(o) / nd;
    (nd.abs() > 0.05 && t > 0.0).then(|| [o[0] + t * d[0], o[1] + t * d[1]])
}

impl MirrorTrack {
    /// A new track from its first observation.
    pub fn new(id: usize, frame: usize, z: MapLine, ends: [Point2; 2], evidence: Evidence) -> Self {
        let ends = grow_ends(&z, ends, ends);
        MirrorTrack {
            id,
            state: z,
            ends,
            history: vec![TrackStep {
                frame,
                observed: z,
                state: z,
                nis: 0.0,
                evidence,
            }],
            crossing_votes: Vec::new(),
            opaque_frames: 0,
            lost_votes: Vec::new(),
            saturated_head_on: 0,
            sonar: (0, 0),
            seen_from: 1.0,
            corner_frames: 0,
            sightings: Vec::new(),
            anchors: Vec::new(),
            sightline_cuts: 0,
            counts: {
                let mut c = [0; 3];
                c[evidence_slot(evidence)] = 1;
                c
            },
        }
    }

    /// Takes `other`'s observations into this track's history (in frame order).
    pub fn absorb_history(&mut self, other: &MirrorTrack) {
        self.history.extend(other.history.iter().copied());
        self.history.sort_by_key(|s| s.frame);
        self.sightings.extend(other.sightings.iter().copied());
        self.anchors.extend(other.anchors.iter().copied());
        self.sightline_cuts += other.sightline_cuts;
        self.corner_frames += other.corner_frames;
        self.saturated_head_on += other.saturated_head_on;
        for k in 0..3 {
            self.counts[k] += other.counts[k];
        }
    }

    /// Grows the seen extent to take in `points` (map frame, projected onto
    /// the line), as Eq. 12 keeps the farthest pair: one frame's corner
    /// bounces showed the mirror reaching there ([`super::corner`]), at each
    /// of its corners. Counted as one of [`MirrorTrack::corner_frames`].
    pub fn grow_into_corner(&mut self, points: &[Point2]) {
        for &p in points {
            self.ends = grow_ends(&self.state, self.ends, [p, p]);
        }
        self.corner_frames += 1;
    }

    /// Whether a reflection (symmetric pairs or a verified gap) ever saw it:
    /// then it is a mirror's face, seen only from [`MirrorTrack::seen_from`].
    pub fn reflects(&self) -> bool {
        self.count(Evidence::Intensity) + self.count(Evidence::Gap) > 0
    }

    /// The side of the track's line `p` lies on (the sign of its distance).
    pub fn side_of(&self, p: Point2) -> f64 {
        self.state.line().distance(p).signum()
    }

    /// Whether `other` was seen from the same side of the line as `self`
    /// (its side written against `self`'s normal).
    pub fn same_face(&self, other: &MirrorTrack) -> bool {
        let turned =
            shortest_arc(self.state.alpha, other.state.alpha).abs() > std::f64::consts::FRAC_PI_2;
        let side = if turned {
            -other.seen_from
        } else {
            other.seen_from
        };
        side == self.seen_from
    }

    /// Observations so far.
    pub fn observations(&self) -> usize {
        self.history.len()
    }

    /// First and last frame that observed it.
    pub fn frames(&self) -> (usize, usize) {
        (
            self.history.first().map_or(0, |s| s.frame),
            self.history.last().map_or(0, |s| s.frame),
        )
    }

    /// Observations with `evidence`.
    pub fn count(&self, evidence: Evidence) -> usize {
        self.counts[evidence_slot(evidence)]
    }

    /// Mean NIS of the last `window` updates (the first observation has none).
    pub fn mean_nis(&self, window: usize) -> f64 {
        let updates = &self.history[1.min(self.history.len())..];
        let tail = &updates[updates.len().saturating_sub(window)..];
        if tail.is_empty() {
            0.0
        } else {
            tail.iter().map(|s| s.nis).sum::<f64>() / tail.len() as f64
        }
    }

    /// Frames whose crossing beams, met within the extent (5 cm of slack),
    /// were reflections and were see-through: `(reflected, passed)`. Votes cast
    /// past the ends (a head-on-only track is tallied a little beyond them)
    /// count once the extent has grown over them.
    pub fn crossing_counts(&self) -> (usize, usize) {
        let within = self.within_extent();
        self.crossing_votes.iter().filter(|(p, _)| within(*p)).fold(
            (0, 0),
            |(r, p), (_, reflected)| {
                if *reflected { (r + 1, p) } else { (r, p + 1) }
            },
        )
    }

    /// Frames whose beams met its line at a slant and returned nothing
    /// ([`MirrorTrack::lost_votes`]), met within the extent (5 cm of slack):
    /// votes cast past a head-on-only track's ends count once it has grown
    /// over them, and an extent cut short keeps only its own.
    pub fn lost_frames(&self) -> usize {
        let within = self.within_extent();
        self.lost_votes.iter().filter(|p| within(**p)).count()
    }

    /// Whether a vote cast at `p` (map frame) lies along the extent, 5 cm of slack each way.
    fn within_extent(&self) -> impl Fn(Point2) -> bool {
        let (lo, hi) = self.extent();
        let l = self.state.line();
        move |p| {
            let s = l.along(p);
            s >= lo - 0.05 && s <= hi + 0.05
        }
    }

    /// The middle of the seen extent, map frame: the point the track's
    /// updates and gates are computed about ([`MapLine::about`]).
    pub fn centre(&self) -> Point2 {
        let [a, b] = self.ends;
        [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
    }

    /// Length of the seen extent, metres.
    pub fn length(&self) -> f64 {
        let [a, b] = self.ends;
        (b[0] - a[0]).hypot(b[1] - a[1])
    }

    /// Where the sightline from `from` to `to` (map frame) crosses the line
    /// within the seen extent, and how far before `to`.
    pub fn sightline_meets(&self, from: Point2, to: Point2) -> Option<(Point2, f64)> {
        let l = self.state.line();
        let f = l.crossing(from, to)?;
        let d = [to[0] - from[0], to[1] - from[1]];
        let at = [from[0] + f * d[0], from[1] + f * d[1]];
        let (lo, hi) = self.extent();
        let s = l.along(at);
        (s >= lo && s <= hi).then_some((at, (1.0 - f) * d[0].hypot(d[1])))
    }

    /// The extent along the line, as tangent positions `(lo, hi)`.
    pub fn extent(&self) -> (f64, f64) {
        let l = self.state.line();
        let (a, b) = (l.along(self.ends[0]), l.along(self.ends[1]));
        (a.min(b), a.max(b))
    }

    /// Updates the track with `z` seen over `ends` at `frame`. With `end_beams`,
    /// the new ends are where those beams cross the updated line instead.
    pub fn observe(
        &mut self,
        frame: usize,
        z: &MapLine,
        ends: [Point2; 2],
        end_beams: Option<EndBeams>,
        evidence: Evidence,
    ) {
        let observed = align(&self.state, z);
        let (state, nis) = update_about(&self.state, &observed, self.centre());
        // The crossings stay between the observation's bounding points (a gap's
        // edges, a Zhu segment's own ends: a beam by an edge may have met the
        // line beside the mirror). Of the crossing and the observed end,
        // the one less far out is kept: both are the same beam met by a line
        // with some offset error, which a grazing beam turns into a large shift
        // along it, and Eq. 12's farthest pair would keep the worst shift.
        let ends = match end_beams {
            Some(b) => {
                let l = state.line();
                let (a, c) = (l.along(b.edges[0]), l.along(b.edges[1]));
                let (lo, hi) = (a.min(c), a.max(c));
                let mid = 0.5 * (l.along(ends[0]) + l.along(ends[1]));
                let crossed = b.bearings.map(|d| beam_crossing(&b.laser, d, &state));
                [0, 1].map(|k| match crossed[k] {
                    Some(p) => {
                        let (cross, seen) = (l.along(p).clamp(lo, hi), l.along(ends[k]));
                        let inner = if (cross - mid).abs() < (seen - mid).abs() {
                            cross
                        } else {
                            seen
                        };
                        l.point_at(inner)
                    }
                    None => ends[k],
                })
            }
            None => ends,
        };
        self.ends = grow_ends(&state, self.ends, ends);
        self.state = state;
        self.history.push(TrackStep {
            frame,
            observed,
            state,
            nis,
            evidence,
        });
        self.counts[evidence_slot(evidence)] += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(alpha: f64, rho: f64, cov: [f64; 3]) -> MapLine {
        MapLine {
            alpha,
            rho,
            covariance: Matrix2::new(cov[0], cov[1], cov[1], cov[2]),
        }
    }

    /// Two lines through p = (100, 0), 3 deg either side of the x axis' normal,
    /// each uncertain by a turn about p (as from a laser near p) and along its
    /// normal, independently: diag(0.01, 0.04) about p, written about the map's origin.
    fn through_p_either_side() -> (MapLine, MapLine) {
        let a = 3f64.to_radians();
        let at = |alpha: f64| line(alpha, 0.0, [0.01, 0.0, 0.04]).about([-100.0, 0.0]);
        (at(a), at(-a))
    }

    #[test]
    fn the_fused_line_keeps_the_point_both_lines_pass_through() {
        let (x, z) = through_p_either_side();
        assert!((x.rho - 100.0 * 3f64.to_radians().cos()).abs() < 1e-12);
        // Fused about the map's origin, the line misses p by 13.7 cm: the lines
        // through p lie on the curve rho = 100 cos(alpha), which the update
        // takes for a straight line.
        let (u, _) = update(&x, &z);
        assert!(u.alpha.abs() < 1e-12);
        assert!((u.rho - 100.137).abs() < 1e-3, "{}", u.rho);
        // Fused about p, the line passes through p; about a point 1 m from p
        // along the mirror too (the bend comes from the normal's part of the
        // way from the point to p, here none).
        let (w, nis) = update_about(&x, &z, [100.0, 0.0]);
        assert!(
            w.alpha.abs() < 1e-12 && (w.rho - 100.0).abs() < 1e-9,
            "{w:?}"
        );
        let (v, _) = update_about(&x, &z, [100.0, 1.0]);
        assert!(
            v.alpha.abs() < 1e-12 && (v.rho - 100.0).abs() < 1e-9,
            "{v:?}"
        );
        // About p the innovation is (-6 deg, 0) with S = diag(0.02, 0.08).
        let (nu, s) = innovation_about(&x, &z, [100.0, 0.0]);
        assert!((nu[0] + 6f64.to_radians()).abs() < 1e-12 && nu[1].abs() < 1e-9);
        assert!((s - Matrix2::new(0.02, 0.0, 0.0, 0.08)).abs().max() < 1e-12);
        assert!(
            (nis - 6f64.to_radians().powi(2) / 0.02).abs() < 1e-9,
            "{nis}"
        );
    }

    #[test]
    fn an_update_about_a_point_does_not_depend_on_where_the_origin_is() {
        // The same prior and observation, written for a map whose origin lies
        // 5,000 km away: the same fused line, moved by as much.
        let x = line(0.3, 2.0, [0.02, 0.004, 0.05]);
        let z = line(0.32, 2.1, [0.03, -0.002, 0.04]);
        let o = [1.5, 1.0];
        let (near, nis_near) = update_about(&x, &z, o);
        let d = [-500_000.0, -5_000_000.0];
        let far = |l: &MapLine| l.about(d);
        let o_far = [o[0] - d[0], o[1] - d[1]];
        let (moved, nis_far) = update_about(&far(&x), &far(&z), o_far);
        let back = moved.about([-d[0], -d[1]]);
        // To f64's precision at that distance (5e6 m times 1e-16, squared through
        // the covariance): a hundredth of a millimetre.
        assert!((back.alpha - near.alpha).abs() < 1e-5);
        assert!(
            (back.rho - near.rho).abs() < 1e-4,
            "{} {}",
            back.rho,
            near.rho
        );
        assert!((back.covariance - near.covariance).abs().max() < 1e-4);
        assert!((nis_far - nis_near).abs() < 1e-3);
        // The plain update there puts the line 100 m off.
        let (plain, _) = update(&far(&x), &far(&z));
        let plain = plain.about([-d[0], -d[1]]);
        assert!(
            (plain.rho - near.rho).abs() > 10.0,
            "{}",
            plain.rho - near.rho
        );
    }

    #[test]
    fn an_ekf_update_by_hand() {
        // Prior: alpha 0, rho 2, P = diag(0.04, 0.09). Observation: alpha 0.1,
        // rho 2.3, R = diag(0.04, 0.18).
        let x = line(0.0, 2.0, [0.04, 0.0, 0.09]);
        let z = line(0.1, 2.3, [0.04, 0.0, 0.18]);
        let (u, nis) = update(&x, &z);
        // S = diag(0.08, 0.27); K = diag(0.5, 1/3).
        // alpha = 0 + 0.5 * 0.1 = 0.05; rho = 2 + 0.3 / 3 = 2.1.
        assert!((u.alpha - 0.05).abs() < 1e-12, "{u:?}");
        assert!((u.rho - 2.1).abs() < 1e-12);
        // P = (I - K) P: diag(0.02, 0.06) (Joseph: (1-k)^2 p + k^2 r = 0.01 + 0.01, 4/9 .09 + 1/9 .18).
        assert!((u.covariance[(0, 0)] - 0.02).abs() < 1e-12);
        assert!((u.covariance[(1, 1)] - 0.06).abs() < 1e-12);
        assert!(u.covariance[(0, 1)].abs() < 1e-15);
        // NIS = 0.1^2 / 0.08 + 0.3^2 / 0.27 = 0.125 + 1/3.
        assert!((nis - (0.125 + 1.0 / 3.0)).abs() < 1e-12);
    }

    #[test]
    fn a_correlated_update_by_hand() {
        // P = [[0.02, 0.01], [0.01, 0.02]], R = 0: the state jumps to the observation
        // and P vanishes; with R = P, it goes half way and P halves.
        let x = line(0.0, 1.0, [0.02, 0.01, 0.02]);
        let z = line(0.2, 1.4, [0.02, 0.01, 0.02]);
        let (u, _) = update(&x, &z);
        assert!((u.alpha - 0.1).abs() < 1e-12 && (u.rho - 1.2).abs() < 1e-12);
        assert!((u.covariance[(0, 1)] - 0.005).abs() < 1e-12);
    }

    #[test]
    fn an_observation_written_the_other_way_round_is_the_same_line() {
        let x = line(0.0, 2.0, [0.04, 0.0, 0.09]);
        // alpha pi, rho -2.3 is the line x = 2.3.
        let z = line(std::f64::consts::PI, -2.3, [0.04, 0.0, 0.18]);
        let (nu, _) = innovation(&x, &z);
        assert!(nu[0].abs() < 1e-12 && (nu[1] - 0.3).abs() < 1e-12);
    }

    #[test]
    fn end_points_grow_to_the_farthest_projected_pair() {
        // The line y = 1 (alpha 90 deg): old ends at x 0 and 1, new at x 0.5 and 1.7
        // slightly off the line; Eq. 12 keeps x 0 and 1.7 projected onto y = 1.
        let l = line(std::f64::consts::FRAC_PI_2, 1.0, [0.0; 3]);
        let e = grow_ends(&l, [[0.0, 1.0], [1.0, 1.0]], [[0.5, 1.1], [1.7, 0.95]]);
        let xs = [e[0][0], e[1][0]];
        assert!((xs[0].min(xs[1]) - 0.0).abs() < 1e-12 && (xs[0].max(xs[1]) - 1.7).abs() < 1e-12);
        assert!((e[0][1] - 1.0).abs() < 1e-12 && (e[1][1] - 1.0).abs() < 1e-12);
    }
}
