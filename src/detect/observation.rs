//! What a detector hands the tracker: one mirror line seen in one scan.

use crate::detect::Line2;
use crate::geom::Point2;

/// Which evidence produced an observation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Evidence {
    /// Zhu et al.: a head-on strong return with symmetric pairs about it.
    Intensity,
    /// Yang & Wang: a gap whose restored points land on real surfaces.
    Gap,
    /// A head-on strong return with no symmetric pairs: a mirror or a window pane.
    HeadOn,
}

/// The beams that met an observation's ends (laser frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservedEndBeams {
    /// Their directions, radians.
    pub bearings: [f64; 2],
    /// The points bounding the mirror (a gap's edges, a Zhu segment's own ends): the ends lie between them.
    pub edges: [Point2; 2],
}

/// A mirror line in the laser frame as `x cos(alpha) + y sin(alpha) = rho`
/// (Yang & Wang Eq. 8), with the covariance of (alpha, rho) and the seen
/// extent, which stays outside the filter state (Sec. III-C).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineObservation {
    /// Direction of the line's normal, radians (the normal points away from the laser).
    pub alpha: f64,
    /// Distance of the line from the laser along the normal, metres (>= 0).
    pub rho: f64,
    /// Covariance of (alpha, rho): `[[var_a, cov], [cov, var_r]]`.
    pub covariance: [[f64; 2]; 2],
    /// The seen part of the mirror: two points on the line, laser frame.
    pub ends: [Point2; 2],
    /// When the ends are where beams cross the line: those beams, so that the
    /// tracker can cross them with its own, better line (at grazing incidence a
    /// small error in this frame's line moves the crossing far along it).
    pub end_beams: Option<ObservedEndBeams>,
    /// What saw it.
    pub evidence: Evidence,
    /// Points of the surface itself the laser hit (laser frame): the first
    /// and last beam of a head-on strong return's run, which mirrors and
    /// glass give only where the beam meets them square. `None` for gaps,
    /// whose edges are the frame's.
    pub head_on: Option<[Point2; 2]>,
    /// A head-on run ([`Evidence::HeadOn`]) whose middle beam exceeded Zhu's
    /// intensity threshold: a mirror's saturated return, which glass (200-240
    /// in the sensor model) does not give. False for the other evidence.
    pub saturated: bool,
    /// A head-on run cut by the sweep's edge or by a wall in the surface's
    /// own plane (its middle beam off the normal), so its angle was given
    /// `track.cut_run_sigma_alpha_deg`. False for the other evidence.
    pub cut_run: bool,
}

impl LineObservation {
    /// The observation of `line` between `ends` with `covariance`.
    pub fn new(
        line: &Line2,
        ends: [Point2; 2],
        covariance: [[f64; 2]; 2],
        evidence: Evidence,
    ) -> LineObservation {
        LineObservation {
            alpha: line.normal[1].atan2(line.normal[0]),
            rho: line.offset,
            covariance,
            ends,
            end_beams: None,
            evidence,
            head_on: None,
            saturated: false,
            cut_run: false,
        }
    }

    /// The same observation with the surface points its head-on run hit
    /// ([`LineObservation::head_on`], laser frame).
    pub fn hit_at(self, hits: [Point2; 2]) -> LineObservation {
        LineObservation {
            head_on: Some(hits),
            ..self
        }
    }

    /// [`LineObservation::head_on`]'s points: none for a gap, one when the
    /// run is one beam.
    pub fn hits(&self) -> Vec<Point2> {
        match self.head_on {
            None => Vec::new(),
            Some([a, b]) if a == b => vec![a],
            Some(two) => two.to_vec(),
        }
    }

    /// The line in normal form.
    pub fn line(&self) -> Line2 {
        Line2 {
            normal: [self.alpha.cos(), self.alpha.sin()],
            offset: self.rho,
        }
    }
}
