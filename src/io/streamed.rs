//! Recordings read a pass at a time: the frames with their poses, sonar and
//! every scan's metadata are held, the scans' ranges and intensities are not;
//! each pass over the frames reads them from the file again, chunk by chunk,
//! so memory does not grow with the recording's length.
//!
//! Only an MCAP with a readable index whose scans are in stamp order in the
//! file can be read so (the frames are then the scans in file order); any
//! other file is read whole ([`super::read_recording`]).

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};

use super::IoError;
use super::assemble::{ScanDecoder, TopicChoice, assemble_with, choose_scan_channel};
use super::mcap_read::{FileSource, Sink};
use crate::record::{RawChannel, RawMessage, RawStore, Recording, Scan};

/// Scans a pass holds at once, decoded ahead of the one being used.
const READ_AHEAD: usize = 64;

/// A recording whose scans stay in its file (see the module's doc).
#[derive(Debug)]
pub struct ScanFile {
    path: PathBuf,
    /// The scan channel's number in a read of the file.
    channel: usize,
    topic: String,
    frames: usize,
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
    let IndexSink { store, scans, .. } = sink;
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
    let mut recording = assemble_with(store, path, topics, Vec::new(), scans)?;
    // The pass-through reads the file again, as the scans are.
    recording.raw.messages = Vec::new();
    recording.raw_indexed = true;
    progress(1.0);
    let frames = recording.len();
    Ok(Some((
        recording,
        ScanFile {
            path: path.to_path_buf(),
            channel,
            topic,
            frames,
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
}

impl Sink for IndexSink<'_> {
    fn channel(&mut self, channel: RawChannel) -> usize {
        self.store.channels.push(channel);
        self.store.channels.len() - 1
    }

    fn message(&mut self, message: RawMessage) -> Result<(), String> {
        if self.scans.is_none() {
            match choose_scan_channel(&self.store, self.path, self.topics) {
                Ok(c) => {
                    let topic = self.store.channels[c].topic.clone();
                    self.scans = Some((c, ScanDecoder::new(self.path, &topic, true)));
                }
                Err(e) => {
                    self.failure = Some(e);
                    return Err("no scan topic".into());
                }
            }
        }
        match &mut self.scans {
            Some((c, decoder)) if *c == message.channel => {
                decoder.push(&message);
            }
            _ => self.store.messages.push(message),
        }
        Ok(())
    }
}

impl ScanFile {
    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A pass over the scans: `(frame, scan)` for every frame in order, read
    /// from the file by a thread a few scans ahead. An error reading the file
    /// ends the pass early and is kept in [`ScanPass::error`].
    pub fn pass(&self) -> ScanPass {
        let (tx, rx) = sync_channel(READ_AHEAD);
        let error = Arc::new(Mutex::new(None));
        let (path, slot) = (self.path.clone(), error.clone());
        let decoder = ScanDecoder::new(&self.path, &self.topic, false);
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
