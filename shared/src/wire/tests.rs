use super::to_agent::ToAgent;
use super::*;
use crate::ErrorKind;

fn frame(body: ToAgent) -> Vec<u8> {
    let mut out = Vec::new();
    let env = Envelope {
        agent: 3,
        incarnation: 1,
        seq: 42,
        body,
    };
    encode_frame(&env, &mut out).unwrap();
    out
}

#[test]
fn frames_round_trip() {
    let bytes = frame(ToAgent::Archive { id: 9 });
    assert_eq!(frame_version(&bytes), Some(PROTOCOL_VERSION));
    let env: Envelope<ToAgent> = decode_frame(&bytes, "request").unwrap();
    assert_eq!((env.agent, env.incarnation, env.seq), (3, 1, 42));
    assert_eq!(env.body, ToAgent::Archive { id: 9 });
}

#[test]
fn another_version_is_named() {
    let mut bytes = frame(ToAgent::Stop);
    bytes[4..8].copy_from_slice(&(PROTOCOL_VERSION + 1).to_le_bytes());
    let err = decode_frame::<ToAgent>(&bytes, "request").unwrap_err();
    assert_eq!(err.kind(), ErrorKind::Protocol);
    assert!(err.message().contains("version"), "{err}");
    assert!(err.hint().is_some());
}

#[test]
fn garbage_and_truncation_are_errors() {
    let bytes = frame(ToAgent::SetWeights {
        weights: vec![1.0; 10],
    });
    for cut in 0..bytes.len() {
        assert!(decode_frame::<ToAgent>(&bytes[..cut], "request").is_err());
    }
    let mut wrong = bytes.clone();
    wrong[0] = b'X';
    assert!(decode_frame::<ToAgent>(&wrong, "request").is_err());
    let mut body = bytes[..FRAME_HEADER_LEN].to_vec();
    body.extend_from_slice(&[0xff; 16]);
    assert!(decode_frame::<ToAgent>(&body, "request").is_err());
}
