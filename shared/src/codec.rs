//! The one encode/decode seam for variable-size messages (bincode 2).
//!
//! Everything that is not a fixed-layout hot-path type (θ's, μ's, weight
//! slices, snapshots, scores) crosses a process boundary through these two
//! functions, so the format is decided in one place. bincode writes `f64`s
//! as their 8 little-endian bytes: values arrive bit for bit.
//!
//! Decoding never panics on malformed input: lengths are bounded by
//! [`MAX_MESSAGE_BYTES`] and every failure is an [`ErrorKind::Protocol`]
//! error naming what was being decoded.
//!
//! [`ErrorKind::Protocol`]: crate::ErrorKind::Protocol

use crate::{Error, Result};
use serde::de::DeserializeOwned;
use serde::Serialize;

/// Largest message the decoder accepts, in bytes. A snapshot of a table of
/// 1500 states plus an archive of a thousand μ's is a few MiB; this bound
/// only stops a corrupt length prefix from allocating without limit.
pub const MAX_MESSAGE_BYTES: usize = 1 << 30;

fn config() -> impl bincode::config::Config {
    bincode::config::standard().with_limit::<MAX_MESSAGE_BYTES>()
}

/// Append the encoding of `value` to `out`.
pub fn encode_into<T: Serialize>(value: &T, out: &mut Vec<u8>) -> Result<()> {
    bincode::serde::encode_into_std_write(value, out, config())
        .map(|_| ())
        .map_err(|e| Error::protocol(format!("cannot encode a message: {e}")))
}

/// The encoding of `value`.
///
/// ```
/// use swarm_ppl_shared::codec::{decode, encode};
/// let theta = vec![0.1, -2.5, f64::MIN_POSITIVE];
/// let back: Vec<f64> = decode(&encode(&theta).unwrap(), "θ").unwrap();
/// assert_eq!(back, theta);
/// ```
pub fn encode<T: Serialize>(value: &T) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    encode_into(value, &mut out)?;
    Ok(out)
}

/// Decode one `T` that fills `bytes` exactly; `what` names it in errors.
pub fn decode<T: DeserializeOwned>(bytes: &[u8], what: &str) -> Result<T> {
    let (value, used) = bincode::serde::decode_from_slice::<T, _>(bytes, config())
        .map_err(|e| Error::protocol(format!("malformed {what} ({} bytes): {e}", bytes.len())))?;
    if used != bytes.len() {
        return Err(Error::protocol(format!(
            "malformed {what}: {} trailing bytes after {used}",
            bytes.len() - used
        )));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ErrorKind;

    #[test]
    fn floats_survive_bit_for_bit() {
        let v = vec![
            0.1,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::MIN_POSITIVE / 3.0,
            1.0 / 3.0,
        ];
        let back: Vec<f64> = decode(&encode(&v).unwrap(), "floats").unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&v));
    }

    #[test]
    fn garbage_is_a_protocol_error_not_a_panic() {
        for bytes in [&[][..], &[0xff; 3][..], &[0xfc, 0xff, 0xff, 0xff, 0xff][..]] {
            let err = decode::<Vec<f64>>(bytes, "θ").unwrap_err();
            assert_eq!(err.kind(), ErrorKind::Protocol);
            assert!(err.message().contains("θ"), "{err}");
        }
    }

    #[test]
    fn trailing_bytes_are_rejected() {
        let mut bytes = encode(&7u32).unwrap();
        bytes.push(0);
        let err = decode::<u32>(&bytes, "count").unwrap_err();
        assert!(err.message().contains("trailing"), "{err}");
    }

    #[test]
    fn a_huge_length_prefix_does_not_allocate() {
        // A Vec<u8> claiming u64::MAX elements: varint 0xff + 8 bytes.
        let mut bytes = vec![0xff];
        bytes.extend_from_slice(&u64::MAX.to_le_bytes());
        assert!(decode::<Vec<u8>>(&bytes, "bytes").is_err());
    }
}
