//! How closely two sets of scans of the same moments agree, beam by beam.

use crate::record::Scan;

/// Beam-by-beam agreement of simulated and measured scans.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Agreement {
    /// Beams compared.
    pub beams: usize,
    /// Beams where both returned.
    pub both_return: usize,
    /// Beams where exactly one side returned.
    pub return_mismatch: usize,
    /// Median |range difference| where both returned, metres.
    pub median_abs_range_m: f64,
    /// Fraction of both-return beams within 5 cm.
    pub within_5cm: f64,
    /// Mean |intensity difference| where both returned.
    pub mean_abs_intensity: f64,
}

/// Above this share of beams off (see [`Agreement::off_share`]) the replay
/// warns that the world or the model does not fit the recording. Measured in
/// `tests/sim_replay.rs`: hidden_none in its own world under the default
/// model is off on 0.05% of the beams; in yw_corridor's world on 83%;
/// hidden_mount_yaw, whose laser is turned 2 deg, on 50% under the
/// default model. The model-gap workflow's `WORLD_MISMATCH_SHARE` is this value.
pub const OFF_SHARE_WARNING: f64 = 0.25;

impl Agreement {
    /// Fraction of beams where exactly one side returned.
    pub fn mismatch_rate(&self) -> f64 {
        self.return_mismatch as f64 / self.beams.max(1) as f64
    }

    /// Fraction of beams off: one side returned only, or both more than 5 cm apart.
    pub fn off_share(&self) -> f64 {
        let far_apart = self.both_return as f64 * (1.0 - self.within_5cm);
        (self.return_mismatch as f64 + far_apart) / self.beams.max(1) as f64
    }

    /// What to tell a user whose replay is off on more than [`OFF_SHARE_WARNING`] of the beams.
    pub fn warning(&self, world: &str, recording: &str) -> Option<String> {
        (self.off_share() > OFF_SHARE_WARNING).then(|| {
            format!(
                "the replay in {world} is off on {:.0}% of the beams of {recording} (one side \
                 returns only, or both over 5 cm apart), where the right world and a model that \
                 fits leave well under 1%: check that the recording was made in this world and \
                 that its poses are in the world's frame, or look for what the model lacks with \
                 the model-gap workflow (`mirrorscope gap`)",
                100.0 * self.off_share()
            )
        })
    }
}

/// Compares pairs of scans (same beam geometry expected; extra beams are ignored).
pub fn agreement<'a>(pairs: impl Iterator<Item = (&'a Scan, &'a Scan)>) -> Agreement {
    let mut diffs = Vec::new();
    let mut intensity_sum = 0.0;
    let mut a = Agreement::default();
    for (sim, meas) in pairs {
        for i in 0..sim.len().min(meas.len()) {
            a.beams += 1;
            match (sim.is_return(i), meas.is_return(i)) {
                (true, true) => {
                    a.both_return += 1;
                    diffs.push((sim.ranges[i] - meas.ranges[i]).abs() as f64);
                    if let (Some(x), Some(y)) = (sim.intensity(i), meas.intensity(i)) {
                        intensity_sum += (x - y).abs() as f64;
                    }
                }
                (false, false) => {}
                _ => a.return_mismatch += 1,
            }
        }
    }
    if !diffs.is_empty() {
        diffs.sort_by(f64::total_cmp);
        a.median_abs_range_m = diffs[diffs.len() / 2];
        a.within_5cm = diffs.iter().filter(|d| **d <= 0.05).count() as f64 / diffs.len() as f64;
        a.mean_abs_intensity = intensity_sum / diffs.len() as f64;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(ranges: &[f32]) -> Scan {
        Scan {
            range_min: 0.1,
            range_max: 10.0,
            ranges: ranges.to_vec(),
            ..Default::default()
        }
    }

    #[test]
    fn the_beams_off_by_hand_and_the_warning_above_a_quarter() {
        // Beam 0 agrees (1 cm), beam 1 is 20 cm off, beam 2 returns on one
        // side only, beam 3 on neither: 2 of 4 beams off.
        let (sim, meas) = (
            scan(&[1.0, 2.0, 3.0, f32::INFINITY]),
            scan(&[1.01, 2.2, f32::INFINITY, f32::INFINITY]),
        );
        let a = agreement(std::iter::once((&sim, &meas)));
        assert_eq!((a.beams, a.both_return, a.return_mismatch), (4, 2, 1));
        assert!((a.within_5cm - 0.5).abs() < 1e-12);
        assert!((a.off_share() - 0.5).abs() < 1e-12);
        let w = a.warning("w.toml", "r.mcap").unwrap();
        assert!(
            w.starts_with("the replay in w.toml is off on 50% of the beams of r.mcap"),
            "{w}"
        );
        // One beam off in five: under the quarter, no warning.
        let (sim, meas) = (
            scan(&[1.0, 2.0, 3.0, 4.0, 5.0]),
            scan(&[1.0, 2.0, 3.0, 4.0, 5.5]),
        );
        let a = agreement(std::iter::once((&sim, &meas)));
        assert!((a.off_share() - 0.2).abs() < 1e-12);
        assert_eq!(a.warning("w.toml", "r.mcap"), None);
    }
}
