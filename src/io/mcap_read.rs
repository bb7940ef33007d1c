//! Reading every message of an MCAP file into a [`RawStore`].
//!
//! Indexed through the summary when there is one; otherwise (a recording cut
//! short) linearly, keeping every complete message, with a warning. Every
//! length read from the file is capped by the file's size, so no corrupt
//! length can make the reader allocate what the file cannot hold.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use mcap::sans_io::indexed_reader::{
    IndexedReadEvent, IndexedReader, IndexedReaderOptions, ReadOrder,
};
use mcap::sans_io::{LinearReaderOptions, MessageReadEvent, MessageReader};
use mcap::{Channel, Summary};

use super::IoError;
use crate::record::{RawChannel, RawMessage, RawStore};

/// What reading produced: all messages, and what was wrong but recovered.
#[derive(Debug, Default)]
pub struct RawRead {
    /// Channels and messages in file order.
    pub store: RawStore,
    /// Recovered problems (truncation, a damaged summary), each a sentence.
    pub warnings: Vec<String>,
}

/// Reads an MCAP held in memory (usually a memory map). `progress` gets the
/// fraction of the file read so far.
pub fn read_mcap_bytes(
    bytes: &[u8],
    path: &Path,
    progress: &dyn Fn(f32),
) -> Result<RawRead, IoError> {
    read_mcap_bytes_with(bytes, path, progress, &mut |_| {})
}

/// Like [`read_mcap_bytes`], and shows `so_far` the messages read up to each
/// chunk boundary (every few megabytes when reading linearly), so a caller can
/// show the beginning of a large file before the rest is read.
pub fn read_mcap_bytes_with(
    bytes: &[u8],
    path: &Path,
    progress: &dyn Fn(f32),
    so_far: &mut dyn FnMut(&RawStore),
) -> Result<RawRead, IoError> {
    // The mcap crate indexes slices with lengths it read from the file in a
    // few places (an attachment whose header outruns its record, found by the
    // fuzzer): a panic there is a corrupt file, said as one.
    super::panic_guard::guarded(path, || read_unguarded(bytes, path, progress, so_far))
}

fn read_unguarded(
    bytes: &[u8],
    path: &Path,
    progress: &dyn Fn(f32),
    so_far: &mut dyn FnMut(&RawStore),
) -> Result<RawRead, IoError> {
    if bytes.len() < mcap::MAGIC.len() || bytes[..mcap::MAGIC.len()] != *mcap::MAGIC {
        return Err(IoError::NotMcap {
            path: path.to_path_buf(),
        });
    }
    let mut warnings = Vec::new();
    match Summary::read(bytes) {
        Ok(Some(summary)) if !summary.chunk_indexes.is_empty() => {
            match read_indexed(bytes, &summary, progress, so_far) {
                Ok(store) => return Ok(RawRead { store, warnings }),
                Err(e) => warnings.push(format!(
                    "{}: the index is damaged ({e}); read linearly instead",
                    path.display()
                )),
            }
        }
        Ok(Some(_)) => {}
        Ok(None) => warnings.push(format!(
            "{}: has no summary section (a recording cut short?); reading every complete message",
            path.display()
        )),
        Err(e) => warnings.push(format!(
            "{}: no readable summary ({e}); the file was probably cut short, reading every complete message",
            path.display()
        )),
    }
    let (store, error) = read_linear(bytes, progress, so_far);
    if let Some(e) = error {
        if store.messages.is_empty() && store.channels.is_empty() {
            return Err(IoError::Mcap {
                path: path.to_path_buf(),
                what: e,
            });
        }
        warnings.push(format!(
            "{}: reading stopped at a damaged or missing part ({e}); kept the {} complete messages before it",
            path.display(),
            store.messages.len()
        ));
    }
    Ok(RawRead { store, warnings })
}

/// Maps mcap channel ids to store indices, creating store channels on first sight.
#[derive(Default)]
struct ChannelTable {
    by_id: HashMap<u16, usize>,
}

impl ChannelTable {
    fn index(&mut self, store: &mut RawStore, channel: &Arc<Channel<'_>>) -> usize {
        if let Some(&i) = self.by_id.get(&channel.id) {
            return i;
        }
        let (schema_name, schema_encoding, schema_data) = match &channel.schema {
            Some(s) => (s.name.clone(), s.encoding.clone(), s.data.to_vec()),
            None => (String::new(), String::new(), Vec::new()),
        };
        store.channels.push(RawChannel {
            topic: channel.topic.clone(),
            schema_name,
            schema_encoding,
            schema_data,
            message_encoding: channel.message_encoding.clone(),
            metadata: channel.metadata.clone(),
        });
        let i = store.channels.len() - 1;
        self.by_id.insert(channel.id, i);
        i
    }
}

/// The longest record or decompressed chunk the readers accept, for a file of
/// `file_len` bytes: a corrupt length past it is an error rather than an
/// allocation that aborts the process. A record is never longer than the
/// file, but a chunk decompresses to many times its size (a scan of constant
/// ranges compresses over 1000-fold), so the bound is the file or 1 GiB,
/// whichever is larger.
fn record_length_limit(file_len: usize) -> usize {
    file_len.max(1 << 30)
}

fn read_indexed(
    bytes: &[u8],
    summary: &Summary,
    progress: &dyn Fn(f32),
    so_far: &mut dyn FnMut(&RawStore),
) -> Result<RawStore, String> {
    let options = IndexedReaderOptions::new()
        .with_order(ReadOrder::File)
        .with_record_length_limit(record_length_limit(bytes.len()));
    let mut reader =
        IndexedReader::new_with_options(summary, options).map_err(|e| e.to_string())?;
    let mut store = RawStore::default();
    let mut table = ChannelTable::default();
    // Channels in id order, so the store's channel order does not depend on hashing.
    let mut ids: Vec<u16> = summary.channels.keys().copied().collect();
    ids.sort_unstable();
    for id in ids {
        table.index(&mut store, &summary.channels[&id]);
    }
    let total = bytes.len().max(1) as f32;
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| e.to_string())? {
            IndexedReadEvent::ReadChunkRequest { offset, length } => {
                // File order: every message of the chunks before this one has been yielded.
                if !store.messages.is_empty() {
                    so_far(&store);
                }
                let start =
                    usize::try_from(offset).map_err(|_| "chunk offset overflows".to_string())?;
                let end = start
                    .checked_add(length)
                    .filter(|&end| end <= bytes.len())
                    .ok_or_else(|| {
                        format!("chunk at {offset} of {length} bytes runs past the end")
                    })?;
                reader
                    .insert_chunk_record_data(offset, &bytes[start..end])
                    .map_err(|e| e.to_string())?;
                progress(end as f32 / total);
            }
            IndexedReadEvent::Message { header, data } => {
                let channel = summary
                    .channels
                    .get(&header.channel_id)
                    .ok_or_else(|| format!("message on unknown channel {}", header.channel_id))?;
                let index = table.index(&mut store, channel);
                store.messages.push(RawMessage {
                    channel: index,
                    sequence: header.sequence,
                    log_time: header.log_time,
                    publish_time: header.publish_time,
                    data: data.to_vec(),
                });
            }
        }
    }
    Ok(store)
}

/// How much to read linearly between looks at what was read so far.
const LINEAR_PARTIAL_BYTES: usize = 4 << 20;

/// Reads records front to back; returns what was complete and the error that stopped it.
fn read_linear(
    bytes: &[u8],
    progress: &dyn Fn(f32),
    so_far: &mut dyn FnMut(&RawStore),
) -> (RawStore, Option<String>) {
    let options =
        LinearReaderOptions::default().with_record_length_limit(record_length_limit(bytes.len()));
    let mut reader = MessageReader::new_with_options(options);
    let mut store = RawStore::default();
    let mut table = ChannelTable::default();
    let mut pos = 0usize;
    let total = bytes.len().max(1) as f32;
    let mut last_report = 0usize;
    let mut last_partial = 0usize;
    while let Some(event) = reader.next_event() {
        match event {
            Ok(MessageReadEvent::ReadRequest(need)) => {
                let n = need.min(bytes.len() - pos);
                reader.insert(n).copy_from_slice(&bytes[pos..pos + n]);
                reader.notify_read(n);
                pos += n;
                if pos - last_report > 1 << 20 {
                    progress(pos as f32 / total);
                    last_report = pos;
                }
                if pos - last_partial > LINEAR_PARTIAL_BYTES && !store.messages.is_empty() {
                    so_far(&store);
                    last_partial = pos;
                }
            }
            Ok(MessageReadEvent::Message(message)) => {
                let index = table.index(&mut store, &message.channel);
                store.messages.push(RawMessage {
                    channel: index,
                    sequence: message.sequence,
                    log_time: message.log_time,
                    publish_time: message.publish_time,
                    data: message.data.into_owned(),
                });
            }
            Err(e) => return (store, Some(e.to_string())),
        }
    }
    (store, None)
}
