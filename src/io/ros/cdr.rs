//! XCDR1 with the 4-byte encapsulation header, little- or big-endian.

use byteorder::{BigEndian, LittleEndian};
use serde::{Serialize, de::DeserializeOwned};

/// Why a CDR payload could not be decoded or encoded.
#[derive(Debug, thiserror::Error)]
pub enum CdrError {
    /// Fewer than 4 bytes: no encapsulation header.
    #[error("payload of {0} bytes is too short for the CDR header")]
    TooShort(usize),
    /// The representation identifier is not plain CDR (LE or BE).
    #[error("unsupported CDR representation {0:#06x} (expected CDR_LE 0x0001 or CDR_BE 0x0000)")]
    Representation(u16),
    /// The body does not match the message layout.
    #[error("corrupt CDR payload: {0}")]
    Body(String),
}

/// Decodes one CDR-encoded message (header included).
pub fn decode_cdr<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, CdrError> {
    if bytes.len() < 4 {
        return Err(CdrError::TooShort(bytes.len()));
    }
    let representation = u16::from_be_bytes([bytes[0], bytes[1]]);
    let body = &bytes[4..];
    let decoded = match representation {
        0x0001 => cdr_encoding::from_bytes::<T, LittleEndian>(body),
        0x0000 => cdr_encoding::from_bytes::<T, BigEndian>(body),
        other => return Err(CdrError::Representation(other)),
    };
    decoded
        .map(|(value, _)| value)
        .map_err(|e| CdrError::Body(e.to_string()))
}

/// Encodes a message as little-endian CDR with the header `[0, 1, 0, 0]`.
pub fn encode_cdr<T: Serialize>(value: &T) -> Result<Vec<u8>, CdrError> {
    let body = cdr_encoding::to_vec::<T, LittleEndian>(value)
        .map_err(|e| CdrError::Body(e.to_string()))?;
    let mut out = Vec::with_capacity(body.len() + 4);
    out.extend_from_slice(&[0, 1, 0, 0]);
    out.extend_from_slice(&body);
    Ok(out)
}
