//! Returning freed memory to the system between the phases of a large run.

/// Give the pages of freed memory back to the system (glibc's `malloc_trim`: every arena, not only the heap
/// top).
///
/// Why: `main` keeps freed blocks up to 256 MiB in the heap (`keep_freed_memory`, for the speed of the solvers'
/// many vectors), so the text and tables of a large model file, freed once the model is read, stay resident
/// and cannot serve the assembly's and the solvers' larger arrays. Measured on `modes --count 30` of the
/// 10⁶-inertia chain (141 MB file): the resident size after the model load fell from 1.12 to 0.51 GB. One walk
/// over the heap's free blocks: milliseconds.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub(crate) fn return_freed_memory() {
    // SAFETY: malloc_trim only releases free pages of the allocator's own arenas; it may run at any time.
    unsafe {
        libc::malloc_trim(0);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub(crate) fn return_freed_memory() {}
