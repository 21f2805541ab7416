//! The generator: identity with the reference algorithm, seeding, and
//! bit-exact checkpoints.

mod common;

use edisks_bath::{RngState, rng_from_seed};
use rand::Rng as _;

/// SplitMix64, written from Vigna's reference C.
fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Xoshiro256++, written from Blackman and Vigna's reference C.
fn xoshiro256pp(s: &mut [u64; 4]) -> u64 {
    let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
    let t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = s[3].rotate_left(45);
    result
}

#[test]
fn matches_reference_implementation() {
    for seed in [0, 1, 42, u64::MAX] {
        let mut sm = seed;
        let mut state: [u64; 4] = std::array::from_fn(|_| splitmix64(&mut sm));
        let mut rng = rng_from_seed(seed);
        assert_eq!(RngState::capture(&rng).0, state, "seeding of {seed}");
        for i in 0..1000 {
            assert_eq!(
                rng.next_u64(),
                xoshiro256pp(&mut state),
                "seed {seed}, draw {i}"
            );
        }
    }
}

#[test]
fn seed_1_is_pinned() {
    // Regression values: a change of generator or seeding breaks them.
    let mut rng = rng_from_seed(1);
    let first: Vec<u64> = (0..3).map(|_| rng.next_u64()).collect();
    assert_eq!(first, PINNED_SEED_1);
}

const PINNED_SEED_1: [u64; 3] = [
    0xcfc5_d07f_6f03_c29b,
    0xbf42_4132_963f_e08d,
    0x19a3_7d57_57aa_f520,
];

#[test]
fn capture_restore_continues_exactly() {
    let mut rng = rng_from_seed(2024);
    for _ in 0..123 {
        rng.next_u64();
    }
    let state = RngState::capture(&rng);
    let first: Vec<u64> = (0..1000).map(|_| rng.next_u64()).collect();
    let mut restored = state.restore();
    let second: Vec<u64> = (0..1000).map(|_| restored.next_u64()).collect();
    assert_eq!(first, second);
    assert_eq!(restored, rng);
    assert_eq!(RngState::capture(&state.restore()), state);
}

#[test]
fn same_seed_same_stream_and_seeds_differ() {
    let stream = |seed| {
        let mut rng = rng_from_seed(seed);
        (0..100).map(|_| rng.next_u64()).collect::<Vec<_>>()
    };
    assert_eq!(stream(7), stream(7));
    let mut firsts: Vec<Vec<u64>> = (0..200).map(stream).collect();
    firsts.sort();
    firsts.dedup();
    assert_eq!(firsts.len(), 200, "two seeds in 0..200 share a stream");
    // Neighbouring seeds share no output in their first 100 draws.
    let a = stream(10);
    let b = stream(11);
    assert!(a.iter().all(|x| !b.contains(x)));
}
