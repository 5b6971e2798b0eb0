//! Integrity checks of what the harness reads back: the CRCs of an MCAP file, and SHA-256
//! digests of files and records.
//!
//! Entry points: [`verify_mcap`] (every CRC of an MCAP file), [`sha256_hex`],
//! [`record_digest`].
//!
//! # note
//! The MCAP readers of the `mcap` crate do not check CRCs by default, so a bit flip inside a
//! compressed chunk that still decompresses would be read as valid data. [`verify_mcap`] reads
//! the whole file once with every check on: each chunk's CRC of its uncompressed records, the
//! data section CRC (which covers the metadata and every record outside the chunks), the
//! summary section CRC, and nothing after the end magic. A CRC of zero means "not computed"
//! in MCAP and is not checked; the harness's writer computes all of them.

use sha2::Digest as _;

use crate::{LogError, RunRecord};

/// Checks every CRC of the MCAP bytes (see the module note). A mismatch or a malformed file
/// is an error that says which check failed.
pub fn verify_mcap(bytes: &[u8]) -> Result<(), LogError> {
    use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
    if !bytes.starts_with(MCAP_MAGIC) {
        let what = if bytes.is_empty() {
            "it is empty".to_string()
        } else if MCAP_MAGIC.starts_with(bytes) {
            format!("it holds only {} bytes", bytes.len())
        } else {
            "it does not begin with the MCAP magic bytes `\\x89MCAP0\\r\\n`".to_string()
        };
        return Err(LogError::Format(format!(
            "not an MCAP file: {what}; give a run log (runs.mcap) written by bcbench"
        )));
    }
    let options = LinearReaderOptions::default()
        .with_validate_chunk_crcs(true)
        .with_prevalidate_chunk_crcs(true)
        .with_validate_data_section_crc(true)
        .with_validate_summary_section_crc(true)
        .with_check_finishes_after_end_magic(true)
        // No record of a harness log comes near this; a corrupt length field fails here
        // instead of asking for gigabytes (the unchecked reader aborts the process on some
        // single-bit flips of a length, trying to allocate them).
        .with_record_length_limit(bytes.len().saturating_mul(64).max(1 << 24));
    let mut reader = LinearReader::new_with_options(options);
    let mut rest = bytes;
    while let Some(event) = reader.next_event() {
        match event.map_err(LogError::Mcap)? {
            LinearReadEvent::ReadRequest(need) => {
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
            }
            LinearReadEvent::Record { .. } => {}
        }
    }
    Ok(())
}

/// The first bytes of every MCAP file (version 0).
pub const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// The SHA-256 of `bytes`, as 64 lowercase hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The SHA-256 of a record's JSON (the form it has in a log), as 64 hex digits. A record
/// read back from a log has the digest of the record written.
pub fn record_digest(record: &RunRecord) -> String {
    sha256_hex(&serde_json::to_vec(record).unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{RunRecord, Status, decode_log, encode_log};

    fn record() -> RunRecord {
        RunRecord {
            experiment: "e".into(),
            case_id: "c".into(),
            series_id: "s".into(),
            problem: "box".into(),
            shape: "rectangle".into(),
            solution: "taylor-green".into(),
            bc: "neumann".into(),
            boundary: "vpm".into(),
            interior: "mps".into(),
            label: "l".into(),
            boundary_params: "{}".into(),
            interior_params: "{}".into(),
            n: Some(11),
            dr: Some(0.1),
            re_factor: 2.1,
            noise: 0.0,
            clearance: 0.5,
            seed: 0,
            unknowns: Some(81),
            nnz: Some(400),
            l2: Some(0.125),
            linf: Some(0.25),
            boundary_l2: None,
            boundary_linf: None,
            grad_l2: None,
            order_l2: None,
            order_linf: None,
            setup_s: Some(0.5),
            solve_s: Some(0.25),
            residual: Some(1e-14),
            multiplier: None,
            cond_est: None,
            symmetric: None,
            shift: None,
            status: Status::Ok,
            message: String::new(),
            diagnostics: vec![("nan".into(), f64::NAN), ("one".into(), 1.0)],
            ..RunRecord::default()
        }
    }

    #[test]
    fn a_written_log_verifies() {
        let bytes = encode_log(&[(record(), None)], "v").unwrap();
        verify_mcap(&bytes).unwrap();
    }

    #[test]
    fn every_single_bit_flip_is_caught_by_the_crcs() {
        let bytes = encode_log(&[(record(), None)], "v").unwrap();
        let mut accepted_by_the_plain_reader = 0;
        for i in 0..bytes.len() {
            for bit in [0, 3, 7] {
                let mut bad = bytes.clone();
                bad[i] ^= 1 << bit;
                assert!(
                    verify_mcap(&bad).is_err(),
                    "a flip of bit {bit} of byte {i} of {} is not caught",
                    bytes.len()
                );
                if decode_log(&bad).is_ok() {
                    accepted_by_the_plain_reader += 1;
                }
            }
        }
        // Without the CRCs, a reader would take some of these for valid data (the flipped
        // `linf` of the hardening issue); decode_log now verifies first, so it is zero.
        assert_eq!(accepted_by_the_plain_reader, 0);
    }

    #[test]
    fn trailing_bytes_and_truncation_are_errors() {
        let bytes = encode_log(&[(record(), None)], "v").unwrap();
        let mut longer = bytes.clone();
        longer.extend_from_slice(b"junk");
        assert!(verify_mcap(&longer).is_err());
        assert!(verify_mcap(&bytes[..bytes.len() - 1]).is_err());
        assert!(verify_mcap(&[]).is_err());
    }

    #[test]
    fn a_file_that_is_not_mcap_says_so() {
        for bad in [
            &b"runs,csv\n1,2\n"[..],
            b"",
            b"\x89MC",
            b"PAR1\x00\x00\x00\x00",
        ] {
            let e = verify_mcap(bad).unwrap_err().to_string();
            assert!(
                e.contains("not an MCAP file") && !e.contains("middle of a record"),
                "{e}"
            );
        }
    }

    #[test]
    fn a_record_read_back_has_the_digest_of_the_record_written() {
        let r = record();
        let bytes = encode_log(&[(r.clone(), None)], "v").unwrap();
        let back = decode_log(&bytes).unwrap().pop().unwrap().0;
        assert_eq!(record_digest(&back), record_digest(&r));
        let mut other = r.clone();
        other.linf = Some(0.25000000000000006);
        assert_ne!(record_digest(&other), record_digest(&r));
    }
}
