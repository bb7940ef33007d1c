//! Recordings read a pass at a time: the frames with their poses, sonar and
//! every scan's metadata are held, the scans' ranges and intensities are not;
//! each pass over the frames reads them from the file again, chunk by chunk,
//! so memory does not grow with the recording's length.
//!
//! Only an MCAP with a readable index whose scans are in stamp order in the
//! file can be read so (the frames are then the scans in file order); any
//! other file is read whole ([`super::read_recording`]).

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};

use super::IoError;
use super::assemble::{ScanDecoder, TopicChoice, assemble_with, choose_scan_channel};
use super::mcap_read::{FileSource, Sink};
use crate::record::{RawChannel, RawMessage, RawStore, Recording, Scan, ScanSource};

/// Scans a pass holds at once, decoded ahead of the one being used.
const READ_AHEAD: usize = 64;

/// A recording whose scans stay in its file (see the module's doc).
#[derive(Debug)]
pub struct ScanFile {
    path: PathBuf,
    /// The scan channel's number in a read of the file.
    channel: usize,
    /// Its id in the file.
    channel_id: Option<u16>,
    topic: String,
    frames: usize,
    /// The chunk records (offset, length), in the order read.
    chunks: Vec<(u64, usize)>,
    /// Per frame: its chunk and which of the chunk's usable scans it is.
    locations: Vec<(u32, u32)>,
    has_intensities: bool,
    /// Whether the laser is mounted upside down (its scans turned over as read).
    upside_down: bool,
}

/// Opens `path` for passes: the recording without its scans' ranges and
/// intensities, and where to read them; `None` when the file cannot be read so
/// (not an indexed MCAP, a damaged index, scans out of stamp order), and
/// [`super::read_recording`] must read it whole.
pub fn open_streamed(
    path: &Path,
    topics: &TopicChoice,
    progress: &dyn Fn(f32),
) -> Result<Option<(Recording, ScanFile)>, IoError> {
    open_streamed_with(path, topics, progress, None)
}

/// [`open_streamed`], handing `first` a recording of the file's first chunk
/// (its scans held) as soon as that is read, so a viewer shows it at once.
fn open_streamed_with<'a>(
    path: &'a Path,
    topics: &'a TopicChoice,
    progress: &dyn Fn(f32),
    first: Option<&'a mut dyn FnMut(Recording)>,
) -> Result<Option<(Recording, ScanFile)>, IoError> {
    if super::FileKind::of(path) != super::FileKind::Mcap {
        return Ok(None);
    }
    let src = FileSource::open(path)?;
    let Ok(Some(summary)) = src.summary() else {
        return Ok(None);
    };
    if summary.chunk_indexes.is_empty() {
        return Ok(None);
    }
    let mut sink = IndexSink {
        path,
        topics,
        store: RawStore::default(),
        scans: None,
        failure: None,
        chunks: Vec::new(),
        locations: Vec::new(),
        in_chunk: 0,
        first,
    };
    let read = super::panic_guard::guarded(path, || {
        super::mcap_read::read_indexed(&src, &summary, progress, &mut sink).map_err(|what| {
            IoError::Mcap {
                path: path.to_path_buf(),
                what,
            }
        })
    });
    if let Some(e) = sink.failure.take() {
        return Err(e);
    }
    if read.is_err() {
        // A damaged index: the whole read says so and reads linearly.
        return Ok(None);
    }
    let IndexSink {
        store,
        scans,
        chunks,
        locations,
        ..
    } = sink;
    // A file of one chunk: the beginning was never handed over, and its scans are whole.
    let scans = scans.map(|(c, mut d)| {
        d.strip_from_now();
        (c, d)
    });
    let (channel, scans) = match scans {
        Some(s) => s,
        None => {
            let channel = choose_scan_channel(&store, path, topics)?;
            let topic = store.channels[channel].topic.clone();
            (channel, ScanDecoder::new(path, &topic, true))
        }
    };
    if scans
        .frames
        .windows(2)
        .any(|w| w[1].stamp_ns < w[0].stamp_ns)
    {
        return Ok(None);
    }
    let topic = store.channels[channel].topic.clone();
    let has_intensities = scans.saw_intensities;
    let counts: Vec<usize> = (0..store.channels.len())
        .map(|c| {
            if c == channel {
                scans.messages()
            } else {
                store.count_of(c)
            }
        })
        .collect();
    // The reader numbers the summary's channels in id order: the scan channel's id.
    let mut ids: Vec<u16> = summary.channels.keys().copied().collect();
    ids.sort_unstable();
    let channel_id = ids.get(channel).copied();
    // The reader asked for each chunk's compressed data; a chunk read by itself
    // is its whole record (opcode, length, header, data).
    let chunks = chunks
        .iter()
        .map(|&(offset, length)| {
            summary
                .chunk_indexes
                .iter()
                .find(|c| c.compressed_data_offset().ok() == Some(offset))
                .and_then(|c| Some((c.chunk_start_offset, usize::try_from(c.chunk_length).ok()?)))
                .unwrap_or((offset, length))
        })
        .collect();
    let mut recording = assemble_with(store, path, topics, Vec::new(), scans)?;
    // The pass-through reads the file again, as the scans are.
    recording.raw.messages = Vec::new();
    recording.raw.released_counts = Some(counts);
    recording.raw_indexed = true;
    progress(1.0);
    let frames = recording.len();
    let upside_down = recording.laser_upside_down;
    Ok(Some((
        recording,
        ScanFile {
            path: path.to_path_buf(),
            channel,
            channel_id,
            topic,
            frames,
            chunks,
            locations,
            has_intensities,
            upside_down,
        },
    )))
}

/// The first read: every message but the scans kept, the scans decoded and stripped.
struct IndexSink<'a> {
    path: &'a Path,
    topics: &'a TopicChoice,
    store: RawStore,
    /// The scan channel and its decoder, chosen at the first message (every
    /// channel of an indexed file is known by then).
    scans: Option<(usize, ScanDecoder)>,
    failure: Option<IoError>,
    /// The chunks' compressed data read, in order.
    chunks: Vec<(u64, usize)>,
    /// Per frame: its chunk (in `chunks`) and which of that chunk's usable scans it is.
    locations: Vec<(u32, u32)>,
    /// Usable scans in the current chunk so far.
    in_chunk: u32,
    /// Who wants the beginning at once; until it has it, scans are kept whole.
    first: Option<&'a mut dyn FnMut(Recording)>,
}

impl IndexSink<'_> {
    /// Hands the recording read so far to `first`, once it has a frame.
    fn deliver_beginning(&mut self) {
        let Some((_, decoder)) = &mut self.scans else {
            return;
        };
        if self.first.is_none() || decoder.frames.is_empty() {
            return;
        }
        let partial = assemble_with(
            self.store.clone(),
            self.path,
            self.topics,
            Vec::new(),
            decoder.clone(),
        );
        decoder.strip_from_now();
        if let (Ok(partial), Some(first)) = (partial, self.first.take()) {
            first(partial);
        }
    }
}

impl Sink for IndexSink<'_> {
    fn channel(&mut self, channel: RawChannel) -> usize {
        self.store.channels.push(channel);
        self.store.channels.len() - 1
    }

    fn chunk(&mut self, offset: u64, length: usize) {
        self.chunks.push((offset, length));
        self.in_chunk = 0;
    }

    fn boundary(&mut self) {
        self.deliver_beginning();
    }

    fn message(&mut self, message: RawMessage) -> Result<(), String> {
        if self.scans.is_none() {
            match choose_scan_channel(&self.store, self.path, self.topics) {
                Ok(c) => {
                    let topic = self.store.channels[c].topic.clone();
                    let strip = self.first.is_none();
                    self.scans = Some((c, ScanDecoder::new(self.path, &topic, strip)));
                }
                Err(e) => {
                    self.failure = Some(e);
                    return Err("no scan topic".into());
                }
            }
        }
        match &mut self.scans {
            Some((c, decoder)) if *c == message.channel => {
                if decoder.push(&message).is_some() {
                    let chunk = self.chunks.len().saturating_sub(1) as u32;
                    self.locations.push((chunk, self.in_chunk));
                    self.in_chunk += 1;
                }
            }
            _ => self.store.messages.push(message),
        }
        Ok(())
    }
}

impl ScanFile {
    /// A decoder of this file's scans, decoding them as the first read did.
    fn decoder(&self) -> ScanDecoder {
        let mut decoder = ScanDecoder::new(&self.path, &self.topic, false);
        decoder.upside_down = self.upside_down;
        decoder
    }

    /// A pass over the scans: `(frame, scan)` for every frame in order, read
    /// from the file by a thread a few scans ahead. An error reading the file
    /// ends the pass early and is kept in [`ScanPass::error`].
    pub fn pass(&self) -> ScanPass {
        let (tx, rx) = sync_channel(READ_AHEAD);
        let error = Arc::new(Mutex::new(None));
        let (path, slot) = (self.path.clone(), error.clone());
        let decoder = self.decoder();
        let channel = self.channel;
        let reader = std::thread::spawn(move || {
            let mut sink = ScanSink {
                channels: 0,
                channel,
                decoder,
                tx,
            };
            if let Err(e) = super::stream_raw(&path, true, &mut sink)
                && let Ok(mut slot) = slot.lock()
            {
                slot.get_or_insert(e);
            }
        });
        ScanPass {
            rx,
            next: 0,
            frames: self.frames,
            path: self.path.clone(),
            error,
            reader: Some(reader),
        }
    }
}

/// The second and later reads: the scans decoded as the first read decoded them.
struct ScanSink {
    /// Channels given so far (the reader numbers them in the first read's order).
    channels: usize,
    /// The scan channel's number.
    channel: usize,
    decoder: ScanDecoder,
    tx: SyncSender<Scan>,
}

impl Sink for ScanSink {
    fn channel(&mut self, _: RawChannel) -> usize {
        self.channels += 1;
        self.channels - 1
    }

    fn message(&mut self, message: RawMessage) -> Result<(), String> {
        if message.channel != self.channel {
            return Ok(());
        }
        match self.decoder.take(&message) {
            // An error here is the pass dropped: stop reading.
            Some(scan) => self.tx.send(scan).map_err(|_| "the pass ended".to_string()),
            None => Ok(()),
        }
    }
}

/// One pass over a [`ScanFile`]'s scans (an iterator of `(frame, scan)`).
pub struct ScanPass {
    rx: Receiver<Scan>,
    next: usize,
    frames: usize,
    path: PathBuf,
    error: Arc<Mutex<Option<IoError>>>,
    reader: Option<std::thread::JoinHandle<()>>,
}

impl ScanPass {
    /// What stopped the pass early, if anything did (taken: asked once). A
    /// file changed or cut since it was opened gives fewer scans than frames,
    /// said as such.
    pub fn error(&self) -> Option<IoError> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }

    /// A handle on [`ScanPass::error`] that outlives the pass (for a pass
    /// moved into an iterator chain).
    pub fn error_slot(&self) -> PassError {
        PassError {
            slot: self.error.clone(),
        }
    }
}

/// The error of a pass, looked at after it ended (see [`ScanPass::error_slot`]).
#[derive(Debug, Clone)]
pub struct PassError {
    slot: Arc<Mutex<Option<IoError>>>,
}

impl PassError {
    /// The error, if the pass ended on one (including ending short); taken.
    pub fn take(&self) -> Option<IoError> {
        self.slot.lock().ok().and_then(|mut e| e.take())
    }
}

impl Iterator for ScanPass {
    type Item = (usize, Scan);

    fn next(&mut self) -> Option<(usize, Scan)> {
        if self.next >= self.frames {
            return None;
        }
        match self.rx.recv() {
            Ok(scan) => {
                self.next += 1;
                Some((self.next - 1, scan))
            }
            Err(_) => {
                // The reader finished short of the frames: say why.
                if let Some(r) = self.reader.take() {
                    let _ = r.join();
                }
                if let Ok(mut slot) = self.error.lock() {
                    slot.get_or_insert_with(|| IoError::Mcap {
                        path: self.path.clone(),
                        what: format!(
                            "the file gave {} of its {} scans when read again (changed since it was opened?)",
                            self.next, self.frames
                        ),
                    });
                }
                self.next = self.frames;
                None
            }
        }
    }
}

/// Files at least this large ([`paged_from_bytes`]) are opened paged by the viewer and by the
/// commands that show or replay a recording (the frames held without their
/// scans' ranges and intensities, each scan read from the file when asked for:
/// memory does not grow with the file), when they can be (see
/// [`open_paged`]); smaller files are held whole, so scrubbing never waits for
/// the disk. `MIRRORSCOPE_PAGED_FROM_MB` in the environment sets another
/// threshold (0: page every file that can be).
pub fn paged_from_bytes() -> u64 {
    std::env::var("MIRRORSCOPE_PAGED_FROM_MB")
        .ok()
        .and_then(|v| v.trim().parse::<u64>().ok())
        .map_or(512 << 20, |mb| mb << 20)
}

/// Opens `path` as a recording whose frames hold only their scans' metadata
/// and whose [`Recording::scan`] reads each scan from the file when asked
/// (a few chunks' scans kept): what the viewer opens a recording too large to
/// hold as. `None` as for [`open_streamed`].
pub fn open_paged(
    path: &Path,
    topics: &TopicChoice,
    progress: &dyn Fn(f32),
) -> Result<Option<Recording>, IoError> {
    open_paged_with(path, topics, progress, &mut |_| {})
}

/// [`open_paged`], handing `first` a recording of the file's first chunk (its
/// scans held) as soon as that is read: what the viewer shows while the rest loads.
pub fn open_paged_with(
    path: &Path,
    topics: &TopicChoice,
    progress: &dyn Fn(f32),
    first: &mut dyn FnMut(Recording),
) -> Result<Option<Recording>, IoError> {
    let Some((mut recording, file)) = open_streamed_with(path, topics, progress, Some(first))?
    else {
        return Ok(None);
    };
    let src = FileSource::open(path)?;
    recording.scans = Some(Arc::new(PagedScans {
        limit: super::mcap_read::record_length_limit(super::mcap_read::Source::len(&src)),
        src,
        file,
        cache: Mutex::new(VecDeque::new()),
        problem: Mutex::new(None),
    }));
    Ok(Some(recording))
}

/// Decoded chunks a [`PagedScans`] keeps (the viewer's frame, a background
/// run and the maps each read their own way along the recording).
const CACHED_CHUNKS: usize = 8;

/// A recording's scans read from its file a chunk at a time (see [`open_paged`]).
struct PagedScans {
    src: FileSource,
    file: ScanFile,
    limit: usize,
    /// The usable scans of the chunks read last, newest at the back.
    cache: Mutex<VecDeque<(u32, Arc<Vec<Scan>>)>>,
    /// The last scan that could not be read, and why.
    problem: Mutex<Option<String>>,
}

impl std::fmt::Debug for PagedScans {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "PagedScans({}, {} frames)",
            self.file.path.display(),
            self.file.frames
        )
    }
}

impl PagedScans {
    /// The usable scans of chunk `c`, decoded as the first read decoded them.
    fn read_chunk(&self, c: u32) -> Result<Vec<Scan>, String> {
        let &(offset, length) = self
            .file
            .chunks
            .get(c as usize)
            .ok_or_else(|| format!("no chunk {c}"))?;
        let id = self.file.channel_id.ok_or("no scan channel")?;
        // A corrupt index could name any length: no more than the file holds.
        if length > super::mcap_read::Source::len(&self.src) {
            return Err(format!("a chunk of {length} bytes, longer than the file"));
        }
        let mut bytes = vec![0; length];
        super::mcap_read::Source::read_at(&self.src, offset as usize, &mut bytes)?;
        // A chunk record: opcode, length (u64 little-endian), body.
        let body = bytes
            .get(9..)
            .filter(|_| bytes.first() == Some(&0x06))
            .ok_or("not a chunk record")?;
        let record = mcap::parse_record(0x06, body).map_err(|e| e.to_string())?;
        let mcap::records::Record::Chunk { header, data } = record else {
            return Err("not a chunk record".into());
        };
        if header.uncompressed_size > self.limit as u64 {
            return Err(format!(
                "a chunk of {} bytes uncompressed",
                header.uncompressed_size
            ));
        }
        let mut decoder = self.file.decoder();
        let mut scans = Vec::new();
        for record in mcap::read::ChunkReader::new(header, &data).map_err(|e| e.to_string())? {
            if let mcap::records::Record::Message { header, data } =
                record.map_err(|e| e.to_string())?
                && header.channel_id == id
            {
                let m = RawMessage {
                    channel: 0,
                    sequence: header.sequence,
                    log_time: header.log_time,
                    publish_time: header.publish_time,
                    data: data.into_owned(),
                };
                scans.extend(decoder.take(&m));
            }
        }
        Ok(scans)
    }

    /// Scan `i`, from the chunks kept or read from the file.
    fn read_scan(&self, i: usize) -> Result<Scan, String> {
        let path = self.file.path.display();
        let &(c, k) = self
            .file
            .locations
            .get(i)
            .ok_or_else(|| format!("{path}: no frame {i}"))?;
        let cached = self
            .cache
            .lock()
            .ok()
            .and_then(|cache| cache.iter().find(|(n, _)| *n == c).map(|(_, s)| s.clone()));
        let scans = match cached {
            Some(s) => s,
            None => {
                let read = super::panic_guard::guarded(&self.file.path, || {
                    self.read_chunk(c).map_err(|what| IoError::Mcap {
                        path: self.file.path.clone(),
                        what,
                    })
                });
                let scans = Arc::new(read.map_err(|e| e.to_string())?);
                if let Ok(mut cache) = self.cache.lock() {
                    cache.push_back((c, scans.clone()));
                    while cache.len() > CACHED_CHUNKS {
                        cache.pop_front();
                    }
                }
                scans
            }
        };
        scans.get(k as usize).cloned().ok_or_else(|| {
            format!("{path}: frame {i} is not in its chunk any more (the file changed since it was opened?)")
        })
    }
}

impl ScanSource for PagedScans {
    fn scan(&self, i: usize) -> Result<Scan, String> {
        let read = self.read_scan(i);
        if let (Err(e), Ok(mut problem)) = (&read, self.problem.lock()) {
            *problem = Some(format!("frame {i}: {e}"));
        }
        read
    }

    fn has_intensities(&self) -> bool {
        self.file.has_intensities
    }

    fn last_problem(&self) -> Option<String> {
        self.problem.lock().ok().and_then(|p| p.clone())
    }
}
