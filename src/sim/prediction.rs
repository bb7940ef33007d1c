//! What the sensor model expects of one beam, given its traced geometry: the
//! chance of a return, the range distribution, the intensity distribution.
//! Effects shape the prediction; sampling draws a measurement from it, and
//! scoring gives the log-likelihood of a measured beam under it, so the same
//! model both simulates and judges data.

use rand::Rng;
use rand_distr::StandardNormal;

use super::beam_trace::BeamTrace;

/// Log-likelihood floor: a measurement the model calls impossible still scores finitely.
pub const LOG_FLOOR: f64 = -27.631; // ln(1e-12)
/// Smallest range spread used when scoring (a noiseless model would give infinite density).
const MIN_SIGMA_M: f64 = 1e-3;

/// The intensity a return is expected to have.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntensityPrediction {
    /// Gaussian, clipped to 0..255 when sampled.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sigma: f64,
    },
    /// Uniform between two values (saturated mirror, glass pane).
    Uniform {
        /// Lowest.
        lo: f64,
        /// Highest.
        hi: f64,
    },
}

/// A beam that may report a range between a nearer and a farther surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixedRange {
    /// Probability of a mixed reading.
    pub prob: f64,
    /// Foreground range, metres.
    pub near: f64,
    /// Background range, metres.
    pub far: f64,
}

/// The model's expectation for one beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// Probability that the beam returns.
    pub p_return: f64,
    /// Expected range of a return, metres.
    pub range: f64,
    /// Range standard deviation, metres.
    pub range_sigma: f64,
    /// A mixed-pixel alternative, when at a depth edge.
    pub mixed: Option<MixedRange>,
    /// Intensity of a return.
    pub intensity: IntensityPrediction,
}

/// One measured (or simulated) beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Range when the beam returned, `None` for no return.
    pub range: Option<f64>,
    /// Intensity (0 for no return).
    pub intensity: f64,
}

impl Prediction {
    /// The geometry alone: a return at the traced path, noiseless, zero intensity.
    pub fn from_trace(trace: &BeamTrace) -> Prediction {
        Prediction {
            p_return: if trace.returned() { 1.0 } else { 0.0 },
            range: trace.path,
            range_sigma: 0.0,
            mixed: None,
            intensity: IntensityPrediction::Normal {
                mean: 0.0,
                sigma: 0.0,
            },
        }
    }

    /// Draws a measurement; `range_limits` are the laser's `[range_min, range_max]`.
    /// Always draws the same amount of randomness, so beams stay aligned across models.
    pub fn sample(&self, rng: &mut impl Rng, range_limits: [f64; 2]) -> Measurement {
        let u_return: f64 = rng.random();
        let u_mixed: f64 = rng.random();
        let u_mixed_range: f64 = rng.random();
        let n_range: f64 = rng.sample(StandardNormal);
        let n_intensity: f64 = rng.sample(StandardNormal);
        let u_intensity: f64 = rng.random();
        if u_return >= self.p_return {
            return Measurement {
                range: None,
                intensity: 0.0,
            };
        }
        let range = match self.mixed {
            Some(m) if u_mixed < m.prob => m.near + (m.far - m.near) * u_mixed_range,
            _ => self.range + self.range_sigma * n_range,
        };
        if !(range_limits[0]..=range_limits[1]).contains(&range) {
            return Measurement {
                range: None,
                intensity: 0.0,
            };
        }
        let intensity = match self.intensity {
            IntensityPrediction::Normal { mean, sigma } => mean + sigma * n_intensity,
            IntensityPrediction::Uniform { lo, hi } => lo + (hi - lo) * u_intensity,
        };
        Measurement {
            range: Some(range),
            intensity: intensity.clamp(0.0, 255.0),
        }
    }

    /// Probability that a return would fall outside `range_limits` (the laser
    /// then reports none, as [`Prediction::sample`] does).
    pub fn p_out_of_limits(&self, range_limits: [f64; 2]) -> f64 {
        let sigma = self.range_sigma.max(MIN_SIGMA_M);
        // P(N(range, sigma) outside [lo, hi]) through the complementary error function.
        let below =
            0.5 * libm::erfc((self.range - range_limits[0]) / (sigma * std::f64::consts::SQRT_2));
        let above =
            0.5 * libm::erfc((range_limits[1] - self.range) / (sigma * std::f64::consts::SQRT_2));
        let normal = (below + above).min(1.0);
        match self.mixed {
            // The mixed reading lies between two traced surfaces, inside the limits.
            Some(mx) => (1.0 - mx.prob) * normal,
            None => normal,
        }
    }

    /// Log-likelihood of the measured range (and whether it returned), for a
    /// laser reporting ranges within `range_limits`: no return is either no
    /// return or a return drawn outside the limits.
    pub fn log_likelihood(&self, m: &Measurement, range_limits: [f64; 2]) -> f64 {
        let ll = match m.range {
            None => (1.0 - self.p_return * (1.0 - self.p_out_of_limits(range_limits))).ln(),
            Some(r) => {
                let sigma = self.range_sigma.max(MIN_SIGMA_M);
                let z = (r - self.range) / sigma;
                let normal = (-0.5 * z * z).exp() / (sigma * (2.0 * std::f64::consts::PI).sqrt());
                let density = match self.mixed {
                    Some(mx) => {
                        let width = (mx.far - mx.near).max(MIN_SIGMA_M);
                        let uniform = if (mx.near..=mx.far).contains(&r) {
                            1.0 / width
                        } else {
                            0.0
                        };
                        (1.0 - mx.prob) * normal + mx.prob * uniform
                    }
                    None => normal,
                };
                (self.p_return * density).ln()
            }
        };
        if ll.is_finite() {
            ll.max(LOG_FLOOR)
        } else {
            LOG_FLOOR
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn pred() -> Prediction {
        Prediction {
            p_return: 0.8,
            range: 5.0,
            range_sigma: 0.1,
            mixed: None,
            intensity: IntensityPrediction::Normal {
                mean: 100.0,
                sigma: 2.0,
            },
        }
    }

    #[test]
    fn sampling_matches_the_prediction() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let n = 20_000;
        let draws: Vec<Measurement> = (0..n)
            .map(|_| pred().sample(&mut rng, [0.0, 12.0]))
            .collect();
        let returns: Vec<f64> = draws.iter().filter_map(|m| m.range).collect();
        let rate = returns.len() as f64 / n as f64;
        assert!((rate - 0.8).abs() < 0.01, "{rate}");
        let mean = returns.iter().sum::<f64>() / returns.len() as f64;
        let var = returns.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / returns.len() as f64;
        assert!((mean - 5.0).abs() < 0.005 && (var.sqrt() - 0.1).abs() < 0.005);
        assert!(
            draws
                .iter()
                .filter(|m| m.range.is_none())
                .all(|m| m.intensity == 0.0)
        );
    }

    #[test]
    fn log_likelihood_by_hand() {
        let p = pred();
        // At the mean: ln(0.8) - ln(0.1 sqrt(2 pi)).
        let limits = [0.0, 12.0];
        let at_mean = p.log_likelihood(
            &Measurement {
                range: Some(5.0),
                intensity: 0.0,
            },
            limits,
        );
        let expected = 0.8f64.ln() - (0.1 * (2.0 * std::f64::consts::PI).sqrt()).ln();
        assert!((at_mean - expected).abs() < 1e-12);
        let none = p.log_likelihood(
            &Measurement {
                range: None,
                intensity: 0.0,
            },
            limits,
        );
        assert!((none - 0.2f64.ln()).abs() < 1e-12);
        let sure = Prediction { p_return: 1.0, ..p };
        assert_eq!(
            sure.log_likelihood(
                &Measurement {
                    range: None,
                    intensity: 0.0
                },
                limits
            ),
            LOG_FLOOR
        );
        // A sure return 5 m out, 0.1 m of noise, a laser that reports up to
        // 5 m: half the returns fall beyond the limit, so no return has
        // probability 1/2; and at one sigma inside the limit, Phi(-1) = 0.158655.
        let none = Measurement {
            range: None,
            intensity: 0.0,
        };
        let half = sure.log_likelihood(&none, [0.0, 5.0]);
        assert!((half - 0.5f64.ln()).abs() < 1e-9, "{half}");
        let tail = sure.log_likelihood(&none, [0.0, 5.1]);
        assert!((tail - 0.158_655_25f64.ln()).abs() < 1e-6, "{tail}");
    }
}
