//! Integration tests of pomnetf-plan.

mod plans;
