//! Which detector a run uses.

use serde::{Deserialize, Serialize};

/// The detectors of `mirrorscope run --detector` and the GUI's selector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DetectorKind {
    /// Zhu et al. 2024: intensity + symmetry, Sec. V map.
    Zhu,
    /// Yang & Wang 2008: gaps + symmetry, EKF tracking.
    YangWang,
    /// Both detectors' observations in one EKF map, windows told apart.
    #[default]
    Fused,
}

impl DetectorKind {
    /// Every detector, for selectors.
    pub const ALL: [DetectorKind; 3] = [
        DetectorKind::Zhu,
        DetectorKind::YangWang,
        DetectorKind::Fused,
    ];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            DetectorKind::Zhu => "zhu",
            DetectorKind::YangWang => "yang-wang",
            DetectorKind::Fused => "fused",
        }
    }
}
