//! Serialized FMU state: versioned, pointer-free, little-endian, self-checking.
//!
//! ```text
//! offset  size  field
//! 0       8     magic "RSFMI2ST"
//! 8       4     format version (u32 LE) = 1
//! 12      4     GUID length n (u32 LE)
//! 16      n     GUID (UTF-8) of the FMU that wrote it
//! 16+n    8     payload length p (u64 LE)
//! 24+n    p     payload: postcard encoding of the instance core (floats as LE IEEE-754 bits)
//! 24+n+p  4     CRC-32 (IEEE) of all preceding bytes (u32 LE)
//! ```
//! Anything that does not match exactly is rejected: wrong magic, version, GUID, lengths,
//! checksum, or a payload that does not decode to exactly its length.

use serde::{Serialize, de::DeserializeOwned};

const MAGIC: [u8; 8] = *b"RSFMI2ST";
const FORMAT_VERSION: u32 = 1;
const HEADER_LEN: usize = 8 + 4 + 4;

/// A serialized FMU state that cannot be written, or is not exactly one this FMU wrote.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum StateError {
    #[error("cannot encode the FMU state: {0}")]
    Encode(postcard::Error),
    #[error("serialized FMU state rejected: {0}")]
    Rejected(#[from] StateDefect),
}

/// Why a serialized FMU state is rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum StateDefect {
    #[error("{len} bytes is shorter than the smallest valid state")]
    TooShort { len: usize },
    #[error("not an FMU state of this library (wrong magic number)")]
    WrongMagic,
    #[error("format version {found}, expected {FORMAT_VERSION}")]
    FormatVersion { found: u32 },
    #[error("checksum mismatch (stored {stored:#010x}, computed {computed:#010x}): corrupted or truncated")]
    Checksum { stored: u32, computed: u32 },
    #[error("GUID length {len} exceeds the state's size")]
    GuidLength { len: usize },
    /// `stored` is the GUID in the state (lossily decoded), `expected` this FMU's.
    #[error("written by the FMU with GUID {stored}, this FMU has GUID {expected}")]
    WrongGuid { stored: String, expected: String },
    #[error("payload length {declared} but {present} bytes present")]
    PayloadLength { declared: u64, present: usize },
    #[error("{count} unexpected bytes after the state")]
    TrailingBytes { count: usize },
    #[error("payload does not decode ({0})")]
    Undecodable(postcard::Error),
}

/// Encodes `value` as a serialized FMU state of the FMU with `guid`.
pub fn encode<T: Serialize>(guid: &str, value: &T) -> Result<Vec<u8>, StateError> {
    let payload = postcard::to_allocvec(value).map_err(StateError::Encode)?;
    let mut bytes = Vec::with_capacity(HEADER_LEN + guid.len() + 8 + payload.len() + 4);
    bytes.extend_from_slice(&MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    bytes.extend_from_slice(guid.as_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&payload);
    let checksum = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    Ok(bytes)
}

/// Decodes a serialized FMU state written by the FMU with `guid`.
pub fn decode<T: DeserializeOwned>(guid: &str, bytes: &[u8]) -> Result<T, StateError> {
    let reject = |defect: StateDefect| Err(StateError::Rejected(defect));
    if bytes.len() < HEADER_LEN + 8 + 4 {
        return reject(StateDefect::TooShort { len: bytes.len() });
    }
    let (body, checksum) = bytes.split_at(bytes.len() - 4);
    let stored = u32::from_le_bytes(checksum.try_into().expect("4 bytes"));
    let computed = crc32fast::hash(body);
    if bytes[..8] != MAGIC {
        return reject(StateDefect::WrongMagic);
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != FORMAT_VERSION {
        return reject(StateDefect::FormatVersion { found: version });
    }
    if stored != computed {
        return reject(StateDefect::Checksum { stored, computed });
    }
    let guid_len = u32::from_le_bytes(bytes[12..16].try_into().expect("4 bytes")) as usize;
    let Some(guid_end) = HEADER_LEN.checked_add(guid_len).filter(|&end| end + 8 <= body.len()) else {
        return reject(StateDefect::GuidLength { len: guid_len });
    };
    let stored_guid = &bytes[HEADER_LEN..guid_end];
    if stored_guid != guid.as_bytes() {
        return reject(StateDefect::WrongGuid {
            stored: String::from_utf8_lossy(stored_guid).into_owned(),
            expected: guid.to_string(),
        });
    }
    let payload_len = u64::from_le_bytes(bytes[guid_end..guid_end + 8].try_into().expect("8 bytes"));
    let payload = &body[guid_end + 8..];
    if payload.len() as u64 != payload_len {
        return reject(StateDefect::PayloadLength { declared: payload_len, present: payload.len() });
    }
    match postcard::take_from_bytes::<T>(payload) {
        Ok((value, [])) => Ok(value),
        Ok((_, rest)) => reject(StateDefect::TrailingBytes { count: rest.len() }),
        Err(e) => reject(StateDefect::Undecodable(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GUID: &str = "{00000000-0000-0000-0000-000000000001}";

    #[test]
    fn round_trip_is_exact_and_every_single_bit_flip_is_rejected() {
        let value: (f64, Vec<f64>, u32) = (0.1 + 0.2, vec![f64::MIN_POSITIVE, -0.0, 1e300], 7);
        let bytes = encode(GUID, &value).unwrap();
        let back: (f64, Vec<f64>, u32) = decode(GUID, &bytes).unwrap();
        assert_eq!(back.0.to_bits(), value.0.to_bits());
        assert_eq!(
            back.1.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            value.1.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        for bit in 0..bytes.len() * 8 {
            let mut flipped = bytes.clone();
            flipped[bit / 8] ^= 1 << (bit % 8);
            assert!(decode::<(f64, Vec<f64>, u32)>(GUID, &flipped).is_err(), "bit {bit} flip accepted");
        }
        for len in 0..bytes.len() {
            assert!(decode::<(f64, Vec<f64>, u32)>(GUID, &bytes[..len]).is_err(), "truncation to {len} accepted");
        }
    }

    #[test]
    fn state_of_another_fmu_is_rejected() {
        let bytes = encode(GUID, &1.5f64).unwrap();
        let other = "{00000000-0000-0000-0000-000000000002}";
        let err = decode::<f64>(other, &bytes).unwrap_err();
        assert_eq!(
            err,
            StateError::Rejected(StateDefect::WrongGuid { stored: GUID.to_string(), expected: other.to_string() })
        );
        assert_eq!(
            err.to_string(),
            format!("serialized FMU state rejected: written by the FMU with GUID {GUID}, this FMU has GUID {other}")
        );
    }
}
