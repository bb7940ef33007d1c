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
    /// Whether the messages came through the summary's index (else read
    /// linearly): reading the file again the same way gives the same messages.
    pub indexed: bool,
}

/// Where a reader puts what it reads, in file order.
pub(crate) trait Sink {
    /// A channel met for the first time; its index among the sink's channels.
    fn channel(&mut self, channel: RawChannel) -> usize;
    /// The next message; an error stops the reading.
    fn message(&mut self, message: RawMessage) -> Result<(), String>;
    /// Every message before this point has been given (a chunk boundary).
    fn boundary(&mut self) {}
    /// The messages that follow come from the chunk record at `offset`, `length` bytes.
    fn chunk(&mut self, _offset: u64, _length: usize) {}
}

/// Collects into a store, showing `so_far` the store at each boundary.
struct StoreSink<'a> {
    store: RawStore,
    so_far: &'a mut dyn FnMut(&RawStore),
}

impl Sink for StoreSink<'_> {
    fn channel(&mut self, channel: RawChannel) -> usize {
        self.store.channels.push(channel);
        self.store.channels.len() - 1
    }
    fn message(&mut self, message: RawMessage) -> Result<(), String> {
        self.store.messages.push(message);
        Ok(())
    }
    fn boundary(&mut self) {
        if !self.store.messages.is_empty() {
            (self.so_far)(&self.store);
        }
    }
}

/// The bytes of a file, read where the reader asks.
pub(crate) trait Source {
    /// The file's length.
    fn len(&self) -> usize;
    /// Fills `out` with the bytes from `offset` on (all of them, or an error).
    fn read_at(&self, offset: usize, out: &mut [u8]) -> Result<(), String>;
}

/// A file held in memory (a memory map) as a [`Source`].
struct Slice<'a>(&'a [u8]);

impl Source for Slice<'_> {
    fn len(&self) -> usize {
        self.0.len()
    }
    fn read_at(&self, offset: usize, out: &mut [u8]) -> Result<(), String> {
        let end = offset
            .checked_add(out.len())
            .filter(|&end| end <= self.0.len())
            .ok_or_else(|| format!("{} bytes at {offset} run past the end", out.len()))?;
        out.copy_from_slice(&self.0[offset..end]);
        Ok(())
    }
}

/// A file read with positioned reads: what was read is not kept (a memory
/// map would keep every page it touched resident, the whole file by the end).
pub(crate) struct FileSource {
    file: std::fs::File,
    len: usize,
}

impl FileSource {
    /// Opens `path`.
    pub(crate) fn open(path: &Path) -> Result<FileSource, IoError> {
        let file = super::open_file(path)?;
        let len = file.metadata().map_err(|e| IoError::os(path, e))?.len();
        let len = usize::try_from(len).map_err(|_| IoError::Mcap {
            path: path.to_path_buf(),
            what: "the file is larger than this machine can address".into(),
        })?;
        Ok(FileSource { file, len })
    }

    /// The summary section, read through a memory map of the file's end (dropped here).
    pub(crate) fn summary(&self) -> Result<Option<Summary>, String> {
        // SAFETY: read only; a file changed underneath gives garbage bytes,
        // which the reader treats as corrupt data (every length is checked).
        let map = unsafe { memmap2::Mmap::map(&self.file) }.map_err(|e| e.to_string())?;
        Summary::read(&map).map_err(|e| e.to_string())
    }
}

impl Source for FileSource {
    fn len(&self) -> usize {
        self.len
    }
    fn read_at(&self, offset: usize, out: &mut [u8]) -> Result<(), String> {
        use std::os::unix::fs::FileExt;
        self.file
            .read_exact_at(out, offset as u64)
            .map_err(|e| format!("{} bytes at {offset}: {e}", out.len()))
    }
}

/// Reads the messages of an MCAP into `sink` the way a first read did
/// (`indexed`: [`RawRead::indexed`]), with no fallback: the sink has already
/// been given what it was given. What `run` uses to read a file again
/// without holding it.
pub(crate) fn stream_mcap(
    src: &FileSource,
    path: &Path,
    indexed: bool,
    sink: &mut dyn Sink,
) -> Result<(), IoError> {
    let fail = |what: String| IoError::Mcap {
        path: path.to_path_buf(),
        what,
    };
    super::panic_guard::guarded(path, || {
        if indexed {
            let summary = src
                .summary()
                .map_err(fail)?
                .ok_or_else(|| fail("the summary is gone".into()))?;
            read_indexed(src, &summary, &|_| {}, sink).map_err(fail)
        } else {
            // A linear read stops at the first damaged record, as the first read did.
            match read_linear(src, &|_| {}, sink) {
                Err(LinearStop::Refused(e)) => Err(fail(e)),
                Ok(()) | Err(LinearStop::Damaged(_)) => Ok(()),
            }
        }
    })
}

/// Why a linear read stopped before the end of the file.
enum LinearStop {
    /// A damaged or missing record: the read ends there, keeping what came before.
    Damaged(String),
    /// The sink refused a message, or the file could not be read: an error.
    Refused(String),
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
            let mut sink = StoreSink {
                store: RawStore::default(),
                so_far: &mut *so_far,
            };
            match read_indexed(&Slice(bytes), &summary, progress, &mut sink) {
                Ok(()) => {
                    return Ok(RawRead {
                        store: sink.store,
                        warnings,
                        indexed: true,
                    });
                }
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
    let mut sink = StoreSink {
        store: RawStore::default(),
        so_far,
    };
    let error = match read_linear(&Slice(bytes), progress, &mut sink) {
        Ok(()) => None,
        Err(LinearStop::Damaged(e) | LinearStop::Refused(e)) => Some(e),
    };
    let store = sink.store;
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
    Ok(RawRead {
        store,
        warnings,
        indexed: false,
    })
}

/// Maps mcap channel ids to store indices, creating store channels on first sight.
#[derive(Default)]
struct ChannelTable {
    by_id: HashMap<u16, usize>,
}

impl ChannelTable {
    fn index(&mut self, sink: &mut dyn Sink, channel: &Arc<Channel<'_>>) -> usize {
        if let Some(&i) = self.by_id.get(&channel.id) {
            return i;
        }
        let (schema_name, schema_encoding, schema_data) = match &channel.schema {
            Some(s) => (s.name.clone(), s.encoding.clone(), s.data.to_vec()),
            None => (String::new(), String::new(), Vec::new()),
        };
        let i = sink.channel(RawChannel {
            topic: channel.topic.clone(),
            schema_name,
            schema_encoding,
            schema_data,
            message_encoding: channel.message_encoding.clone(),
            metadata: channel.metadata.clone(),
        });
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
pub(crate) fn record_length_limit(file_len: usize) -> usize {
    file_len.max(1 << 30)
}

pub(crate) fn read_indexed(
    src: &dyn Source,
    summary: &Summary,
    progress: &dyn Fn(f32),
    sink: &mut dyn Sink,
) -> Result<(), String> {
    let options = IndexedReaderOptions::new()
        .with_order(ReadOrder::File)
        .with_record_length_limit(record_length_limit(src.len()));
    let mut reader =
        IndexedReader::new_with_options(summary, options).map_err(|e| e.to_string())?;
    let mut chunk = Vec::new();
    let mut table = ChannelTable::default();
    // Channels in id order, so the store's channel order does not depend on hashing.
    let mut ids: Vec<u16> = summary.channels.keys().copied().collect();
    ids.sort_unstable();
    for id in ids {
        table.index(sink, &summary.channels[&id]);
    }
    let total = src.len().max(1) as f32;
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| e.to_string())? {
            IndexedReadEvent::ReadChunkRequest { offset, length } => {
                // File order: every message of the chunks before this one has been yielded.
                sink.boundary();
                let start =
                    usize::try_from(offset).map_err(|_| "chunk offset overflows".to_string())?;
                let end = start
                    .checked_add(length)
                    .filter(|&end| end <= src.len())
                    .ok_or_else(|| {
                        format!("chunk at {offset} of {length} bytes runs past the end")
                    })?;
                chunk.resize(length, 0);
                src.read_at(start, &mut chunk)?;
                sink.chunk(offset, length);
                reader
                    .insert_chunk_record_data(offset, &chunk)
                    .map_err(|e| e.to_string())?;
                progress(end as f32 / total);
            }
            IndexedReadEvent::Message { header, data } => {
                let channel = summary
                    .channels
                    .get(&header.channel_id)
                    .ok_or_else(|| format!("message on unknown channel {}", header.channel_id))?;
                let index = table.index(sink, channel);
                sink.message(RawMessage {
                    channel: index,
                    sequence: header.sequence,
                    log_time: header.log_time,
                    publish_time: header.publish_time,
                    data: data.to_vec(),
                })?;
            }
        }
    }
    Ok(())
}

/// How much to read linearly between looks at what was read so far.
const LINEAR_PARTIAL_BYTES: usize = 4 << 20;

/// Reads records front to back into `sink`; the error that stopped it, if one did.
fn read_linear(
    src: &dyn Source,
    progress: &dyn Fn(f32),
    sink: &mut dyn Sink,
) -> Result<(), LinearStop> {
    let options =
        LinearReaderOptions::default().with_record_length_limit(record_length_limit(src.len()));
    let mut reader = MessageReader::new_with_options(options);
    let mut table = ChannelTable::default();
    let mut pos = 0usize;
    let total = src.len().max(1) as f32;
    let mut last_report = 0usize;
    let mut last_partial = 0usize;
    while let Some(event) = reader.next_event() {
        match event {
            Ok(MessageReadEvent::ReadRequest(need)) => {
                let n = need.min(src.len() - pos);
                src.read_at(pos, reader.insert(n))
                    .map_err(LinearStop::Refused)?;
                reader.notify_read(n);
                pos += n;
                if pos - last_report > 1 << 20 {
                    progress(pos as f32 / total);
                    last_report = pos;
                }
                if pos - last_partial > LINEAR_PARTIAL_BYTES {
                    sink.boundary();
                    last_partial = pos;
                }
            }
            Ok(MessageReadEvent::Message(message)) => {
                let index = table.index(sink, &message.channel);
                let m = RawMessage {
                    channel: index,
                    sequence: message.sequence,
                    log_time: message.log_time,
                    publish_time: message.publish_time,
                    data: message.data.into_owned(),
                };
                sink.message(m).map_err(LinearStop::Refused)?;
            }
            Err(e) => return Err(LinearStop::Damaged(e.to_string())),
        }
    }
    Ok(())
}
