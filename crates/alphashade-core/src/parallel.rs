//! Both cores where a stage splits: thin wrappers over rayon with the `parallel` feature,
//! plain sequential loops without it. Every result is in input order, so a stage gives the
//! same answer whatever the number of threads.

/// The value of `cell`, made by `make` if it has none — outside the cell: `make` may split
/// over the pool, and a pool thread that waited on a cell being filled (or, stealing work
/// meanwhile, came back to fill it itself) could wait for ever. Two threads asking at once
/// may both make it; the first to finish fills the cell, the other's is dropped.
pub(crate) fn once<T>(cell: &std::sync::OnceLock<T>, make: impl FnOnce() -> T) -> &T {
    if let Some(value) = cell.get() {
        return value;
    }
    let value = make();
    cell.get_or_init(|| value)
}

/// `a` and `b`, side by side.
pub(crate) fn join<A: Send, B: Send>(
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    #[cfg(feature = "parallel")]
    return rayon::join(a, b);
    #[cfg(not(feature = "parallel"))]
    (a(), b())
}

/// The number of threads stages split over.
pub(crate) fn threads() -> usize {
    #[cfg(feature = "parallel")]
    return rayon::current_num_threads();
    #[cfg(not(feature = "parallel"))]
    1
}

/// `f` over `0..len`, results in order (work handed out in runs of at least 4096).
pub(crate) fn map_indices<U: Send>(len: usize, f: impl Fn(usize) -> U + Sync + Send) -> Vec<U> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..len).into_par_iter().with_min_len(4096).map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    (0..len).map(f).collect()
}

/// `f` over `items` (each a large piece of work), results in order.
pub(crate) fn map_items<T: Send, U: Send>(
    items: Vec<T>,
    f: impl Fn(T) -> U + Sync + Send,
) -> Vec<U> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items.into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    items.into_iter().map(f).collect()
}

/// `f` over `&items[..]` (each a piece of work of its own size), results in order.
pub(crate) fn map_each<T: Sync, U: Send>(items: &[T], f: impl Fn(&T) -> U + Sync + Send) -> Vec<U> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items.par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    items.iter().map(f).collect()
}

/// `f` over consecutive chunks of `items` (the last may be shorter), results in order.
#[cfg(feature = "io")]
pub(crate) fn map_chunks<T: Sync, U: Send>(
    items: &[T],
    chunk: usize,
    f: impl Fn(&[T]) -> U + Sync + Send,
) -> Vec<U> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items.par_chunks(chunk).map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    items.chunks(chunk).map(f).collect()
}

/// `f` over consecutive mutable chunks of `items` with their index, results in order.
pub(crate) fn map_chunks_mut<T: Send, U: Send>(
    items: &mut [T],
    chunk: usize,
    f: impl Fn((usize, &mut [T])) -> U + Sync + Send,
) -> Vec<U> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items.par_chunks_mut(chunk).enumerate().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    items.chunks_mut(chunk).enumerate().map(f).collect()
}

/// `f` over consecutive mutable pieces of `items` of the given `lengths` (which must not
/// add up to more than `items.len()`), each with its index, results in order.
pub(crate) fn map_pieces_mut<T: Send, U: Send>(
    items: &mut [T],
    lengths: &[usize],
    f: impl Fn((usize, &mut [T])) -> U + Sync + Send,
) -> Vec<U> {
    let mut pieces = Vec::with_capacity(lengths.len());
    let mut rest = items;
    for &len in lengths {
        let (piece, tail) = rest.split_at_mut(len);
        pieces.push(piece);
        rest = tail;
    }
    map_items(pieces.into_iter().enumerate().collect(), f)
}

/// Sorts `items` by `key` (unstable).
pub(crate) fn sort_by_key<T: Send, K: Ord>(items: &mut [T], key: impl Fn(&T) -> K + Sync + Send) {
    #[cfg(feature = "parallel")]
    {
        use rayon::slice::ParallelSliceMut;
        items.par_sort_unstable_by_key(key);
    }
    #[cfg(not(feature = "parallel"))]
    items.sort_unstable_by_key(key);
}
