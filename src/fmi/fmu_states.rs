//! FMU states: the handles given to the master by fmi2GetFMUstate, and their serialized bytes.
//!
//! A handle is the address of a slot this registry owns for as long as the instance lives. A freed
//! slot stays allocated (empty) and is reused only after [`QUARANTINE`] later frees, so a handle the
//! master frees twice (fmusim 0.0.39 passes the state itself to fmi2FreeFMUstate, then frees it
//! again) is still recognised by its address: nothing is ever read through a pointer that is not a
//! live slot's.
//!
//! Serialized form: `MAGIC`, the format version (u32 LE), the payload's length (u64 LE), its
//! FNV-1a-64 checksum (u64 LE), then the payload: the saved state in serde's postcard encoding.

use serde::Serialize;
use serde::de::DeserializeOwned;
use std::collections::VecDeque;
use std::ffi::c_void;

/// Freed slots kept out of reuse, so that a stale handle freed again is recognised.
pub const QUARANTINE: usize = 64;

/// One slot; its heap address is the handle.
struct Slot<T> {
    saved: Option<T>,
}

/// What fmi2FreeFMUstate found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Freed {
    /// A live state, now freed.
    Live,
    /// One of ours, freed before.
    Already,
    /// Not a handle of this instance.
    Unknown,
}

/// The FMU states of one instance.
pub struct FmuStates<T> {
    slots: Vec<Box<Slot<T>>>,
    /// Indices of empty slots, oldest first.
    empty: VecDeque<usize>,
}

impl<T> Default for FmuStates<T> {
    fn default() -> Self {
        FmuStates { slots: Vec::new(), empty: VecDeque::new() }
    }
}

impl<T> FmuStates<T> {
    fn index(&self, handle: *const c_void) -> Option<usize> {
        self.slots.iter().position(|slot| std::ptr::eq(&**slot as *const Slot<T> as *const c_void, handle))
    }

    fn handle(&self, index: usize) -> *mut c_void {
        &*self.slots[index] as *const Slot<T> as *mut c_void
    }

    /// Whether `handle` is the address of one of this registry's slots, live or freed (compared as an
    /// address, never read).
    pub fn is_ours(&self, handle: *const c_void) -> bool {
        self.index(handle).is_some()
    }

    /// The live state behind `handle`.
    pub fn get(&self, handle: *const c_void) -> Option<&T> {
        self.index(handle).and_then(|i| self.slots[i].saved.as_ref())
    }

    /// Stores `saved` in `reuse` if it is a live handle of ours (fmi2GetFMUstate and
    /// fmi2DeSerializeFMUstate overwrite the state the master passes), else in a new slot; returns
    /// the handle.
    pub fn store(&mut self, reuse: *const c_void, saved: T) -> *mut c_void {
        if let Some(i) = self.index(reuse)
            && self.slots[i].saved.is_some()
        {
            self.slots[i].saved = Some(saved);
            return self.handle(i);
        }
        let index = match self.empty.len() > QUARANTINE {
            true => self.empty.pop_front().expect("more than QUARANTINE empty slots"),
            false => {
                self.slots.push(Box::new(Slot { saved: None }));
                self.slots.len() - 1
            }
        };
        self.slots[index].saved = Some(saved);
        self.handle(index)
    }

    /// Frees the state behind `handle`.
    pub fn free(&mut self, handle: *const c_void) -> Freed {
        match self.index(handle) {
            None => Freed::Unknown,
            Some(i) if self.slots[i].saved.is_none() => Freed::Already,
            Some(i) => {
                self.slots[i].saved = None;
                self.empty.push_back(i);
                Freed::Live
            }
        }
    }

    /// Live states.
    pub fn live(&self) -> usize {
        self.slots.iter().filter(|slot| slot.saved.is_some()).count()
    }
}

const MAGIC: &[u8] = b"RUBSIM-FMU-STATE";
/// Raised whenever the layout of a saved state changes.
const FORMAT_VERSION: u32 = 5;
const HEADER_BYTES: usize = MAGIC.len() + 4 + 8 + 8;

/// FNV-1a, 64 bits, from `seed`.
pub(crate) fn fnv1a_64(bytes: &[u8], seed: u64) -> u64 {
    bytes.iter().fold(seed, |hash, byte| (hash ^ u64::from(*byte)).wrapping_mul(0x0000_0100_0000_01b3))
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// The checksum the header holds for `payload`.
pub fn checksum(payload: &[u8]) -> u64 {
    fnv1a_64(payload, FNV_OFFSET)
}

/// Where the payload starts in the serialized bytes (after magic, version, length, checksum).
pub const PAYLOAD_OFFSET: usize = HEADER_BYTES;

/// The bytes of a saved state.
pub fn serialize<T: Serialize>(saved: &T) -> Vec<u8> {
    let payload = postcard::to_stdvec(saved).expect("a saved state always serializes");
    let mut bytes = Vec::with_capacity(HEADER_BYTES + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&checksum(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    bytes
}

/// A saved state from its bytes, or why they are not one (the contents are checked by the caller).
pub fn deserialize<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    if bytes.len() < HEADER_BYTES || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a serialized rubsim FMU state".into());
    }
    let word = |at: usize, n: usize| -> u64 {
        let mut b = [0u8; 8];
        b[..n].copy_from_slice(&bytes[at..at + n]);
        u64::from_le_bytes(b)
    };
    let version = word(MAGIC.len(), 4);
    if version != u64::from(FORMAT_VERSION) {
        return Err(format!("serialized state format {version}, this FMU reads {FORMAT_VERSION}"));
    }
    let length = word(MAGIC.len() + 4, 8);
    let payload = &bytes[HEADER_BYTES..];
    if payload.len() as u64 != length {
        return Err(format!(
            "serialized state has {} bytes of data, its header says {length}",
            payload.len()
        ));
    }
    if checksum(payload) != word(MAGIC.len() + 12, 8) {
        return Err("serialized state is corrupted (checksum mismatch)".into());
    }
    let (saved, rest) =
        postcard::take_from_bytes(payload).map_err(|e| format!("serialized state is malformed: {e}"))?;
    if !rest.is_empty() {
        return Err("serialized state has trailing bytes".into());
    }
    Ok(saved)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_freed_handle_is_recognised_until_its_slot_is_reused() {
        let mut states = FmuStates::default();
        let first = states.store(std::ptr::null(), 1);
        assert_eq!(states.get(first), Some(&1));
        assert_eq!(states.free(first), Freed::Live);
        assert_eq!(states.free(first), Freed::Already);
        assert!(states.is_ours(first) && states.get(first).is_none());
        // The slot is not handed out again before QUARANTINE more frees.
        let mut handles = Vec::new();
        for k in 0..QUARANTINE {
            let h = states.store(std::ptr::null(), k + 10);
            assert_ne!(h, first);
            handles.push(h);
        }
        for h in &handles {
            assert_eq!(states.free(*h), Freed::Live);
        }
        assert_eq!(states.store(std::ptr::null(), 99), first);
        assert_eq!(states.live(), 1);
        assert_eq!(states.free(&7 as *const i32 as *const c_void), Freed::Unknown);
    }

    #[test]
    fn storing_into_a_live_handle_overwrites_it() {
        let mut states = FmuStates::default();
        let h = states.store(std::ptr::null(), 1);
        assert_eq!(states.store(h, 2), h);
        assert_eq!(states.get(h), Some(&2));
        assert_eq!(states.live(), 1);
    }

    #[test]
    fn serialized_states_round_trip_and_damage_is_refused() {
        let saved = (3.5f64, vec![1.0f64, f64::NAN], String::from("x"));
        let bytes = serialize(&saved);
        let back: (f64, Vec<f64>, String) = deserialize(&bytes).unwrap();
        assert_eq!((back.0, back.1[0], back.2.as_str()), (3.5, 1.0, "x"));
        assert!(back.1[1].is_nan());
        let mut damaged = bytes.clone();
        *damaged.last_mut().unwrap() ^= 1;
        assert!(deserialize::<(f64, Vec<f64>, String)>(&damaged).unwrap_err().contains("checksum"));
        assert!(
            deserialize::<(f64, Vec<f64>, String)>(&bytes[..bytes.len() - 1])
                .unwrap_err()
                .contains("header says")
        );
    }
}
