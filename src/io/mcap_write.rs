//! Writing a [`RawStore`] as an MCAP file (profile `ros2`, zstd chunks, with a
//! summary). Every message is written with the bytes it has, so channels that
//! nobody changed pass through byte for byte. The file is written next to its
//! destination under a temporary name and renamed when complete, so a failed
//! write never leaves a half-written file where the output should be.

use std::io::{BufWriter, Write};
use std::path::Path;

use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};

use super::IoError;
use crate::record::RawStore;

/// Writes `store` to `path` atomically.
pub fn write_mcap(store: &RawStore, path: &Path) -> Result<(), IoError> {
    write_mcap_with(path, &mut |writer| write_store(writer, store))
}

/// The MCAP writer `write_mcap` uses, as `body` fills it; the file is written
/// beside `path` and renamed over it when `body` and the summary succeed.
pub(crate) fn write_mcap_with(
    path: &Path,
    body: &mut dyn FnMut(&mut Writer<BufWriter<std::fs::File>>) -> mcap::McapResult<()>,
) -> Result<(), IoError> {
    let fail = |what: String| IoError::Write {
        path: path.to_path_buf(),
        what,
    };
    let tmp = super::atomic::temp_beside(path)?;
    {
        let file = tmp
            .as_file()
            .try_clone()
            .map_err(|e| IoError::os(path, e))?;
        let mut writer = WriteOptions::new()
            .profile("ros2")
            .library(concat!("mirrorscope ", env!("CARGO_PKG_VERSION")))
            .compression(Some(Compression::Zstd))
            .create(BufWriter::new(file))
            .map_err(|e| fail(e.to_string()))?;
        body(&mut writer).map_err(|e| fail(e.to_string()))?;
        writer.finish().map_err(|e| fail(e.to_string()))?;
        let mut inner = writer.into_inner();
        inner.flush().map_err(|e| IoError::os(path, e))?;
    }
    super::atomic::persist(tmp, path)
}

/// Adds `c` to `writer` (with its schema, if it has one); the channel id.
pub(crate) fn add_raw_channel<W: std::io::Write + std::io::Seek>(
    writer: &mut Writer<W>,
    c: &crate::record::RawChannel,
) -> mcap::McapResult<u16> {
    let schema_id = if c.schema_name.is_empty() && c.schema_data.is_empty() {
        0
    } else {
        writer.add_schema(&c.schema_name, &c.schema_encoding, &c.schema_data)?
    };
    writer.add_channel(schema_id, &c.topic, &c.message_encoding, &c.metadata)
}

fn write_store<W: std::io::Write + std::io::Seek>(
    writer: &mut Writer<W>,
    store: &RawStore,
) -> mcap::McapResult<()> {
    let mut ids = Vec::with_capacity(store.channels.len());
    for c in &store.channels {
        ids.push(add_raw_channel(writer, c)?);
    }
    for m in &store.messages {
        write_raw_message(writer, ids[m.channel], m)?;
    }
    Ok(())
}

/// Writes `m` on channel `channel_id` with its own sequence, times and bytes.
pub(crate) fn write_raw_message<W: std::io::Write + std::io::Seek>(
    writer: &mut Writer<W>,
    channel_id: u16,
    m: &crate::record::RawMessage,
) -> mcap::McapResult<()> {
    let header = MessageHeader {
        channel_id,
        sequence: m.sequence,
        log_time: m.log_time,
        publish_time: m.publish_time,
    };
    writer.write_to_known_channel(&header, &m.data)
}
