//! Status codes, the thread-local last-error message and the guard every entry point runs in.

use std::cell::RefCell;
use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Success.
pub const PN_OK: i32 = 0;
/// A required pointer argument was null.
pub const PN_ERR_NULL: i32 = 1;
/// A number argument was NaN or infinite.
pub const PN_ERR_NON_FINITE: i32 = 2;
/// An argument is outside its domain (a non-positive interval, an unknown mode, …).
pub const PN_ERR_INVALID: i32 = 3;
/// A caller-owned array is shorter than the result needs.
pub const PN_ERR_BUFFER: i32 = 4;
/// Valid arguments, but the computation could not produce a result (an estimator failed, no
/// residual fell in the statistics window, …).
pub const PN_ERR_FAILED: i32 = 5;
/// A bug in the library: a panic was caught at the boundary.
pub const PN_ERR_PANIC: i32 = 6;

/// A refused call: its status code and message.
#[derive(Debug)]
pub(crate) struct Failure {
    pub(crate) code: i32,
    pub(crate) message: String,
}

impl Failure {
    pub(crate) fn new(code: i32, message: impl Into<String>) -> Self {
        Self { code, message: message.into() }
    }

    pub(crate) fn invalid(message: impl std::fmt::Display) -> Self {
        Self::new(PN_ERR_INVALID, message.to_string())
    }

    pub(crate) fn failed(message: impl std::fmt::Display) -> Self {
        Self::new(PN_ERR_FAILED, message.to_string())
    }
}

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

fn set_last_error(message: String) {
    LAST_ERROR.with(|e| *e.borrow_mut() = message);
}

/// Runs one entry point: catches panics, records the message of a failure, clears it on success.
pub(crate) fn guard(f: impl FnOnce() -> Result<(), Failure>) -> i32 {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => {
            // `clear` keeps the buffer: a successful call neither allocates nor frees.
            let _ = LAST_ERROR.try_with(|e| e.borrow_mut().clear());
            PN_OK
        }
        Ok(Err(failure)) => {
            set_last_error(failure.message);
            failure.code
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic payload".to_owned());
            set_last_error(format!("internal error (a panic caught at the C boundary): {what}"));
            PN_ERR_PANIC
        }
    }
}

/// `x` if finite, else `PN_ERR_NON_FINITE` naming it.
pub(crate) fn finite(name: &str, x: f64) -> Result<f64, Failure> {
    if x.is_finite() { Ok(x) } else { Err(non_finite(name, x)) }
}

/// The `PN_ERR_NON_FINITE` failure for argument `name` of value `x`.
pub(crate) fn non_finite(name: &str, x: f64) -> Failure {
    Failure::new(PN_ERR_NON_FINITE, format!("argument `{name}` must be finite, got {x}"))
}

/// Reads `*ptr`, refusing a null pointer with `PN_ERR_NULL` naming it.
///
/// # Safety
/// `ptr` is null or points to a valid, aligned, initialised `T`.
pub(crate) unsafe fn read<T: Copy>(name: &str, ptr: *const T) -> Result<T, Failure> {
    // SAFETY: the caller guarantees that a non-null `ptr` points to a valid, aligned `T`;
    // `as_ref` handles null.
    let value = unsafe { ptr.as_ref() };
    value.copied().ok_or_else(|| null(name))
}

/// Writes `value` to `*ptr`, refusing a null pointer with `PN_ERR_NULL` naming it.
///
/// # Safety
/// `ptr` is null or points to valid, aligned, writable memory for a `T`.
pub(crate) unsafe fn write<T>(name: &str, ptr: *mut T, value: T) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(null(name));
    }
    // SAFETY: non-null, and the caller guarantees it is aligned and writable for a `T`; `write`
    // does not read or drop the old contents (which may be uninitialised).
    unsafe { ptr.write(value) };
    Ok(())
}

/// Refuses a null `ptr` before any work is done (so a failing call writes nothing).
pub(crate) fn non_null<T>(name: &str, ptr: *const T) -> Result<(), Failure> {
    if ptr.is_null() { Err(null(name)) } else { Ok(()) }
}

fn null(name: &str) -> Failure {
    Failure::new(PN_ERR_NULL, format!("argument `{name}` is a null pointer"))
}

/// Copies the calling thread's last error message into `buf` (at most `len − 1` bytes, always
/// NUL-terminated when `len > 0`, cut at a UTF-8 character boundary) and returns the length of
/// the whole message in bytes, without the NUL: a return value of `len` or more means the
/// message was cut. The message is empty after a successful call. `buf` may be null when `len`
/// is 0, to ask for the length.
///
/// # Safety
/// `buf` is null or valid for writes of `len` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_last_error(buf: *mut c_char, len: usize) -> usize {
    let copy = |message: &String| {
        let bytes = message.as_bytes();
        if !buf.is_null() && len > 0 {
            let mut n = bytes.len().min(len - 1);
            while !message.is_char_boundary(n) {
                n -= 1;
            }
            // SAFETY: `buf` is non-null and valid for `len` bytes (caller contract); we write
            // `n + 1 ≤ len` bytes, from a `String` that cannot overlap caller memory.
            unsafe {
                std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf.cast::<u8>(), n);
                buf.add(n).write(0);
            }
        }
        bytes.len()
    };
    // `with` would only panic during thread teardown; `try_with` turns that into "no message".
    catch_unwind(AssertUnwindSafe(|| LAST_ERROR.try_with(|e| copy(&e.borrow())).unwrap_or(0))).unwrap_or(0)
}

/// The name of a status code as a static NUL-terminated string (`"PN_OK"`, `"PN_ERR_NULL"`, …;
/// `"PN_UNKNOWN_STATUS"` for any other value). Never null; the caller must not free it.
#[unsafe(no_mangle)]
pub extern "C" fn pn_status_name(status: i32) -> *const c_char {
    let name: &'static std::ffi::CStr = match status {
        PN_OK => c"PN_OK",
        PN_ERR_NULL => c"PN_ERR_NULL",
        PN_ERR_NON_FINITE => c"PN_ERR_NON_FINITE",
        PN_ERR_INVALID => c"PN_ERR_INVALID",
        PN_ERR_BUFFER => c"PN_ERR_BUFFER",
        PN_ERR_FAILED => c"PN_ERR_FAILED",
        PN_ERR_PANIC => c"PN_ERR_PANIC",
        _ => c"PN_UNKNOWN_STATUS",
    };
    name.as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn last_error() -> String {
        let mut buf = [0 as c_char; 256];
        // SAFETY: `buf` is valid for 256 bytes.
        let n = unsafe { pn_last_error(buf.as_mut_ptr(), buf.len()) };
        // SAFETY: `pn_last_error` NUL-terminates within the buffer.
        let s = unsafe { std::ffi::CStr::from_ptr(buf.as_ptr()) }.to_str().expect("UTF-8").to_owned();
        assert_eq!(n, s.len());
        s
    }

    #[test]
    fn a_panic_becomes_a_status_and_a_message() {
        assert_eq!(guard(|| panic!("boom {}", 42)), PN_ERR_PANIC);
        assert!(last_error().contains("boom 42"), "{}", last_error());
        // A later success clears it.
        assert_eq!(guard(|| Ok(())), PN_OK);
        assert_eq!(last_error(), "");
    }

    #[test]
    fn a_failure_keeps_its_code_and_message() {
        assert_eq!(guard(|| Err(Failure::failed("no residual"))), PN_ERR_FAILED);
        assert_eq!(last_error(), "no residual");
    }

    #[test]
    fn truncation_stays_on_a_character_boundary() {
        // "é" is two bytes: a 3-byte buffer holds "a" and the NUL, not half a character.
        assert_eq!(guard(|| Err(Failure::invalid("aé"))), PN_ERR_INVALID);
        let mut buf = [1 as c_char; 3];
        // SAFETY: `buf` is valid for 3 bytes.
        assert_eq!(unsafe { pn_last_error(buf.as_mut_ptr(), 3) }, 3);
        assert_eq!(buf, [b'a' as c_char, 0, 1]);
    }

    #[test]
    fn errors_are_per_thread() {
        assert_eq!(guard(|| Err(Failure::invalid("here"))), PN_ERR_INVALID);
        let other = std::thread::spawn(last_error).join().expect("thread");
        assert_eq!(other, "");
        assert_eq!(last_error(), "here");
    }
}
