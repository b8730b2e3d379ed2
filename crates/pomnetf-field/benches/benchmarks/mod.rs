pub(crate) mod eval;
pub(crate) mod train_step;
