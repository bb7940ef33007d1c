//! One beam's disagreement between measurement and model, by kind: what the
//! GUI highlights on the current frame.

use crate::sim::{Measurement, Prediction};

/// A beam the model does not expect as measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Disagreement {
    /// The laser returned; the model gives a return under 5% chance.
    OnlyMeasured,
    /// The laser returned nothing; the model gives a return over 95% chance.
    OnlyModel,
    /// Both return, more than 3 sigma apart (outside a mixed-pixel span).
    RangeOff,
}

/// How `measured` disagrees with `prediction` (within `limits`), if it does.
pub fn disagreement(
    measured: &Measurement,
    prediction: &Prediction,
    limits: [f64; 2],
) -> Option<Disagreement> {
    let p = prediction.p_return * (1.0 - prediction.p_out_of_limits(limits));
    match measured.range {
        Some(_) if p < 0.05 => Some(Disagreement::OnlyMeasured),
        None if p > 0.95 => Some(Disagreement::OnlyModel),
        Some(r) if p >= 0.05 => {
            let sigma = prediction.range_sigma.max(0.01);
            let mixed = prediction
                .mixed
                .is_some_and(|m| m.prob > 0.0 && (m.near..=m.far).contains(&r));
            ((r - prediction.range).abs() > 3.0 * sigma && !mixed).then_some(Disagreement::RangeOff)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{IntensityPrediction, MixedRange};

    fn pred(p_return: f64, range: f64) -> Prediction {
        Prediction {
            p_return,
            range,
            range_sigma: 0.02,
            mixed: None,
            intensity: IntensityPrediction::Normal {
                mean: 100.0,
                sigma: 2.0,
            },
        }
    }

    #[test]
    fn kinds_by_hand() {
        let limits = [0.1, 10.0];
        let at = |r: Option<f64>| Measurement {
            range: r,
            intensity: 0.0,
        };
        // 5 cm off with 2 cm of noise: 2.5 sigma, agrees; 7 cm: 3.5 sigma, off.
        assert_eq!(disagreement(&at(Some(4.05)), &pred(1.0, 4.0), limits), None);
        assert_eq!(
            disagreement(&at(Some(4.07)), &pred(1.0, 4.0), limits),
            Some(Disagreement::RangeOff)
        );
        assert_eq!(
            disagreement(&at(None), &pred(1.0, 4.0), limits),
            Some(Disagreement::OnlyModel)
        );
        // A 50% dropout: either outcome is expected.
        assert_eq!(disagreement(&at(None), &pred(0.5, 4.0), limits), None);
        assert_eq!(
            disagreement(&at(Some(4.0)), &pred(0.0, 4.0), limits),
            Some(Disagreement::OnlyMeasured)
        );
        // A sure return predicted beyond the laser's reach: no return agrees.
        assert_eq!(disagreement(&at(None), &pred(1.0, 11.0), limits), None);
        // Inside a mixed-pixel span a reading between the surfaces agrees.
        let mut mixed = pred(1.0, 6.0);
        mixed.mixed = Some(MixedRange {
            prob: 0.5,
            near: 3.0,
            far: 6.0,
        });
        assert_eq!(disagreement(&at(Some(4.5)), &mixed, limits), None);
    }
}
