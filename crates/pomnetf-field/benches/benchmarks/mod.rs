pub(crate) mod train_step;
