//! Entry points of the render-crate targets: each takes arbitrary bytes, and may only return (a
//! panic is a bug).

use cherenkov_render::cherenkov::track_file::{parse, TrackFormat};
use cherenkov_render::partial::identity::sha256;
use cherenkov_render::partial::Partial;

/// The track-file reader on bytes as text (invalid UTF-8 replaced), as CSV and as JSON Lines.
/// Returns whether either format parsed.
pub fn track_file(data: &[u8]) -> bool {
    let text = String::from_utf8_lossy(data);
    let csv = parse(&text, TrackFormat::Csv).is_ok();
    let jsonl = parse(&text, TrackFormat::JsonLines).is_ok();
    csv || jsonl
}

/// The partial-file reader, on the bytes as they are (the checksum check) and with the last 32
/// bytes replaced by the right SHA-256 of the rest (so mutations reach the parser behind the
/// checksum). A partial it decodes must re-encode to the same bytes and make its film. Returns
/// whether either decoded.
pub fn partial(data: &[u8]) -> bool {
    let mut ok = decode(data);
    if data.len() >= 32 {
        let body = &data[..data.len() - 32];
        let mut fixed = body.to_vec();
        fixed.extend_from_slice(&sha256(body));
        ok |= decode(&fixed);
    }
    ok
}

fn decode(bytes: &[u8]) -> bool {
    match Partial::decode(bytes) {
        Ok(p) => {
            assert!(
                p.encode() == bytes,
                "a decoded partial re-encodes to other bytes"
            );
            assert!(p.film().is_ok(), "a decoded partial does not make a film");
            true
        }
        Err(_) => false,
    }
}
