//! Loading speed: LaserScan decoding and whole-file reading, in bytes of MCAP per second.
//!
//! `cargo bench --bench loading`; figures go to BENCHMARKS.md.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mirrorscope::io::ros::{LaserScanMsg, decode_cdr};
use mirrorscope::io::{TopicChoice, assemble, read_mcap_bytes};

fn corridor_bytes() -> Vec<u8> {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent/corridor60.mcap");
    std::fs::read(path).expect("../shared/data/independent/corridor60.mcap")
}

fn loading(c: &mut Criterion) {
    let bytes = corridor_bytes();
    let path = Path::new("corridor60.mcap");
    let raw = read_mcap_bytes(&bytes, path, &|_| {}).unwrap();
    let scan_channel = raw.store.channel_by_topic("/scan").unwrap();
    let scans: Vec<&[u8]> = raw
        .store
        .messages_of(scan_channel)
        .map(|m| m.data.as_slice())
        .collect();
    let scan_bytes: usize = scans.iter().map(|s| s.len()).sum();

    let mut group = c.benchmark_group("loading");
    group.sample_size(20);
    // CDR decoding of the 399 LaserScan messages (720 beams with intensities).
    group.throughput(Throughput::Bytes(scan_bytes as u64));
    group.bench_function("decode_laserscan_720", |b| {
        b.iter(|| {
            for s in &scans {
                black_box(decode_cdr::<LaserScanMsg>(s).unwrap());
            }
        })
    });
    // Whole file from memory: index, zstd chunks, every message, then frames and poses.
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    group.bench_function("read_and_assemble_corridor60", |b| {
        b.iter(|| {
            let raw = read_mcap_bytes(black_box(&bytes), path, &|_| {}).unwrap();
            black_box(assemble(raw.store, path, &TopicChoice::default(), raw.warnings).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, loading);
criterion_main!(benches);
