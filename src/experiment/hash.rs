//! The 64-bit FNV-1a hash: stable across platforms and versions (unlike Rust's
//! `DefaultHasher`), so that run ids and file digests never change under a new compiler.

pub fn fnv1a(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}
