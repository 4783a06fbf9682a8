//! The pairs that [`super::share`] regroups: how many products or sums hold each, kept up to
//! date as it goes, and a pair taken out of a product.

use crate::expr::Id;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::hash::Hash;

/// For every pair, how many products (or sums) hold it and which: kept up to date as they are
/// regrouped, so that each pass costs the products it changes rather than a recount of all.
#[derive(Debug)]
pub(super) struct PairCounts<K> {
    count: HashMap<K, usize>,
    holders: HashMap<K, Vec<usize>>,
    /// `(count, pair)` each time a count changes; entries whose count is no longer the pair's
    /// are dropped as they come up.
    heap: BinaryHeap<(usize, Reverse<K>)>,
}

impl<K> Default for PairCounts<K> {
    fn default() -> Self {
        PairCounts { count: HashMap::new(), holders: HashMap::new(), heap: BinaryHeap::new() }
    }
}

impl<K: Copy + Ord + Hash> PairCounts<K> {
    pub(super) fn add(&mut self, item: usize, pairs: &[K]) {
        for &k in pairs {
            let c = self.count.entry(k).or_insert(0);
            *c += 1;
            self.heap.push((*c, Reverse(k)));
            self.holders.entry(k).or_default().push(item);
        }
    }

    pub(super) fn remove(&mut self, pairs: &[K]) {
        for k in pairs {
            if let Some(c) = self.count.get_mut(k) {
                *c -= 1;
                self.heap.push((*c, Reverse(*k)));
            }
        }
    }

    /// The pair held by the most items, if by two or more; ties to the smallest pair, so that the
    /// output depends only on the program.
    pub(super) fn most_common(&mut self) -> Option<K> {
        while let Some(&(c, Reverse(k))) = self.heap.peek() {
            if c < 2 {
                return None;
            }
            self.heap.pop();
            if self.count.get(&k) == Some(&c) {
                return Some(k);
            }
        }
        None
    }

    /// The items that held `k` at some point, in order, each once (the caller checks each).
    pub(super) fn holders(&mut self, k: K) -> Vec<usize> {
        let mut items = self.holders.remove(&k).unwrap_or_default();
        items.sort_unstable();
        items.dedup();
        items
    }
}

/// Removes one `x` and one `y` from `m` (sorted); false, leaving `m` alone, unless both are in it.
pub(super) fn take_pair(m: &mut Vec<Id>, x: Id, y: Id) -> bool {
    let Some(i) = m.iter().position(|&f| f == x) else { return false };
    let j = if x == y {
        i + 1
    } else {
        match m.iter().position(|&f| f == y) {
            Some(j) => j,
            None => return false,
        }
    };
    if j >= m.len() || m[j] != y {
        return false;
    }
    let (lo, hi) = if i < j { (i, j) } else { (j, i) };
    m.remove(hi);
    m.remove(lo);
    true
}
