//! The human's goal: its predicates ([`predicate`]) and the assistant's hypotheses about it, the
//! goal space with the likelihood of the human's request ([`space`]).

pub mod predicate;
pub mod space;

pub use predicate::{goal_satisfied, Goal, PlaceRelation, Predicate, PredicateError};
pub use space::{
    count_weight, goal_classes, request_probability, GoalSpace, GoalTemplate, RequestLikelihood, MAX_COUNT, TEMPLATES,
};
