//! Arbitrary scans through every per-frame detector and the correction: the
//! bytes give the geometry (angle_min, increment, range limits) and the
//! ranges and intensities (any f32, NaN and infinities included).
#![no_main]
use libfuzzer_sys::fuzz_target;
use mirrorscope::record::Scan;

fn f32_at(data: &[u8], k: usize) -> f32 {
    let b = data.get(4 * k..4 * k + 4).unwrap_or(&[0, 0, 0, 0]);
    f32::from_le_bytes([b[0], b[1], b[2], b[3]])
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 16 {
        return;
    }
    let n = (data.len() - 16) / 8;
    let scan = Scan {
        angle_min: f32_at(data, 0),
        angle_increment: f32_at(data, 1),
        range_min: f32_at(data, 2),
        range_max: f32_at(data, 3),
        ranges: (0..n).map(|k| f32_at(data, 4 + k)).collect(),
        intensities: (0..n).map(|k| f32_at(data, 4 + n + k)).collect(),
        ..Default::default()
    };
    let params = mirrorscope::pipeline::Params::default();
    let zhu = mirrorscope::detect::zhu::detect_segments(&scan, &params.zhu);
    let yw = mirrorscope::detect::yang_wang::predict(&scan, &params.yang_wang);
    let _ = mirrorscope::detect::zhu::reference::detect_reference(&scan, &params.zhu);
    let _ = mirrorscope::detect::yang_wang::reference::predict_reference(&scan, &params.yang_wang);
    let _ = mirrorscope::pipeline::frame_observations(
        mirrorscope::pipeline::DetectorKind::Fused,
        &scan,
        &zhu,
        &yw,
        &params,
    );
    let mirrors = [[[1.0, -1.0], [1.0, 1.0]], [[-2.0, 0.5], [0.5, -2.0]]];
    let _ = mirrorscope::correct::cut_scan(&scan, &mirrors);
});
