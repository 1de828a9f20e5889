//! Ingredients, how each one is prepared, and the recipes a level can ask for.
//!
//! The table is closed: a level names ingredients and recipes from it, and an unknown name is a
//! format error. Each ingredient has exactly one preparation ([`Process`]): the salad vegetables
//! and herbs are chopped on a cutting board, everything else is cooked on a stove.

use std::fmt;

/// How an ingredient is prepared before it can go on a dish.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Process {
    /// Chopped in hand on a cutting board, in one step.
    Chop,
    /// Cooked on a stove for the level's `cook_time` steps.
    Cook,
}

/// An ingredient. The declaration order is the canonical order of ingredients on a dish.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Ingredient {
    /// Chopped.
    Tomato,
    /// Chopped.
    Lettuce,
    /// Chopped.
    Onion,
    /// Chopped.
    Basil,
    /// Chopped.
    Scallion,
    /// Chopped.
    Parsley,
    /// Cooked.
    Patty,
    /// Cooked.
    Potato,
    /// Cooked.
    Spaghetti,
    /// Cooked.
    Mushroom,
    /// Cooked.
    Cream,
    /// Cooked.
    Noodle,
    /// Cooked.
    Egg,
    /// Cooked.
    Beef,
}

impl Ingredient {
    /// Every ingredient, in canonical order.
    pub const ALL: [Ingredient; 14] = [
        Ingredient::Tomato,
        Ingredient::Lettuce,
        Ingredient::Onion,
        Ingredient::Basil,
        Ingredient::Scallion,
        Ingredient::Parsley,
        Ingredient::Patty,
        Ingredient::Potato,
        Ingredient::Spaghetti,
        Ingredient::Mushroom,
        Ingredient::Cream,
        Ingredient::Noodle,
        Ingredient::Egg,
        Ingredient::Beef,
    ];

    /// The lowercase name used in level files (`[legend]`), e.g. `patty`.
    pub const fn name(self) -> &'static str {
        match self {
            Ingredient::Tomato => "tomato",
            Ingredient::Lettuce => "lettuce",
            Ingredient::Onion => "onion",
            Ingredient::Basil => "basil",
            Ingredient::Scallion => "scallion",
            Ingredient::Parsley => "parsley",
            Ingredient::Patty => "patty",
            Ingredient::Potato => "potato",
            Ingredient::Spaghetti => "spaghetti",
            Ingredient::Mushroom => "mushroom",
            Ingredient::Cream => "cream",
            Ingredient::Noodle => "noodle",
            Ingredient::Egg => "egg",
            Ingredient::Beef => "beef",
        }
    }

    /// The ingredient called `name` (case-insensitive), if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|i| i.name().eq_ignore_ascii_case(name))
    }

    /// How it is prepared.
    pub const fn process(self) -> Process {
        match self {
            Ingredient::Tomato
            | Ingredient::Lettuce
            | Ingredient::Onion
            | Ingredient::Basil
            | Ingredient::Scallion
            | Ingredient::Parsley => Process::Chop,
            _ => Process::Cook,
        }
    }

    /// The grid character that places it without a `[legend]` entry (gym-cooking's `t`, `l`, `o`).
    pub const fn builtin_char(self) -> Option<char> {
        match self {
            Ingredient::Tomato => Some('t'),
            Ingredient::Lettuce => Some('l'),
            Ingredient::Onion => Some('o'),
            _ => None,
        }
    }
}

impl fmt::Display for Ingredient {
    /// The capitalised name, as the paper writes it (`Patty`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.name();
        let mut chars = name.chars();
        if let Some(first) = chars.next() {
            write!(f, "{}{}", first.to_ascii_uppercase(), chars.as_str())?;
        }
        Ok(())
    }
}

/// A dish to deliver: its ingredients, each prepared, on one plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Recipe {
    /// gym-cooking: Chopped(Tomato).
    SimpleTomato,
    /// gym-cooking: Chopped(Lettuce).
    SimpleLettuce,
    /// gym-cooking: Chopped(Tomato), Chopped(Lettuce).
    Salad,
    /// gym-cooking: Chopped(Tomato), Chopped(Lettuce), Chopped(Onion).
    OnionSalad,
    /// Paper: Cooked(Patty), Cooked(Potato), Chopped(Lettuce), Chopped(Tomato).
    Burger,
    /// Paper: Cooked(Spaghetti), Cooked(Mushroom), Cooked(Cream), Chopped(Basil).
    Pasta,
    /// Paper: Cooked(Noodle), Cooked(Mushroom), Cooked(Egg), Chopped(Scallion).
    Ramen,
    /// Paper ("Steak & Fries"): Cooked(Beef), Cooked(Potato), Chopped(Parsley).
    SteakFries,
}

impl Recipe {
    /// Every recipe.
    pub const ALL: [Recipe; 8] = [
        Recipe::SimpleTomato,
        Recipe::SimpleLettuce,
        Recipe::Salad,
        Recipe::OnionSalad,
        Recipe::Burger,
        Recipe::Pasta,
        Recipe::Ramen,
        Recipe::SteakFries,
    ];

    /// The name used in level files, e.g. `SteakFries`.
    pub const fn name(self) -> &'static str {
        match self {
            Recipe::SimpleTomato => "SimpleTomato",
            Recipe::SimpleLettuce => "SimpleLettuce",
            Recipe::Salad => "Salad",
            Recipe::OnionSalad => "OnionSalad",
            Recipe::Burger => "Burger",
            Recipe::Pasta => "Pasta",
            Recipe::Ramen => "Ramen",
            Recipe::SteakFries => "SteakFries",
        }
    }

    /// The recipe called `name` exactly (`Steak&Fries` is accepted for `SteakFries`).
    pub fn from_name(name: &str) -> Option<Self> {
        if name == "Steak&Fries" {
            return Some(Recipe::SteakFries);
        }
        Self::ALL.into_iter().find(|r| r.name() == name)
    }

    /// Its ingredients, once each, in canonical ([`Ingredient`] declaration) order. Each must be
    /// prepared by its [`Ingredient::process`].
    pub const fn ingredients(self) -> &'static [Ingredient] {
        use Ingredient as I;
        match self {
            Recipe::SimpleTomato => &[I::Tomato],
            Recipe::SimpleLettuce => &[I::Lettuce],
            Recipe::Salad => &[I::Tomato, I::Lettuce],
            Recipe::OnionSalad => &[I::Tomato, I::Lettuce, I::Onion],
            Recipe::Burger => &[I::Tomato, I::Lettuce, I::Patty, I::Potato],
            Recipe::Pasta => &[I::Basil, I::Spaghetti, I::Mushroom, I::Cream],
            Recipe::Ramen => &[I::Scallion, I::Mushroom, I::Noodle, I::Egg],
            Recipe::SteakFries => &[I::Parsley, I::Potato, I::Beef],
        }
    }
}

impl fmt::Display for Recipe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recipe_ingredients_are_in_canonical_order() {
        for r in Recipe::ALL {
            assert!(r.ingredients().windows(2).all(|w| w[0] < w[1]), "{r}");
            assert_eq!(Recipe::from_name(r.name()), Some(r));
        }
        assert_eq!(Recipe::from_name("Steak&Fries"), Some(Recipe::SteakFries));
        assert_eq!(Recipe::from_name("burger"), None);
    }

    #[test]
    fn processes_follow_the_paper() {
        use Ingredient as I;
        for i in [I::Tomato, I::Lettuce, I::Onion, I::Basil, I::Scallion, I::Parsley] {
            assert_eq!(i.process(), Process::Chop);
        }
        for i in [I::Patty, I::Potato, I::Spaghetti, I::Mushroom, I::Cream, I::Noodle, I::Egg, I::Beef] {
            assert_eq!(i.process(), Process::Cook);
        }
        assert_eq!(I::from_name("PATTY"), Some(I::Patty));
        assert_eq!(I::Patty.to_string(), "Patty");
    }
}
