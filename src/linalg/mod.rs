//! L0: linear algebra the solvers need beyond nalgebra's: a fixed-size Cholesky for the task
//! space, a dense one with a reusable workspace, and the tree-sparse LDL of the mass matrix.

pub mod dense_cholesky;
pub(crate) mod task_cholesky;
pub(crate) mod tree_cholesky;
