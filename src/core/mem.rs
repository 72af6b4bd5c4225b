//! Large arrays backed by huge pages where the system offers them.
//!
//! In systems of 10⁵ disks and more, every event touches a few particles, cells and tree
//! nodes at effectively random places in hundreds of megabytes: with 4 KiB pages nearly
//! every such access also misses the TLB and walks the page table. Asking Linux for
//! transparent huge pages (2 MiB, `madvise(MADV_HUGEPAGE)`) before the memory is first
//! touched removes most of those walks. Results do not depend on it: only where the
//! bytes live changes.

/// Arrays smaller than this stay on ordinary pages.
const HUGE_MIN_BYTES: usize = 1 << 20;

/// `vec![x; n]`, with huge pages requested for large arrays before they are filled.
pub fn filled<T: Clone>(n: usize, x: T) -> Vec<T> {
    let mut v: Vec<T> = Vec::with_capacity(n);
    advise_huge(v.as_ptr().cast(), n * std::mem::size_of::<T>());
    v.resize(n, x);
    v
}

/// A copy of `src` in an array allocated by [`filled`]'s rule.
pub fn copied<T: Clone>(src: &[T]) -> Vec<T> {
    let mut v: Vec<T> = Vec::with_capacity(src.len());
    advise_huge(v.as_ptr().cast(), std::mem::size_of_val(src));
    v.extend_from_slice(src);
    v
}

#[cfg(target_os = "linux")]
fn advise_huge(p: *const u8, bytes: usize) {
    if bytes < HUGE_MIN_BYTES {
        return;
    }
    const HUGE: usize = 2 << 20;
    // The whole 2 MiB pages inside the allocation.
    let start = (p as usize).div_ceil(HUGE) * HUGE;
    let end = (p as usize + bytes) / HUGE * HUGE;
    if end > start {
        // SAFETY: the range lies inside an allocation this process owns; MADV_HUGEPAGE
        // only changes how the kernel backs it, never its contents, and a refusal (no
        // THP support) is harmless, so the result is ignored.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_p: *const u8, _bytes: usize) {
    let _ = HUGE_MIN_BYTES;
}

/// From this many particles on the state (about 3 MiB and more) leaves the caches a process
/// sees here (`cargo bench --bench latency`): the engine prefetches, and the initial
/// numbering follows space ([`crate::run::init::SPATIAL_ORDER_MIN`] is this number).
pub const PREFETCH_MIN: usize = 16_384;

/// Asks the CPU to start loading the cache line holding `x` (a hint: no effect on
/// results). Large systems wait on memory at nearly every event; issuing the loads an
/// event will need as soon as their addresses are known lets them overlap instead of
/// following one another.
#[inline(always)]
pub fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch never faults and changes no state visible to the program; the
    // pointer comes from a reference.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
            (x as *const T).cast(),
        );
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

#[cfg(test)]
mod tests {
    #[test]
    fn filled_and_copied_are_plain_vectors() {
        let v = super::filled(3 << 20, 7u32);
        assert_eq!(v.len(), 3 << 20);
        assert!(v.iter().all(|&x| x == 7));
        let w = super::copied(&v[..1000]);
        assert_eq!(w, v[..1000].to_vec());
        assert!(super::filled(0, 1u8).is_empty());
    }
}
