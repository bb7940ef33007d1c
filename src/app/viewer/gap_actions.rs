//! What the model-gap panel asks of the viewer: a model to replay through,
//! or a laser calibration to detect with.

use super::Viewer;

impl Viewer {
    /// Makes `model` the current sensor model: saved beside the exports (the
    /// Simulate panel names models by file) and the recording replayed through it.
    pub fn apply_model(&mut self, model: crate::sim::SensorModel) {
        let path = self
            .export_dir
            .join(format!("{}_model.toml", self.export_stem()));
        // Applied again on this frame (after another run of the workflow):
        // beside the last one, which an earlier replay was labelled with.
        let path = match crate::io::write_new_or_same(&path, model.to_toml_string().as_bytes()) {
            Ok(p) => p,
            Err(e) => {
                self.gap.message = Some(e.to_string());
                return;
            }
        };
        self.simulate.model_path = path.display().to_string();
        self.gap.message = Some(format!(
            "applied: {} (replaying through it)",
            path.display()
        ));
        if let (Some(p), Some(ctx)) = (self.pipeline().cloned(), self.repaint_ctx.clone()) {
            self.simulate
                .start_replay(p.recording().clone(), move || ctx.request_repaint());
        }
    }

    /// Detects with the laser calibrated by `c` (what the model-gap workflow
    /// found): the parameter panel's laser section (an edit Undo takes
    /// back, made at `now`, seconds), then a rerun.
    pub fn calibrate_laser(&mut self, c: crate::record::LaserCalibration, now: f64) {
        let mut calibrated = self.params.params.clone();
        calibrated.laser = c;
        self.params.set(calibrated, now);
        self.gap.message = Some(format!(
            "detecting with the laser {} (Parameters, Laser)",
            c.describe()
        ));
        if let Some(p) = self.pipeline().cloned() {
            self.replace(p);
        }
    }
}
