//! Every tunable of the detection pipeline in one file (`--params`, the GUI).

use serde::{Deserialize, Serialize};

use crate::detect::yang_wang::YangWangParams;
use crate::detect::zhu::ZhuParams;
use crate::grid::GridParams;
use crate::record::LaserCalibration;
use crate::track::TrackParams;

use super::grids::CorrectionParams;

pub use super::detector::DetectorKind;

/// The mirror map's confirmation rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapParams {
    /// Observations (merged segments) before a mirror counts as confirmed and is reported.
    pub min_observations: usize,
}

impl Default for MapParams {
    fn default() -> Self {
        Self {
            min_observations: 3,
        }
    }
}

/// All parameters; `Default` is the papers' values.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// The detector `run` and the GUI use (`zhu`, `yang-wang` or `fused`).
    pub detector: DetectorKind,
    /// Zhu et al. 2024 detector and map merging.
    pub zhu: ZhuParams,
    /// Yang & Wang 2008 mirror prediction.
    pub yang_wang: YangWangParams,
    /// Yang & Wang 2008 EKF tracking (also the fused detector's).
    pub track: TrackParams,
    /// Mirror map confirmation.
    pub map: MapParams,
    /// Occupancy grids.
    pub grid: GridParams,
    /// Scan correction and the "after" map.
    pub correction: CorrectionParams,
    /// The laser's calibration against its `/tf_static` mount and its
    /// ranges (what the model-gap workflow found), applied before anything
    /// is detected.
    pub laser: LaserCalibration,
}

impl Params {
    /// Parses and validates a parameter file's text.
    pub fn from_toml_str(text: &str) -> Result<Params, String> {
        let p: Params = toml::from_str(text).map_err(|e| e.to_string())?;
        p.validate()?;
        Ok(p)
    }

    /// The parameters as TOML.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), String> {
        self.zhu.validate()?;
        self.yang_wang.validate()?;
        self.track.validate()?;
        self.grid.validate()?;
        self.correction.validate()?;
        self.laser.validate()?;
        if !(1..=1000).contains(&self.map.min_observations) {
            return Err("map.min_observations must be in 1..1000".into());
        }
        Ok(())
    }

    /// These parameters with the one named `name` (dotted, as in the file
    /// and in [`super::params_diff`]: `zhu.intensity_threshold`) back to its
    /// default; `None` when no parameter has that name. The result is not
    /// validated, as a slider's move is not: back at its default, one may
    /// contradict another that was moved.
    pub fn with_default_of(&self, name: &str) -> Option<Params> {
        self.with_value_of(name, &Params::default())
    }

    /// These parameters with the one named `name` (dotted) set as it is in
    /// `from`, the others as they are; `None` when no parameter has that
    /// name. By the file's form, so one name reaches every field: what
    /// resets one parameter, and what undoes a move of it without undoing
    /// anything else. Not validated (see [`Params::with_default_of`]).
    pub fn with_value_of(&self, name: &str, from: &Params) -> Option<Params> {
        let (mut value, from) = (
            toml::Value::try_from(self).ok()?,
            toml::Value::try_from(from).ok()?,
        );
        let path: Vec<&str> = name.split('.').collect();
        let (leaf, parents) = path.split_last()?;
        let table = |v: toml::Value| -> Option<toml::Value> {
            parents.iter().try_fold(v, |v, p| v.get(p).cloned())
        };
        let wanted = table(from)?.get(leaf)?.clone();
        if wanted.is_table() {
            return None;
        }
        let here = parents
            .iter()
            .try_fold(&mut value, |v, p| v.get_mut(p))?
            .as_table_mut()?;
        *here.get_mut(*leaf)? = wanted;
        value.try_into().ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_parameter_goes_back_to_its_default_and_the_others_stay() {
        let mut p = Params::default();
        p.zhu.intensity_threshold = 240.0;
        p.yang_wang.gap_jump_m = 2.5;
        p.detector = super::super::DetectorKind::Zhu;
        let q = p.with_default_of("zhu.intensity_threshold").unwrap();
        assert_eq!(q.zhu.intensity_threshold, 250.0);
        assert_eq!((q.yang_wang.gap_jump_m, q.detector), (2.5, p.detector));
        let r = q.with_default_of("detector").unwrap();
        assert_eq!(r.detector, super::super::DetectorKind::Fused);
        assert_eq!(r.yang_wang.gap_jump_m, 2.5);
        // Names that are no parameter, or a whole section, give nothing.
        for name in [
            "zhu.no_such",
            "no_such",
            "",
            "zhu",
            "zhu.intensity_threshold.x",
        ] {
            assert_eq!(p.with_default_of(name), None, "{name}");
        }
    }

    #[test]
    fn defaults_round_trip_and_partial_files_fill_in() {
        let p = Params::default();
        assert_eq!(Params::from_toml_str(&p.to_toml_string()).unwrap(), p);
        let q = Params::from_toml_str("[zhu]\nintensity_threshold = 240.0\n").unwrap();
        assert_eq!(q.zhu.intensity_threshold, 240.0);
        assert_eq!(q.zhu.d_limit, 0.03);
        assert!(
            Params::from_toml_str("[zhu]\nd_limt = 0.1\n")
                .unwrap_err()
                .contains("d_limt")
        );
        assert!(
            Params::from_toml_str("[zhu]\nd_limit = -1.0\n")
                .unwrap_err()
                .contains("d_limit")
        );
        let turned = Params::from_toml_str("[laser]\nmount_yaw_deg = 2.0\n").unwrap();
        assert_eq!(turned.laser.mount_yaw_deg, 2.0);
        assert_eq!(
            Params::from_toml_str(&turned.to_toml_string()).unwrap(),
            turned
        );
        assert!(
            Params::from_toml_str("[laser]\nmount_yaw_deg = 90.0\n")
                .unwrap_err()
                .contains("laser.mount_yaw_deg")
        );
        assert!(
            Params::from_toml_str("[laser]\nyaw = 2.0\n")
                .unwrap_err()
                .contains("yaw")
        );
    }
}
