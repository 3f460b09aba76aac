//! Node ids and the tables indexed by them, after Cranelift's entity maps:
//! an [`Id`] is a typed index, a [`NodeMap`] a `Vec` that only an [`Id`]
//! indexes. The conversion between an id and a position lives here and
//! nowhere else.
//!
//! A program's ids index every table made for it (its nodes, and each
//! pass's per-node facts, made from it with [`super::Program::map`]) and
//! nothing else. An id from another program, or of a node not yet built,
//! is a broken invariant: indexing with it panics, naming the place that
//! indexed (the pass, by its file and line) and the id.

use std::fmt;
use std::ops::{Index, IndexMut};
use std::panic::Location;

/// A node id: the position of a node in its program's
/// [`super::Program::nodes`], and of its entry in every table of that
/// program. Displayed as the bare number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Id(u32);

impl Id {
    /// The id at `index`.
    ///
    /// # Panics
    ///
    /// When `index` does not fit in 32 bits (no program has that many
    /// nodes).
    #[must_use]
    pub(crate) fn new(index: usize) -> Id {
        Id(u32::try_from(index)
            .unwrap_or_else(|_| panic!("opt: node {index} is past the 2^32 nodes a program holds")))
    }

    /// The position this id names.
    #[must_use]
    pub fn index(self) -> usize {
        // u32 into usize: the targets this crate runs on have 32 bits or more.
        self.0 as usize
    }
}

impl fmt::Display for Id {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

/// One value per node of a program, indexed by [`Id`].
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct NodeMap<T> {
    values: Vec<T>,
}

impl<T> Default for NodeMap<T> {
    fn default() -> NodeMap<T> {
        NodeMap::new()
    }
}

impl<T> NodeMap<T> {
    /// An empty table.
    #[must_use]
    pub const fn new() -> NodeMap<T> {
        NodeMap { values: Vec::new() }
    }

    /// An empty table with room for `capacity` nodes.
    #[must_use]
    pub fn with_capacity(capacity: usize) -> NodeMap<T> {
        NodeMap {
            values: Vec::with_capacity(capacity),
        }
    }

    /// The number of nodes.
    #[must_use]
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether the table has no nodes.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Appends `value` as the next node's; its id.
    pub fn push(&mut self, value: T) -> Id {
        let id = self.next_id();
        self.values.push(value);
        id
    }

    /// The id the next [`NodeMap::push`] gives.
    #[must_use]
    pub fn next_id(&self) -> Id {
        Id::new(self.values.len())
    }

    /// Whether `id` names a node of this table.
    #[must_use]
    pub fn contains(&self, id: Id) -> bool {
        id.index() < self.values.len()
    }

    /// The ids, in order.
    pub fn ids(&self) -> impl DoubleEndedIterator<Item = Id> + ExactSizeIterator + use<T> {
        (0..self.values.len()).map(Id::new)
    }

    /// The values, in id order.
    pub fn iter(&self) -> std::slice::Iter<'_, T> {
        self.values.iter()
    }

    /// The values, mutably, in id order.
    pub fn iter_mut(&mut self) -> std::slice::IterMut<'_, T> {
        self.values.iter_mut()
    }

    /// Each id with its value, in order.
    pub fn iter_enumerated(&self) -> impl DoubleEndedIterator<Item = (Id, &T)> + ExactSizeIterator {
        self.values
            .iter()
            .enumerate()
            .map(|(index, value)| (Id::new(index), value))
    }

    /// A table of the same nodes, the value of each `f` of this one's.
    #[must_use]
    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> NodeMap<U> {
        NodeMap {
            values: self.values.iter().map(f).collect(),
        }
    }

    /// The value of node `id`, `None` past the end.
    #[must_use]
    pub fn get(&self, id: Id) -> Option<&T> {
        self.values.get(id.index())
    }
}

impl<T> Index<Id> for NodeMap<T> {
    type Output = T;

    #[track_caller]
    fn index(&self, id: Id) -> &T {
        match self.values.get(id.index()) {
            Some(value) => value,
            None => out_of_range(id, self.values.len()),
        }
    }
}

impl<T> IndexMut<Id> for NodeMap<T> {
    #[track_caller]
    fn index_mut(&mut self, id: Id) -> &mut T {
        let len = self.values.len();
        match self.values.get_mut(id.index()) {
            Some(value) => value,
            None => out_of_range(id, len),
        }
    }
}

/// The panic of an id that names no node of the table indexed: at the
/// caller's file (from `src/`, the module of the pass) and line.
#[cold]
#[track_caller]
fn out_of_range(id: Id, len: usize) -> ! {
    let location = Location::caller();
    let file = location.file().replace('\\', "/");
    let file = file
        .rsplit_once("src/")
        .map_or(file.as_str(), |(_, rest)| rest);
    panic!(
        "{file}:{}: node {id} is not among the {len} nodes here (an id of another program, or of a node not built yet)",
        location.line()
    )
}

impl<T> FromIterator<T> for NodeMap<T> {
    /// The values in id order.
    fn from_iter<I: IntoIterator<Item = T>>(values: I) -> NodeMap<T> {
        NodeMap {
            values: values.into_iter().collect(),
        }
    }
}

impl<'a, T> IntoIterator for &'a NodeMap<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.values.iter()
    }
}

impl<T: PartialEq, const N: usize> PartialEq<[T; N]> for NodeMap<T> {
    /// The same values in the same order (for tests: `live == [true, false]`).
    fn eq(&self, other: &[T; N]) -> bool {
        self.values == other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_index_their_table_and_display_as_numbers() {
        let mut names = NodeMap::new();
        let a = names.push("a");
        let b = names.push("b");
        assert_eq!((a.index(), b.index(), b.to_string()), (0, 1, "1".into()));
        assert_eq!(names[b], "b");
        names[a] = "c";
        assert_eq!(names, ["c", "b"]);
        assert_eq!(names.ids().collect::<Vec<_>>(), [a, b]);
        assert_eq!(
            names.iter_enumerated().rev().collect::<Vec<_>>(),
            [(b, &"b"), (a, &"c")]
        );
        assert_eq!(names.map(|name| name.len()), [1, 1]);
        assert!(names.contains(b) && !names.contains(Id::new(2)));
        assert_eq!(names.next_id(), Id::new(2));
    }

    #[test]
    fn an_id_of_another_table_panics_naming_the_place_and_the_id() {
        let table: NodeMap<bool> = [true, false].into_iter().collect();
        let other: NodeMap<bool> = [true, false, true].into_iter().collect();
        let id = other.ids().last().expect("three ids");
        let line = line!() + 1;
        let panic = std::panic::catch_unwind(|| table[id]).expect_err("out of range");
        let message = panic.downcast_ref::<String>().expect("a formatted message");
        assert_eq!(
            *message,
            format!(
                "opt/ids.rs:{line}: node 2 is not among the 2 nodes here \
                 (an id of another program, or of a node not built yet)"
            )
        );
    }
}
