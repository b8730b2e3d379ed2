//! Integration tests of pomnetf-plan.
