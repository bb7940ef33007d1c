//! Occupancy grid speed (issue 5): cell updates per second on one core, and
//! rebuilding the before and after maps of a 5,000-frame recording (both
//! cores: the two maps are built side by side).

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mirrorscope::grid::OccupancyGrid;
use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::pipeline::{
    IncrementalMaps, MapInputs, Params, recording_geometry, run_mirrors, run_report,
};

fn grids(c: &mut Criterion) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent/corridor60.mcap");
    let rec = read_recording(&path, &TopicChoice::default(), &|_| {}).unwrap();
    let params = Params::default();
    let g = &params.grid;
    let geometry = recording_geometry(&rec, g).unwrap();
    // Every beam of every frame as (origin, end) in the map.
    let beams: Vec<([f64; 2], [f64; 2])> = (0..rec.len())
        .flat_map(|i| {
            let laser = rec.laser_pose(i).unwrap();
            rec.frames[i]
                .scan
                .returns()
                .into_iter()
                .map(move |(_, p)| ([laser.x, laser.y], laser.transform_point(p)))
        })
        .collect();
    let mut grid = OccupancyGrid::new(geometry);
    let cells: usize = beams
        .iter()
        .map(|(o, e)| grid.insert_beam(*o, *e, true, g))
        .sum();
    eprintln!(
        "corridor60: {} beams, {cells} cell updates per pass ({:.1} per beam)",
        beams.len(),
        cells as f64 / beams.len() as f64
    );
    let mut group = c.benchmark_group("grid");
    group.throughput(Throughput::Elements(cells as u64));
    group.bench_function("insert_beams", |b| {
        let mut grid = OccupancyGrid::new(geometry);
        b.iter(|| {
            for (o, e) in &beams {
                grid.insert_beam(*o, *e, true, black_box(g));
            }
        })
    });
    group.finish();

    // 5,000 frames (corridor60 cycled), its mirrors from one run.
    let mut long = rec.clone();
    long.frames = rec.frames.iter().cycle().take(5000).cloned().collect();
    let run = run_mirrors(&rec, &params);
    let report = run_report("corridor60", &rec, &run, &params);
    let inputs = MapInputs::new(&long, &report.mirrors, &report.windows, &params);
    let mut group = c.benchmark_group("rebuild_5000_frames");
    group.sample_size(10);
    group.bench_function("before_and_after", |b| {
        b.iter(|| {
            let mut maps = IncrementalMaps::new(geometry, black_box(&inputs));
            maps.advance_to(&inputs, long.len());
            (maps.before.log_odds.len(), maps.after.log_odds.len())
        })
    });
    group.finish();
}

criterion_group!(benches, grids);
criterion_main!(benches);
