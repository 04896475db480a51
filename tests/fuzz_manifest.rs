//! Property test of manifest parsing and expansion: thousands of random mutations of
//! valid manifests (bytes deleted, inserted, replaced with YAML's special characters,
//! lines swapped and duplicated) must each give a manifest or an error with a message,
//! never a panic, and never more runs than the cap. Deterministic (fixed seed) and
//! bounded in count, so it costs a few seconds in CI.
use std::panic::{catch_unwind, AssertUnwindSafe};
use tissuegrowth::experiment::{parse_manifest, DEFAULT_MAX_RUNS};

const SEEDS: &[&str] = &[
    "name: a\ngeometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}\nphysics:\n  diffusivity: [1e-4, 0.0075]\n  depletion_rate: {start: 0, stop: 0.1, count: 3}\nnumerics: {scheme: kt, cells: 64}\ntime: {end: 1, output_interval: 0.5}\n",
    "geometry:\n  - {shape: circle, radius: [0.5, 1]}\n  - {shape: star-polygon, vertices: [[0, 0], [2, 0], [1, 2]]}\n  - {shape: cross, arm_length: 0.75, width: 0.5}\nphysics: {diffusivity: 1e-4, secretion_law: concave-only}\nnumerics: {scheme: [kt, fd], cells: 32, dt: 0.01}\ntime: {end: 2, output_times: [0.5, 1]}\ncases:\n  - {physics.depletion_rate: 0.1}\n  - {physics.depletion_rate: 0.0, numerics.cells: 16}\nmax_runs: 100\n",
    "geometry: {shape: piecewise-linear, points: [[0, 1], [3.14, 0]], period: 6.283185307179586}\nphysics: {diffusivity: 0.01}\nnumerics: {scheme: fd, cells: 8, safety: 0.5, max_steps: 10, closure_fraction: 0.01}\ntime: {end: 1}\n",
];

const ALPHABET: &[u8] = b":{}[],-#\n\t\"' 0123456789.eE+-_abcxyz!&*|>%@`";

/// xorshift64*: small, deterministic, good enough to explore.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(bytes.len() + 1);
        match rng.below(6) {
            0 if !bytes.is_empty() => {
                bytes.remove(at.min(bytes.len() - 1));
            }
            1 => bytes.insert(at, ALPHABET[rng.below(ALPHABET.len())]),
            2 if !bytes.is_empty() => {
                let i = at.min(bytes.len() - 1);
                bytes[i] = ALPHABET[rng.below(ALPHABET.len())];
            }
            3 => {
                // Duplicate a line (duplicate keys, repeated list items).
                let text = String::from_utf8_lossy(&bytes).into_owned();
                let lines: Vec<&str> = text.lines().collect();
                if !lines.is_empty() {
                    let k = rng.below(lines.len());
                    let mut v: Vec<&str> = lines.clone();
                    v.insert(k, lines[k]);
                    bytes = (v.join("\n") + "\n").into_bytes();
                }
            }
            4 => {
                // A number replaced by an extreme one.
                let extremes: [&[u8]; 8] = [
                    b"-1",
                    b"0",
                    b"1e308",
                    b".nan",
                    b"-.inf",
                    b"1e-300",
                    b"99999999999999999999",
                    b"[]",
                ];
                let e = extremes[rng.below(extremes.len())];
                if let Some(p) = bytes.iter().skip(at).position(|b| b.is_ascii_digit()) {
                    let i = at + p;
                    bytes.splice(i..i + 1, e.iter().copied());
                }
            }
            _ => {
                let n = rng.below(3);
                bytes.truncate(bytes.len().saturating_sub(n));
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

#[test]
fn random_mutations_never_panic() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut accepted, mut rejected) = (0, 0);
    for i in 0..40_000 {
        let text = mutate(&mut rng, SEEDS[i % SEEDS.len()]);
        let result = catch_unwind(AssertUnwindSafe(|| parse_manifest(&text, "fuzz.yaml")));
        match result {
            Err(_) => panic!("parse_manifest panicked on:\n{text}"),
            Ok(Ok(m)) => {
                assert!(
                    !m.runs.is_empty() && m.runs.len() as u64 <= DEFAULT_MAX_RUNS.max(100),
                    "{} runs",
                    m.runs.len()
                );
                accepted += 1;
            }
            Ok(Err(e)) => {
                assert!(
                    !e.message.is_empty() && e.to_string().starts_with("fuzz.yaml"),
                    "{e}"
                );
                rejected += 1;
            }
        }
    }
    println!("{accepted} accepted, {rejected} rejected");
    assert!(
        accepted > 100 && rejected > 100,
        "the mutations explore both sides: {accepted} / {rejected}"
    );
}
