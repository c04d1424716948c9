pub use sb_model as model;
pub use sb_estim as estim;
