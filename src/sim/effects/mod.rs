//! The effect catalog of ../shared/spec/sensor-model.md, one effect per file.
//! Names and parameter names are the spec's contract.

mod glass_transmission;
mod grazing_dropout;
mod intensity_falloff;
mod latency;
mod low_reflectivity_dropout;
mod mirror_reflection;
mod mixed_pixels;
mod motion_distortion;
mod mount_offset;
mod mount_yaw;
mod normal_incidence_return;
mod random_dropout;
mod range_bias;
mod range_noise;
mod range_scale;

pub use glass_transmission::GlassTransmission;
pub use grazing_dropout::GrazingDropout;
pub use intensity_falloff::IntensityFalloff;
pub use latency::Latency;
pub use low_reflectivity_dropout::LowReflectivityDropout;
pub use mirror_reflection::MirrorReflection;
pub use mixed_pixels::MixedPixels;
pub use motion_distortion::MotionDistortion;
pub use mount_offset::MountOffset;
pub use mount_yaw::MountYaw;
pub use normal_incidence_return::NormalIncidenceReturn;
pub use random_dropout::RandomDropout;
pub use range_bias::RangeBias;
pub use range_noise::RangeNoise;
pub use range_scale::RangeScale;

/// A parameter outside its valid range.
pub(crate) fn check(ok: bool, effect: &str, what: &str) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("{effect}: {what}"))
    }
}
