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

impl Agreement {
    /// Fraction of beams where exactly one side returned.
    pub fn mismatch_rate(&self) -> f64 {
        self.return_mismatch as f64 / self.beams.max(1) as f64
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
