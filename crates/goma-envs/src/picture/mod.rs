//! Pictures (temporary module head, replaced at merge).
pub mod floor_plan;
