//! Thousands of random mutations of a real serialized FMU state, each handed to
//! fmi2DeSerializeFMUstate and fmi2SetFMUstate: every one is refused with fmi2Error, or restores a
//! state from which a step ends with finite outputs inside the model (no crash, no hang). Most
//! mutations keep the header's length and checksum right, so that they reach the decoder and the
//! checks of the contents instead of stopping at the checksum.

mod c_abi;

use c_abi::*;
use rubsim::fmi::fmu_states::{PAYLOAD_OFFSET, checksum};
use rubsim::fmi::types::*;
use rubsim::fmi2_exports::*;
use rubsim::fmu::vr::*;
use std::ptr::null_mut;

/// xorshift64*: a fixed seed makes every run the same.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Sets the header's length and checksum to fit the payload.
fn reseal(bytes: &mut [u8]) {
    let payload_length = (bytes.len() - PAYLOAD_OFFSET) as u64;
    let sum = checksum(&bytes[PAYLOAD_OFFSET..]);
    bytes[PAYLOAD_OFFSET - 16..PAYLOAD_OFFSET - 8].copy_from_slice(&payload_length.to_le_bytes());
    bytes[PAYLOAD_OFFSET - 8..PAYLOAD_OFFSET].copy_from_slice(&sum.to_le_bytes());
}

/// One random change of a serialized state.
fn mutate(original: &[u8], random: &mut Random) -> Vec<u8> {
    let mut bytes = original.to_vec();
    let payload = PAYLOAD_OFFSET..bytes.len();
    match random.below(12) {
        // Bit flips in the payload, resealed.
        0..=2 => {
            for _ in 0..1 + random.below(4) {
                let at = payload.start + random.below(payload.len());
                bytes[at] ^= 1 << random.below(8);
            }
            reseal(&mut bytes);
        }
        // A number that a setter would refuse, or an absurd one, over 8 bytes of the payload.
        3..=6 => {
            let specials =
                [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, 1e300, -1e300, 1e-300, -1.0, 1e6];
            let value = match random.below(specials.len() + 1) {
                k if k < specials.len() => specials[k],
                _ => f64::from_bits(random.next()),
            };
            let at = payload.start + random.below(payload.len() - 8);
            bytes[at..at + 8].copy_from_slice(&value.to_le_bytes());
            reseal(&mut bytes);
        }
        // Cut short or lengthened, resealed.
        7 => {
            if random.below(2) == 0 {
                bytes.truncate(payload.start + random.below(payload.len()));
            } else {
                bytes.extend((0..1 + random.below(16)).map(|_| random.next() as u8));
            }
            reseal(&mut bytes);
        }
        // A change the checksum must catch.
        8 => {
            let at = payload.start + random.below(payload.len());
            bytes[at] ^= 1 << random.below(8);
        }
        // The instance's part of the saved state, at the front of the payload: its state, clock,
        // stop time and terminated flag.
        10 => {
            let at = payload.start + random.below(40.min(payload.len()));
            bytes[at] = random.next() as u8;
            reseal(&mut bytes);
        }
        // The header itself.
        _ => {
            let at = random.below(PAYLOAD_OFFSET);
            bytes[at] = random.next() as u8;
        }
    }
    bytes
}

/// What became of the mutations.
#[derive(Debug, Default)]
struct Tally {
    refused_bytes: usize,
    refused_state: usize,
    stepped: usize,
    ended: usize,
}

fn fuzz(reduced: bool, mutations: usize, seed: u64) -> Tally {
    let c = instantiate();
    // Parameters set by the master travel with the state, so mutations reach them too.
    assert_eq!(set_real(c, TIME_STEP, 2e-5), OK);
    assert_eq!(set_real(c, RUB_WINDOW, 0.05), OK);
    assert_eq!(set_real(c, FRICTION, 0.1), OK);
    if reduced {
        unsafe { assert_eq!(fmi2SetBoolean(c, &REDUCED_ORDER_MODEL, 1, &FMI2_TRUE), OK) };
    }
    start(c, None);
    // 0.06 s at 5600 rpm: the rub is on.
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.06, 0) }, OK);
    let time = 0.06;
    let mut state: fmi2FMUstate = null_mut();
    let original = unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size), OK);
        bytes
    };
    let mut random = Random(seed);
    let mut tally = Tally::default();
    for _ in 0..mutations {
        let bytes = mutate(&original, &mut random);
        let mut restored: fmi2FMUstate = null_mut();
        unsafe {
            if fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut restored) != OK
            {
                tally.refused_bytes += 1;
                continue;
            }
            let status = fmi2SetFMUstate(c, restored);
            assert_eq!(fmi2FreeFMUstate(c, &mut restored), OK);
            if status != OK {
                assert_eq!(status, ERROR);
                tally.refused_state += 1;
                continue;
            }
            // A mutated clock may have moved the state's time: step from where it says it is.
            let mut now = f64::NAN;
            let _ = fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut now);
            let now = if now.is_finite() { now } else { time };
            match fmi2DoStep(c, now, 1e-4, 0) {
                OK => {
                    tally.stepped += 1;
                    let values = outputs(c);
                    assert!(values.iter().all(|v| v.is_finite()), "non-finite outputs");
                    // x, y of the disks and rub nodes stay within the small deflections the restore
                    // admits (a tenth of the 0.4 m HPR), the penetration within the contact law.
                    for k in 0..6 {
                        for axis in 0..2 {
                            let x = get_real(c, NODE_OUTPUTS + 3 * k + axis);
                            assert!(x.abs() <= 0.05, "displacement {x} m");
                        }
                    }
                    assert!(get_real(c, RUB_PENETRATION) <= 1e-3);
                    assert!(get_real(c, RUB_NORMAL_FORCE) >= 0.0);
                }
                DISCARD => tally.ended += 1,
                other => panic!("a restored state's step returned {other}"),
            }
        }
    }
    unsafe {
        // The untouched state still restores and steps.
        assert_eq!(fmi2SetFMUstate(c, state), OK);
        assert_eq!(fmi2DoStep(c, time, 1e-4, 0), OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        fmi2FreeInstance(c);
    }
    tally
}

#[test]
fn mutated_states_are_refused_or_step_soundly() {
    let tally = fuzz(false, 3000, 0x5eed_0001);
    println!("full model: {tally:?}");
    // Both ways through are exercised: refusals at the bytes and at the contents, and restores.
    assert!(tally.refused_bytes > 300, "{tally:?}");
    assert!(tally.refused_state > 50, "{tally:?}");
    assert!(tally.stepped > 300, "{tally:?}");
}

#[test]
fn mutated_states_of_the_reduced_model_are_refused_or_step_soundly() {
    let tally = fuzz(true, 1000, 0x5eed_0002);
    println!("reduced model: {tally:?}");
    assert!(tally.refused_bytes > 100 && tally.refused_state > 10 && tally.stepped > 100, "{tally:?}");
}
