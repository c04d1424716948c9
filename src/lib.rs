pub use sb_control as control;
pub use sb_estim as estim;
pub use sb_model as model;
