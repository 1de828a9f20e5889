//! Things that can be carried: ingredients in some state of preparation, plates, and merges of
//! them (a dish in the making).
//!
//! An [`Object`] is `Copy`, fixed-size and canonical (its items are kept sorted), so kitchen
//! states that hold the same things compare and hash equal whatever order they were merged in.

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

use super::recipe::{Ingredient, Process, Recipe};

/// The most ingredients one object can hold: the size of the largest recipe. A merge that would
/// exceed it is not allowed (such an object could never be delivered).
pub const MAX_ITEMS: usize = 4;

/// Where an ingredient is in its preparation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ItemState {
    /// As it came.
    Fresh,
    /// Chopped (only ingredients whose process is [`Process::Chop`]).
    Chopped,
    /// On a stove, `left` more steps to go. Cannot be picked up or merged.
    Cooking {
        /// Steps until it is cooked.
        left: u16,
    },
    /// Cooked, hot since step `since` (the `L_i` of the paper's coldness penalty).
    Cooked {
        /// The step at whose end it finished cooking.
        since: u16,
    },
}

/// One ingredient and its state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Item {
    /// Which ingredient.
    pub ingredient: Ingredient,
    /// Its state.
    pub state: ItemState,
}

impl Item {
    /// A fresh `ingredient`.
    pub const fn fresh(ingredient: Ingredient) -> Self {
        Self { ingredient, state: ItemState::Fresh }
    }

    /// Fully prepared: chopped if it is chopped, cooked if it is cooked.
    pub fn is_prepared(&self) -> bool {
        matches!(
            (self.ingredient.process(), self.state),
            (Process::Chop, ItemState::Chopped) | (Process::Cook, ItemState::Cooked { .. })
        )
    }

    /// Its name in the Overcooked vocabulary, `<ingredient>_<state>` with the state `fresh`,
    /// `chopped`, `cooking` or `cooked` (as in the one-hot views): `tomato_chopped`.
    pub fn name(&self) -> String {
        let state = match self.state {
            ItemState::Fresh => "fresh",
            ItemState::Chopped => "chopped",
            ItemState::Cooking { .. } => "cooking",
            ItemState::Cooked { .. } => "cooked",
        };
        format!("{}_{state}", self.ingredient.name())
    }

    /// The step it finished cooking at, if it is cooked.
    pub fn hot_since(&self) -> Option<u16> {
        match self.state {
            ItemState::Cooked { since } => Some(since),
            _ => None,
        }
    }
}

impl fmt::Display for Item {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.state {
            ItemState::Fresh => write!(f, "Fresh({})", self.ingredient),
            ItemState::Chopped => write!(f, "Chopped({})", self.ingredient),
            ItemState::Cooking { left } => write!(f, "Cooking({}, {left} left)", self.ingredient),
            ItemState::Cooked { since } => write!(f, "Cooked({}, since {since})", self.ingredient),
        }
    }
}

const FILLER: Item = Item::fresh(Ingredient::Tomato);

/// A carried or placed thing: an optional plate and up to [`MAX_ITEMS`] ingredients, never
/// nothing at all.
#[derive(Clone, Copy)]
pub struct Object {
    plate: bool,
    len: u8,
    items: [Item; MAX_ITEMS],
}

impl Object {
    /// An empty plate.
    pub const fn plate() -> Self {
        Self { plate: true, len: 0, items: [FILLER; MAX_ITEMS] }
    }

    /// One fresh `ingredient`, no plate.
    pub const fn fresh(ingredient: Ingredient) -> Self {
        Self::single(Item::fresh(ingredient))
    }

    /// One item, no plate.
    pub const fn single(item: Item) -> Self {
        let mut items = [FILLER; MAX_ITEMS];
        items[0] = item;
        Self { plate: false, len: 1, items }
    }

    /// An object made of `items` and a plate if `plate`; `None` if that is nothing at all or
    /// more than [`MAX_ITEMS`] items.
    pub fn new(plate: bool, items: &[Item]) -> Option<Self> {
        if (!plate && items.is_empty()) || items.len() > MAX_ITEMS {
            return None;
        }
        let mut out = Self { plate, len: 0, items: [FILLER; MAX_ITEMS] };
        out.items[..items.len()].copy_from_slice(items);
        out.len = items.len() as u8;
        out.items[..items.len()].sort_unstable();
        Some(out)
    }

    /// Whether it includes a plate.
    pub const fn has_plate(&self) -> bool {
        self.plate
    }

    /// Its ingredients, sorted by ingredient then state.
    pub fn items(&self) -> &[Item] {
        &self.items[..usize::from(self.len)]
    }

    /// The single item, if it is one item without a plate.
    pub fn as_single(&self) -> Option<Item> {
        (!self.plate && self.len == 1).then_some(self.items[0])
    }

    /// Its parts by name, the plate first: `["plate", "tomato_chopped", "patty_cooked"]`,
    /// `["lettuce_fresh"]` (see [`Item::name`]).
    pub fn names(&self) -> Vec<String> {
        let plate = self.plate.then(|| "plate".to_string());
        plate.into_iter().chain(self.items().iter().map(Item::name)).collect()
    }

    /// Whether it is an empty plate.
    pub const fn is_empty_plate(&self) -> bool {
        self.plate && self.len == 0
    }

    /// Whether some item is cooking (such an object stays on its stove until done).
    pub fn is_cooking(&self) -> bool {
        self.items().iter().any(|i| matches!(i.state, ItemState::Cooking { .. }))
    }

    /// Whether every item is fully prepared (a plate alone counts).
    pub fn is_prepared(&self) -> bool {
        self.items().iter().all(Item::is_prepared)
    }

    /// The two merged, if they can be: every item on both fully prepared, at most one plate
    /// between them, and at most [`MAX_ITEMS`] items together.
    pub fn merged(&self, other: &Object) -> Option<Object> {
        if (self.plate && other.plate) || !self.is_prepared() || !other.is_prepared() {
            return None;
        }
        let n = usize::from(self.len) + usize::from(other.len);
        if n > MAX_ITEMS {
            return None;
        }
        let mut items = [FILLER; MAX_ITEMS];
        items[..self.items().len()].copy_from_slice(self.items());
        items[self.items().len()..n].copy_from_slice(other.items());
        Object::new(self.plate || other.plate, &items[..n])
    }

    /// Whether it is a finished `recipe`: on a plate, exactly the recipe's ingredients, each
    /// fully prepared.
    pub fn is_dish(&self, recipe: Recipe) -> bool {
        self.plate
            && self.is_prepared()
            && self.items().len() == recipe.ingredients().len()
            && self.items().iter().map(|i| i.ingredient).eq(recipe.ingredients().iter().copied())
    }

    /// The recipe it is a finished dish of, if any.
    pub fn dish(&self) -> Option<Recipe> {
        Recipe::ALL.into_iter().find(|&r| self.is_dish(r))
    }

    /// Its coldness at step `now`: the sum over its cooked items of `now − L_i`.
    pub fn coldness(&self, now: u16) -> u32 {
        self.items().iter().filter_map(Item::hot_since).map(|since| u32::from(now.saturating_sub(since))).sum()
    }

    /// Advance cooking by one step ending at step `now`; returns an ingredient that finished, if one did.
    pub(crate) fn tick(&mut self, now: u16) -> Option<Ingredient> {
        let mut done = None;
        for item in &mut self.items[..usize::from(self.len)] {
            if let ItemState::Cooking { left } = item.state {
                if left <= 1 {
                    item.state = ItemState::Cooked { since: now };
                    done = Some(item.ingredient);
                } else {
                    item.state = ItemState::Cooking { left: left - 1 };
                }
            }
        }
        if done.is_some() {
            self.items[..usize::from(self.len)].sort_unstable();
        }
        done
    }
}

impl PartialEq for Object {
    fn eq(&self, other: &Self) -> bool {
        self.plate == other.plate && self.items() == other.items()
    }
}

impl Eq for Object {}

impl Hash for Object {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.plate.hash(state);
        self.items().hash(state);
    }
}

impl PartialOrd for Object {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Object {
    fn cmp(&self, other: &Self) -> Ordering {
        (self.plate, self.items()).cmp(&(other.plate, other.items()))
    }
}

impl fmt::Debug for Object {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Object({self})")
    }
}

impl fmt::Display for Object {
    /// `Plate[Chopped(Tomato), Cooked(Patty, since 7)]`, `Fresh(Tomato)`, `Plate[]`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.plate && self.len == 1 {
            return write!(f, "{}", self.items[0]);
        }
        f.write_str(if self.plate { "Plate[" } else { "[" })?;
        for (k, item) in self.items().iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{item}")?;
        }
        f.write_str("]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chopped(i: Ingredient) -> Object {
        Object::single(Item { ingredient: i, state: ItemState::Chopped })
    }

    fn cooked(i: Ingredient, since: u16) -> Object {
        Object::single(Item { ingredient: i, state: ItemState::Cooked { since } })
    }

    #[test]
    fn objects_are_named_part_by_part_in_the_vocabulary_never_as_debug_text() {
        let dish = Object::plate().merged(&cooked(Ingredient::Patty, 4)).unwrap().merged(&chopped(Ingredient::Tomato));
        assert_eq!(dish.unwrap().names(), ["plate", "tomato_chopped", "patty_cooked"]);
        assert_eq!(Object::fresh(Ingredient::Lettuce).names(), ["lettuce_fresh"]);
        assert_eq!(Object::plate().names(), ["plate"]);
        let cooking = Item { ingredient: Ingredient::Potato, state: ItemState::Cooking { left: 2 } };
        assert_eq!(cooking.name(), "potato_cooking");
    }

    #[test]
    fn merging_is_order_independent_and_needs_prepared_items() {
        let t = chopped(Ingredient::Tomato);
        let l = chopped(Ingredient::Lettuce);
        let p = Object::plate();
        let a = t.merged(&p).unwrap().merged(&l).unwrap();
        let b = p.merged(&l).unwrap().merged(&t).unwrap();
        assert_eq!(a, b);
        assert!(a.is_dish(Recipe::Salad));
        assert_eq!(a.dish(), Some(Recipe::Salad));
        assert!(Object::fresh(Ingredient::Tomato).merged(&p).is_none());
        assert!(p.merged(&p).is_none());
        assert!(!t.merged(&l).unwrap().is_dish(Recipe::Salad), "no plate");
    }

    #[test]
    fn merge_capacity_is_the_largest_recipe() {
        let mut o = Object::plate();
        for i in [Ingredient::Tomato, Ingredient::Lettuce, Ingredient::Onion, Ingredient::Basil] {
            o = o.merged(&chopped(i)).unwrap();
        }
        assert!(o.merged(&chopped(Ingredient::Parsley)).is_none());
    }

    #[test]
    fn coldness_sums_cooked_items() {
        let d = cooked(Ingredient::Patty, 3).merged(&cooked(Ingredient::Potato, 5)).unwrap();
        let d = d.merged(&chopped(Ingredient::Tomato)).unwrap();
        assert_eq!(d.coldness(10), 7 + 5);
    }

    #[test]
    fn tick_finishes_cooking() {
        let mut o = Object::single(Item { ingredient: Ingredient::Egg, state: ItemState::Cooking { left: 2 } });
        assert_eq!(o.tick(5), None);
        assert!(o.is_cooking());
        assert_eq!(o.tick(6), Some(Ingredient::Egg));
        assert_eq!(o.items()[0].hot_since(), Some(6));
    }
}
