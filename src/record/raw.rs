//! Every message of a recording as it was in the file, for pass-through.

use std::collections::BTreeMap;

/// A channel with its schema, as found in the source file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawChannel {
    /// Topic name.
    pub topic: String,
    /// Schema name, e.g. `sensor_msgs/msg/LaserScan` (empty when schemaless).
    pub schema_name: String,
    /// Schema encoding, e.g. `ros2msg` or `jsonschema`.
    pub schema_encoding: String,
    /// Schema text (the message definition).
    pub schema_data: Vec<u8>,
    /// Message encoding, e.g. `cdr` or `json`.
    pub message_encoding: String,
    /// Channel metadata.
    pub metadata: BTreeMap<String, String>,
}

/// One message, bytes untouched.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawMessage {
    /// Index into [`RawStore::channels`].
    pub channel: usize,
    /// Sequence number from the file.
    pub sequence: u32,
    /// Log time, ns.
    pub log_time: u64,
    /// Publish time, ns.
    pub publish_time: u64,
    /// The serialized message.
    pub data: Vec<u8>,
}

/// All channels and messages of a source, in file order.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RawStore {
    /// Channels in the order first seen.
    pub channels: Vec<RawChannel>,
    /// Messages in file order.
    pub messages: Vec<RawMessage>,
    /// Messages per channel, kept when the messages themselves were let go
    /// (a recording read a pass at a time): what [`RawStore::count_of`] answers then.
    pub released_counts: Option<Vec<usize>>,
}

impl RawStore {
    /// Index of the channel with this topic, if any.
    pub fn channel_by_topic(&self, topic: &str) -> Option<usize> {
        self.channels.iter().position(|c| c.topic == topic)
    }

    /// Adds a channel (or finds an identical one) and returns its index.
    pub fn add_channel(&mut self, channel: RawChannel) -> usize {
        if let Some(i) = self.channels.iter().position(|c| *c == channel) {
            return i;
        }
        self.channels.push(channel);
        self.channels.len() - 1
    }

    /// Messages of one channel, in file order.
    pub fn messages_of(&self, channel: usize) -> impl Iterator<Item = &RawMessage> {
        self.messages.iter().filter(move |m| m.channel == channel)
    }

    /// Number of messages of one channel.
    pub fn count_of(&self, channel: usize) -> usize {
        match &self.released_counts {
            Some(counts) if self.messages.is_empty() => counts.get(channel).copied().unwrap_or(0),
            _ => self.messages_of(channel).count(),
        }
    }
}
