//! One frame of the GUI's main view on the CPU (issue 6: under 8 ms with every
//! layer on a 720-beam recording and a 400 x 400 grid): the viewer's own
//! `main_view` run in an egui context (draw lists, painting, layout) and the
//! output tessellated into meshes, as the window does before the GPU.

use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use mirrorscope::app::{MapShown, Viewer};
use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::pipeline::{Params, Pipeline};

fn frame(c: &mut Criterion) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent/corridor60.mcap");
    let rec = Arc::new(read_recording(&path, &TopicChoice::default(), &|_| {}).unwrap());
    let mut params = Params::default();
    // About 400 x 400 cells over corridor60 (16 x 6 m with the margin): 4 cm cells
    // give 450 x 170; 2 cm, 900 x 300 (270,000 cells, more than 400 x 400).
    params.grid.resolution_m = 0.02;
    let pipeline = Arc::new(Pipeline::with_params(rec.clone(), params));
    let mut viewer = Viewer::with_finished_run(pipeline.clone());
    viewer.maps.shown = MapShown::After;
    viewer.timeline.frame = 180;
    let layers = viewer.layers.0.len();
    for k in mirrorscope::view::LayerKind::ALL {
        viewer.layers.set(k, true);
    }
    eprintln!(
        "layers on: {} (of {layers} by default)",
        viewer.layers.0.len()
    );
    let ctx = egui::Context::default();
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1280.0, 800.0),
        )),
        ..Default::default()
    };
    // Warm up: grow the maps to frame 180 once (stepping to a frame is another cost).
    // (No GPU here: the texture uploads the output asks for are dropped on purpose.)
    ctx.run_ui(input.clone(), |ui| viewer.main_view(ui, &pipeline))
        .textures_delta
        .clear();
    let mut group = c.benchmark_group("gui_frame");
    group.bench_function("main_view_all_layers_and_grid", |b| {
        b.iter(|| {
            let mut out = ctx.run_ui(black_box(input.clone()), |ui| {
                viewer.main_view(ui, &pipeline)
            });
            out.textures_delta.clear();
            ctx.tessellate(out.shapes, out.pixels_per_point).len()
        })
    });
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
