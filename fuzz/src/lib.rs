//! Fuzz harness of the FMU libraries' C entry points: an importer driven by the fuzzer's bytes.
//!
//! Each target (`fuzz_targets/<library>_fmi<2|3>.rs`) hands its input to [`v2::run`] or
//! [`v3::run`] with the library's table of exported functions (`Api`: the `#[no_mangle]`
//! `fmi2*`/`fmi3*` symbols, called through their C signatures) and its model descriptions.
//! The input is read as a program: a first instantiation (valid strings, or the fuzzer's),
//! then calls chosen by the following bytes, with value-reference arrays, values, times, step
//! sizes, FMU-state handles and serialized states taken from the input, until it is
//! exhausted (at most [`MAX_CALLS`] calls). What counts as a finding, besides a crash or an
//! AddressSanitizer/LeakSanitizer report: any panic in model code, even one that the boundary
//! catches (libfuzzer-sys's panic hook aborts the process at every panic), a status outside
//! the standard's range, a string returned or logged that is not readable up to its NUL, and
//! a doStep or getter after an accepted state that crashes or panics.
#![feature(c_variadic)]
#![allow(unsafe_code, clippy::missing_safety_doc)]

use std::ffi::{CString, c_char};

pub mod v2;
pub mod v3;

/// Calls per input: bounds an input's time (a plant doStep is at most a few hundred RK4 steps).
pub const MAX_CALLS: usize = 96;

/// The fuzzer's bytes, read front to back; zeros once exhausted.
#[derive(Debug)]
pub struct Input<'a> {
    data: &'a [u8],
}

impl<'a> Input<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Input { data }
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    pub fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }

    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }

    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    pub fn u64(&mut self) -> u64 {
        (self.u32() as u64) | ((self.u32() as u64) << 32)
    }

    /// Up to `n` bytes (fewer at the end of the input).
    pub fn bytes(&mut self, n: usize) -> &'a [u8] {
        let (head, rest) = self.data.split_at(n.min(self.data.len()));
        self.data = rest;
        head
    }

    /// A length-prefixed byte string (up to 255 bytes).
    pub fn short_bytes(&mut self) -> &'a [u8] {
        let n = self.u8() as usize;
        self.bytes(n)
    }

    /// An array length: mostly small, sometimes 0 or large.
    pub fn len(&mut self) -> usize {
        match self.u8() {
            b @ 0..=199 => (b % 9) as usize,
            b @ 200..=249 => (b - 200) as usize,
            _ => self.u16() as usize % 1100,
        }
    }

    /// A double: the special values (NaN, signalling NaN, the infinities, subnormals, signed
    /// zeros, the extremes) and small numbers with high probability, any bit pattern otherwise.
    pub fn f64(&mut self) -> f64 {
        match self.u8() % 20 {
            0 => f64::NAN,
            1 => f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
            2 => -f64::NAN,
            3 => f64::INFINITY,
            4 => f64::NEG_INFINITY,
            5 => f64::from_bits(1),                      // smallest subnormal
            6 => -f64::from_bits(0x000f_ffff_ffff_ffff), // largest subnormal, negative
            7 => 0.0,
            8 => -0.0,
            9 => f64::MAX,
            10 => f64::MIN,
            11 => f64::MIN_POSITIVE,
            12 => f64::EPSILON,
            13..=16 => (self.u8() as i8) as f64 * 0.25,
            _ => f64::from_bits(self.u64()),
        }
    }

    /// A communication step size: mostly a usual one, else any double, with one exception: a
    /// finite step between 0.1 s and 10^12 s becomes 0.1 s. Such a step is legitimate, but
    /// at the smallest internal step a model accepts (the plant's dt_internal 10^-6 s, the
    /// controllers' sample_period 10^-5 s) it runs up to each model's bound of internal steps
    /// (10^6 to 10^8): minutes under ASan, which libFuzzer would report as a hang. Steps beyond
    /// 10^12 s exceed every bound and reach the refusal.
    pub fn step_size(&mut self) -> f64 {
        let h = match self.u8() % 8 {
            0 => 1e-3,
            1 => 1e-2,
            2 => 0.1,
            3 => 5e-4,
            4 => 2e-3,
            _ => self.f64(),
        };
        if h > 0.1 && h < 1e12 { 0.1 } else { h }
    }

    /// A C string from the input (any bytes but NUL; sometimes very long).
    pub fn c_string(&mut self) -> CString {
        let mut bytes: Vec<u8> = self.short_bytes().iter().copied().filter(|&b| b != 0).collect();
        if self.u8() == 0xff {
            let unit = if bytes.is_empty() { b"x".to_vec() } else { bytes };
            bytes = unit.repeat(70_000 / unit.len() + 1);
        }
        CString::new(bytes).expect("NULs removed")
    }

    /// A resource location: a file URI with odd escapes, any string, or none (`None`: NULL).
    pub fn resource_uri(&mut self) -> Option<CString> {
        let tail = self.c_string().into_bytes();
        let prefix: &[u8] = match self.u8() % 8 {
            0 => return None,
            1 => b"file:///tmp/",
            2 => b"file://localhost/",
            3 => b"file:/",
            4 => b"file:///%",
            5 => b"file:///%zz%2",
            6 => b"file:///%C3%28%00/",
            _ => b"",
        };
        Some(CString::new([prefix, &tail].concat()).unwrap_or_default())
    }
}

/// A C string argument of a test: `None` passes NULL.
pub fn ptr(s: &Option<CString>) -> *const c_char {
    s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr())
}

/// Reads every string the FMU passes to the importer (AddressSanitizer checks the reads
/// and that each is NUL-terminated); with `FUZZ_TRACE`, prints it.
///
/// # Safety
/// As the FMU passes them: NULL or NUL-terminated strings.
pub unsafe fn check_logged(strings: &[*const c_char]) {
    for &s in strings {
        if s.is_null() {
            continue;
        }
        // SAFETY: the FMU's contract, checked by AddressSanitizer.
        let text = unsafe { std::ffi::CStr::from_ptr(s) };
        if tracing() {
            eprintln!("  logged: {}", text.to_string_lossy());
        }
    }
}

/// Lets the example FMU's deliberate panics through: its `fault` parameter (1 = Panic) makes
/// doStep panic with "injected panic at t = ...", so that the conformance suite can check
/// that the boundary catches it. Every other panic still reaches libfuzzer-sys's hook, which
/// aborts: a finding.
pub fn allow_injected_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !info.payload_as_str().is_some_and(|m| m.starts_with("injected panic at t = ")) {
                previous(info);
            }
        }));
    });
}

/// Whether `FUZZ_TRACE` is set: every call and its status is printed (to read an input).
pub fn tracing() -> bool {
    static TRACE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("FUZZ_TRACE").is_some())
}

/// Re-frames a serialized FMU state around a changed payload: the declared lengths and the
/// CRC-32 are recomputed, so the fuzzer's changes reach the payload decoder. The layout is
/// `fmi_core::serialization`'s: magic (8), version (4), GUID length n (4), GUID, payload
/// length (8), payload, CRC-32 of all preceding bytes (4).
pub fn mutate_state(valid: &[u8], input: &mut Input) -> Vec<u8> {
    if valid.len() < 28 {
        return valid.to_vec();
    }
    let guid_len = u32::from_le_bytes(valid[12..16].try_into().unwrap()) as usize;
    let payload_start = 16 + guid_len + 8;
    let mut head = valid[..16 + guid_len].to_vec();
    let mut payload = valid[payload_start.min(valid.len() - 4)..valid.len() - 4].to_vec();
    for _ in 0..input.u8() % 8 {
        let at = |len: usize, input: &mut Input| if len == 0 { 0 } else { input.u16() as usize % len };
        match input.u8() % 8 {
            0 | 1 => {
                let i = at(payload.len(), input);
                if let Some(b) = payload.get_mut(i) {
                    *b = input.u8();
                }
            }
            2 => {
                // A double at any offset: most of a state is doubles.
                let i = at(payload.len(), input);
                let bits = input.f64().to_le_bytes();
                for (k, b) in bits.iter().enumerate() {
                    if let Some(p) = payload.get_mut(i + k) {
                        *p = *b;
                    }
                }
            }
            3 => {
                let i = at(payload.len() + 1, input);
                payload.insert(i.min(payload.len()), input.u8());
            }
            4 => {
                let i = at(payload.len(), input);
                if i < payload.len() {
                    payload.remove(i);
                }
            }
            5 => {
                let n = at(payload.len() + 1, input);
                payload.truncate(n);
            }
            6 => payload.extend_from_slice(input.short_bytes()),
            _ => {
                // The GUID (another model's, or damaged).
                let i = at(guid_len, input);
                if let Some(b) = head.get_mut(16 + i) {
                    *b = input.u8();
                }
            }
        }
    }
    head.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    head.extend_from_slice(&payload);
    let crc = crc32fast::hash(&head);
    head.extend_from_slice(&crc.to_le_bytes());
    head
}

/// A buffer of exactly `n` elements (so that AddressSanitizer sees a write past `n`), or
/// NULL with some inputs when `n` is 0.
pub fn buffer<T: Clone>(n: usize, fill: T) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    v.resize(n, fill);
    v.shrink_to_fit();
    v
}
