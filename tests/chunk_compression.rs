//! zstd, lz4 and uncompressed chunks (and no chunks at all) read the same.

use std::io::BufWriter;
use std::path::Path;

use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::record::RawStore;

fn write_with(store: &RawStore, path: &Path, compression: Option<mcap::Compression>, chunks: bool) {
    let file = BufWriter::new(std::fs::File::create(path).unwrap());
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .compression(compression)
        .use_chunks(chunks)
        .chunk_size(Some(64 * 1024))
        .create(file)
        .unwrap();
    let mut ids = Vec::new();
    for c in &store.channels {
        let s = w
            .add_schema(&c.schema_name, &c.schema_encoding, &c.schema_data)
            .unwrap();
        ids.push(
            w.add_channel(s, &c.topic, &c.message_encoding, &c.metadata)
                .unwrap(),
        );
    }
    for m in &store.messages {
        let header = mcap::records::MessageHeader {
            channel_id: ids[m.channel],
            sequence: m.sequence,
            log_time: m.log_time,
            publish_time: m.publish_time,
        };
        w.write_to_known_channel(&header, &m.data).unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn every_chunk_kind_gives_the_same_frames() {
    let src =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent/corridor60.mcap");
    let rec = read_recording(&src, &TopicChoice::default(), &|_| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (name, compression, chunks) in [
        ("lz4", Some(mcap::Compression::Lz4), true),
        ("none", None, true),
        ("unchunked", None, false),
    ] {
        let path = dir.path().join(format!("{name}.mcap"));
        write_with(&rec.raw, &path, compression, chunks);
        let back = read_recording(&path, &TopicChoice::default(), &|_| {}).unwrap();
        assert!(back.frames == rec.frames, "{name}: frames differ");
        assert!(back.world == rec.world, "{name}: world differs");
    }
}
