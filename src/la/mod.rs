//! Linear-algebra building blocks on top of faer: a shared sparsity pattern, sparse LU with symbolic reuse,
//! dense helpers (balancing), Gauss–Legendre quadrature and the eigensolvers used by the modal analysis.

mod ldlt;
mod pattern;
mod sparse_ldlt;
mod sparse_lu;
mod zsolve;

pub use ldlt::{LANES, Lane, LdltLanes, SymmetricLdlt};
pub use pattern::Pattern;
pub use sparse_ldlt::SparseLdltReal;
pub use sparse_lu::{SparseLuComplex, SparseLuReal};
pub(crate) use zsolve::ZSolverProto;
pub use zsolve::{BACKWARD_ERROR_TOLERANCE, ZSolver};
pub mod dense;
pub mod qep;
mod qep_projected;
pub use qep_projected::Precondition;
pub mod quadrature;
pub mod sym_eigen;
