//! Memory grows with the number of disks, not with the box over the radius: a dilute
//! scene of tiny disks takes what a dilute scene of ordinary ones does.
//!
//! Measured with a counting allocator: each thread keeps the bytes it holds and its peak,
//! so tests running beside it do not count (a run is single-threaded).

use granular_edmd::core::engine::Control;
use granular_edmd::io::scene::Scene;
use granular_edmd::run::{RunOptions, run_scene};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static HELD: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn book(d: isize) {
    let _ = HELD.try_with(|h| {
        let now = h.get() + d;
        h.set(now);
        let _ = PEAK.try_with(|p| p.set(p.get().max(now)));
    });
}

// SAFETY: every call is forwarded to the system allocator unchanged; the counters are
// thread-local cells with constant initialisers, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            book(l.size() as isize);
        }
        p
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(l) };
        if !p.is_null() {
            book(l.size() as isize);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        book(-(l.size() as isize));
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, l, new) };
        if !q.is_null() {
            book(new as isize - l.size() as isize);
        }
        q
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// Peak heap bytes this thread held above its start while running `n` disks of radius
/// `a` (mass 1) in a 100 × 40 periodic box for a few collisions.
fn peak_bytes(n: usize, a: f64) -> usize {
    std::thread::spawn(move || {
        let text = format!(
            "version = 1\n[box]\nlx = 100.0\nly = 40.0\n[[species]]\nname = \"d\"\n\
             radius = {a}\nmass = 1.0\ncount = {n}\n[run]\nwarmup_collisions = 0\n\
             collisions = 20\n"
        );
        let scene = Scene::from_toml(&text, "dilute").expect("a valid scene");
        let base = HELD.with(|h| h.get());
        PEAK.with(|p| p.set(base));
        let out = run_scene(&scene, RunOptions::default(), &mut Control::none()).expect("run");
        assert_eq!(out.summary.n, n);
        (PEAK.with(|p| p.get()) - base) as usize
    })
    .join()
    .expect("the run thread")
}

#[test]
fn a_dilute_scene_takes_memory_by_its_disks() {
    let ordinary = peak_bytes(400, 0.1);
    let tiny = peak_bytes(400, 1e-4);
    // Before the placement grid was bounded by the disks, the tiny disks took 400 MB.
    assert!(
        tiny <= 2 * ordinary.max(1 << 20),
        "400 disks of radius 1e-4: {tiny} bytes; of radius 0.1: {ordinary}"
    );
    // O(N): four times the disks, at most about four times the bytes.
    let more = peak_bytes(1600, 1e-4);
    assert!(
        more <= 6 * tiny.max(1 << 20),
        "1600 tiny disks: {more} bytes; 400: {tiny}"
    );
}
