//! Serialized FMU states: a versioned, checked envelope around a postcard payload.
//!
//! ```text
//! magic "RVFMUST\0" | format version u32 | identity length u32 | identity (model id, version,
//! guid) | payload length u64 | payload | CRC-32 of everything before it (u32)
//! ```
//! All integers little-endian. A blob with another magic, format, identity, length or checksum,
//! or whose payload does not decode completely, is refused: never trusted.

use serde::Serialize;
use serde::de::DeserializeOwned;

pub const MAGIC: &[u8; 8] = b"RVFMUST\0";
/// Bumped when a serialized part changes (2: the simulator keeps the state at a located impact;
/// 3: the progress guard in the options, the constraint surface of a contact and an event, the
/// valve's shape; 4: the valve FMUs' shape settings, contact side and stop counters).
pub const FORMAT_VERSION: u32 = 4;

fn take<'a>(bytes: &mut &'a [u8], n: usize, what: &str) -> Result<&'a [u8], String> {
    if bytes.len() < n {
        return Err(format!("serialized FMU state is truncated (in the {what})"));
    }
    let (head, tail) = bytes.split_at(n);
    *bytes = tail;
    Ok(head)
}

fn take_u32(bytes: &mut &[u8], what: &str) -> Result<u32, String> {
    let mut b = [0u8; 4];
    b.copy_from_slice(take(bytes, 4, what)?);
    Ok(u32::from_le_bytes(b))
}

fn take_u64(bytes: &mut &[u8], what: &str) -> Result<u64, String> {
    let mut b = [0u8; 8];
    b.copy_from_slice(take(bytes, 8, what)?);
    Ok(u64::from_le_bytes(b))
}

/// Serializes `value` into a blob that only an FMU of the same `identity` accepts.
pub fn encode<T: Serialize>(identity: &str, value: &T) -> Result<Vec<u8>, String> {
    let payload =
        postcard::to_allocvec(value).map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
    let identity_len =
        u32::try_from(identity.len()).map_err(|_| "identity too long".to_string())?;
    let mut out = Vec::with_capacity(payload.len() + identity.len() + 32);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&identity_len.to_le_bytes());
    out.extend_from_slice(identity.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

/// Checks and decodes a blob made by [`encode`] with the same `identity`.
pub fn decode<T: DeserializeOwned>(identity: &str, blob: &[u8]) -> Result<T, String> {
    let mut rest = blob;
    if take(&mut rest, MAGIC.len(), "magic")? != MAGIC {
        return Err("not a serialized FMU state of this FMU (bad magic)".into());
    }
    let format = take_u32(&mut rest, "format version")?;
    if format != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {format}, expected {FORMAT_VERSION}"
        ));
    }
    let identity_len = take_u32(&mut rest, "identity length")? as usize;
    if identity_len != identity.len() {
        return Err("serialized FMU state belongs to another FMU or version".into());
    }
    if take(&mut rest, identity_len, "identity")? != identity.as_bytes() {
        return Err("serialized FMU state belongs to another FMU or version".into());
    }
    let payload_len = take_u64(&mut rest, "payload length")?;
    if payload_len != rest.len().saturating_sub(4) as u64 || rest.len() < 4 {
        return Err(format!(
            "serialized FMU state has the wrong length: payload says {payload_len} bytes, {} present",
            rest.len().saturating_sub(4)
        ));
    }
    let (payload, crc_bytes) = rest.split_at(rest.len() - 4);
    let mut c = [0u8; 4];
    c.copy_from_slice(crc_bytes);
    let expected = u32::from_le_bytes(c);
    let actual = crc32fast::hash(&blob[..blob.len() - 4]);
    if actual != expected {
        return Err("serialized FMU state is corrupt (checksum mismatch)".into());
    }
    let (value, unread) = postcard::take_from_bytes::<T>(payload)
        .map_err(|e| format!("serialized FMU state does not decode: {e}"))?;
    if !unread.is_empty() {
        return Err("serialized FMU state has trailing bytes".into());
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_refusals() {
        let value = (1.5f64, vec![1u32, 2, 3], "x".to_string());
        let blob = encode("id 1", &value).unwrap_or_default();
        assert_eq!(decode::<(f64, Vec<u32>, String)>("id 1", &blob), Ok(value));
        assert!(decode::<(f64, Vec<u32>, String)>("id 2", &blob).is_err());
        for n in 0..blob.len() {
            assert!(
                decode::<(f64, Vec<u32>, String)>("id 1", &blob[..n]).is_err(),
                "truncated at {n}"
            );
            let mut spoiled = blob.clone();
            spoiled[n] ^= 0x40;
            assert!(
                decode::<(f64, Vec<u32>, String)>("id 1", &spoiled).is_err(),
                "altered at {n}"
            );
        }
    }
}
