//! Allocator tuning for training with mimalloc as the global allocator (feature `mimalloc`).
//!
//! Candle's CPU backend allocates a fresh buffer for every op. With mimalloc's default purge
//! delay the freed megabytes of one training step go back to the OS and the next step faults
//! them in again, zeroing each page: a fifth of a full-size step's time was the kernel clearing
//! pages. [`retain_freed_memory`] keeps freed memory in the process instead.

/// mimalloc v3's index of `mi_option_purge_delay` (libmimalloc-sys 0.1.49, `c_src/mimalloc/v3`).
const PURGE_DELAY: libmimalloc_sys::mi_option_t = 15;

/// Its default in that version, milliseconds: checked before setting, so that a mimalloc whose
/// option numbering differs is left alone rather than mis-set.
const PURGE_DELAY_DEFAULT: std::ffi::c_long = 1000;

/// Tells mimalloc never to return freed memory to the OS (purge delay -1). Returns whether the
/// option was set; `false` when this mimalloc's option table is not the one this code knows.
/// Call it once, early, from the program that uses mimalloc as its global allocator.
pub fn retain_freed_memory() -> bool {
    // SAFETY: mi_option_get and mi_option_set only read and write mimalloc's option table;
    // they are not thread safe, hence "call once, early".
    unsafe {
        if libmimalloc_sys::mi_option_get(PURGE_DELAY) != PURGE_DELAY_DEFAULT {
            return false;
        }
        libmimalloc_sys::mi_option_set(PURGE_DELAY, -1);
        libmimalloc_sys::mi_option_get(PURGE_DELAY) == -1
    }
}
