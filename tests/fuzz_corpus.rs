//! The fuzz targets' bodies (`fuzz/bodies.rs`) on the stable toolchain: the committed seeds
//! and a seeded stream of mutated inputs, so the normal test run (and CI) exercises every
//! check the fuzzers make. Fuzzing proper: `scripts/fuzz` (cargo-fuzz, libFuzzer).

#[path = "../fuzz/bodies.rs"]
mod bodies;

use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type Body = fn(&[u8]);

const TARGETS: [(&str, Body); 5] = [
    ("read_text", bodies::read_text),
    ("read_geojson", bodies::read_geojson),
    ("read_ply", bodies::read_ply),
    ("read_las", bodies::read_las),
    ("engine", bodies::engine),
];

fn corpus(target: &str) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

/// A libFuzzer-like mutation: flip, insert or delete a few bytes, or splice two inputs.
fn mutate(rng: &mut ChaCha8Rng, input: &[u8], other: &[u8]) -> Vec<u8> {
    let mut out = input.to_vec();
    for _ in 0..rng.random_range(1..6) {
        match rng.random_range(0..5) {
            0 if !out.is_empty() => {
                let i = rng.random_range(0..out.len());
                out[i] ^= 1 << rng.random_range(0..8);
            }
            1 => {
                let i = rng.random_range(0..=out.len());
                let b = *[
                    b'0', b'9', b'.', b'-', b'e', b',', b' ', b'\n', b'#', b'"', b'[', b']', 0xff,
                    0,
                ]
                .get(rng.random_range(0..14))
                .unwrap();
                out.insert(i, b);
            }
            2 if !out.is_empty() => {
                let i = rng.random_range(0..out.len());
                out.remove(i);
            }
            3 if !other.is_empty() => {
                let cut = rng.random_range(0..=out.len());
                let from = rng.random_range(0..other.len());
                out.truncate(cut);
                out.extend_from_slice(&other[from..]);
            }
            _ => out.reverse(),
        }
    }
    out
}

#[test]
fn the_corpus_passes_every_body() {
    for (target, body) in TARGETS {
        let inputs = corpus(target);
        assert!(!inputs.is_empty(), "{target}: empty corpus");
        for input in &inputs {
            body(input);
        }
    }
}

#[test]
fn seeded_mutations_pass_every_body() {
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    for (target, body) in TARGETS {
        let inputs = corpus(target);
        let rounds = if target == "engine" { 300 } else { 2000 };
        for _ in 0..rounds {
            let a = &inputs[rng.random_range(0..inputs.len())];
            let b = &inputs[rng.random_range(0..inputs.len())];
            body(&mutate(&mut rng, a, b));
        }
    }
}

#[test]
fn hostile_bytes_pass_the_readers() {
    // Binary garbage, a 10 MB line, text in numbers, lone separators.
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let garbage: Vec<u8> = (0..100_000).map(|_| rng.random()).collect();
    let long_line = {
        let mut l = b"0 ".to_vec();
        l.extend(std::iter::repeat_n(b'1', 10 << 20));
        l.push(b'\n');
        l
    };
    for input in [
        garbage,
        long_line,
        b"1,,2\n".to_vec(),
        b"\xef\xbb\xbf0 0\n".to_vec(),
        b"-\n".to_vec(),
    ] {
        for (target, body) in &TARGETS[..4] {
            let _ = target;
            body(&input);
        }
    }
}
