use mirrorscope::detect::yang_wang::{YangWangParams, predict, reference::predict_reference};
use mirrorscope::io::{TopicChoice, read_recording};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let with_ref = args.iter().any(|a| a == "ref");
    let params = YangWangParams::default();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for file in [
        "../shared/data/independent/corridor60.mcap",
        "../shared/data/independent/box4.mcap",
        "recordings/lab.mcap",
        "recordings/zhu_box.mcap",
        "recordings/zhu_classroom.mcap",
        "recordings/zhu_facing.mcap",
    ] {
        let rec = read_recording(&root.join(file), &TopicChoice::default(), &|_| {}).unwrap();
        let scans: Vec<_> = rec.frames.iter().map(|f| &f.scan).collect();
        let mut best = f64::MAX;
        for _ in 0..15 {
            let t = Instant::now();
            let n: usize = scans
                .iter()
                .map(|s| predict(black_box(s), &params).len())
                .sum();
            black_box(n);
            best = best.min(t.elapsed().as_secs_f64());
        }
        let mut rbest = f64::NAN;
        if with_ref {
            rbest = f64::MAX;
            for _ in 0..3 {
                let t = Instant::now();
                let n: usize = scans
                    .iter()
                    .map(|s| predict_reference(black_box(s), &params).len())
                    .sum();
                black_box(n);
                rbest = rbest.min(t.elapsed().as_secs_f64());
            }
        }
        let name = Path::new(file)
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .to_string();
        println!(
            "{name:14} fast {:7.3} ms ({:5.2} us/frame)  ref {:8.2} ms  ratio {:5.1}",
            best * 1e3,
            best * 1e6 / scans.len() as f64,
            rbest * 1e3,
            rbest / best
        );
    }
}
