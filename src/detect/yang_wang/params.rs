//! Yang & Wang 2008's thresholds, as the paper gives them.

use serde::{Deserialize, Serialize};

use crate::validate::require;

/// Parameters of the gap + symmetry detector (Yang & Wang 2008, Sec. III).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct YangWangParams {
    /// A range jump larger than this between neighbouring beams opens or closes a gap, metres (paper: d = 1.5, Eq. 3-5).
    pub gap_jump_m: f64,
    /// Restored points must be this likely under the likelihood field of the real scan (paper: l = 0.5).
    pub min_likelihood: f64,
    /// Spread of the likelihood field: a restored point this far from the nearest real point has likelihood exp(-1/2), metres.
    pub likelihood_sigma_m: f64,
    /// Gaps narrower than this many beams are not considered (a gap needs restored points to verify).
    pub min_gap_beams: usize,
    /// Angle uncertainty of a gap line besides its registration, degrees (paper: sigma_alpha = 3, Sec. III-C).
    pub sigma_alpha_deg: f64,
    /// Offset uncertainty of a gap line besides its registration, metres (paper: sigma_rho = 0.2, Sec. III-C).
    pub sigma_rho_m: f64,
    /// A restored point matches the nearest real return within this distance in the registration, metres.
    pub icp_max_distance_m: f64,
    /// Gauss-Newton steps of the registration (it usually settles in 3-5).
    pub icp_iterations: usize,
    /// Not in the paper: the return just outside each edge must lie within this of the edge line, metres (the gap is bounded by the surface the mirror sits in; `inf` restores the paper).
    pub edge_collinearity_m: f64,
    /// Not in the paper: position noise of each edge point, metres. The edge
    /// line's covariance gains what two points this noisy leave uncertain
    /// (`var(alpha) = 2 s^2 / L^2` for edges `L` apart): a gap 10 cm wide,
    /// which a head-on return splitting a small mirror leaves, gives a line good
    /// only to ~16 deg, not the paper's 3. 0 gives the paper's covariance.
    pub edge_sigma_m: f64,
    /// Check the restored points against the map built so far as well as the
    /// current scan (paper: yes, Sec. III-B); the map is the earlier sweeps'
    /// returns outside their gaps. Only a whole-recording run has one.
    pub map_likelihood: bool,
    /// Cell size of the map built so far, metres.
    pub map_cell_m: f64,
    /// Not in the paper: a cell is in the map built so far once this many
    /// sweeps have returned from it (people walking by leave no surface;
    /// at 3 sweeps freiburg-079 had 13 confirmed mirrors, at 10 it has 7).
    pub map_min_frames: usize,
}

impl Default for YangWangParams {
    fn default() -> Self {
        Self {
            gap_jump_m: 1.5,
            min_likelihood: 0.5,
            likelihood_sigma_m: 0.1,
            min_gap_beams: 3,
            sigma_alpha_deg: 3.0,
            sigma_rho_m: 0.2,
            icp_max_distance_m: 0.3,
            icp_iterations: 10,
            edge_collinearity_m: 0.05,
            edge_sigma_m: 0.02,
            map_likelihood: true,
            map_cell_m: 0.05,
            map_min_frames: 10,
        }
    }
}

impl YangWangParams {
    /// Whether `other` builds the same map so far (the map depends only on
    /// the gaps left out and the cell size), so a run's map serves both.
    pub fn same_map_as(&self, other: &YangWangParams) -> bool {
        self.gap_jump_m == other.gap_jump_m
            && self.min_gap_beams == other.min_gap_beams
            && self.map_cell_m == other.map_cell_m
            && self.map_min_frames == other.map_min_frames
    }

    /// Checks every field; the message names the field and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        let check = |ok: bool, what: &str| require(ok, "yang_wang", what);
        check(
            self.gap_jump_m > 0.0 && self.gap_jump_m < 20.0,
            "gap_jump_m must be in (0, 20) m",
        )?;
        check(
            (0.0..=1.0).contains(&self.min_likelihood),
            "min_likelihood must be in 0..1",
        )?;
        check(
            self.likelihood_sigma_m > 0.0 && self.likelihood_sigma_m < 5.0,
            "likelihood_sigma_m must be in (0, 5) m",
        )?;
        check(
            (1..=10_000).contains(&self.min_gap_beams),
            "min_gap_beams must be in 1..10000",
        )?;
        check(
            self.sigma_alpha_deg > 0.0 && self.sigma_alpha_deg <= 90.0,
            "sigma_alpha_deg must be in (0, 90] deg",
        )?;
        check(
            self.sigma_rho_m > 0.0 && self.sigma_rho_m <= 10.0,
            "sigma_rho_m must be in (0, 10] m",
        )?;
        check(
            self.icp_max_distance_m > 0.0 && self.icp_max_distance_m <= 5.0,
            "icp_max_distance_m must be in (0, 5] m",
        )?;
        check(
            self.edge_sigma_m >= 0.0 && self.edge_sigma_m <= 1.0,
            "edge_sigma_m must be in 0..1 m",
        )?;
        check(
            self.map_cell_m >= 0.005 && self.map_cell_m <= 1.0,
            "map_cell_m must be in 0.005..1 m",
        )?;
        check(
            (1..=1000).contains(&self.map_min_frames),
            "map_min_frames must be in 1..1000",
        )?;
        check(
            (1..=100).contains(&self.icp_iterations),
            "icp_iterations must be in 1..100",
        )?;
        check(
            self.edge_collinearity_m > 0.0,
            "edge_collinearity_m must be > 0 m (inf to turn the check off)",
        )
    }
}
