//! The integration tests, one module per file (README.md, "Tests", says what each
//! checks). One binary: built and linked once, its tests spread over the cores.

mod common;

mod clean_tree;
mod cli;
mod docs;
mod engine;
mod golden;
mod grids;
mod hard_cases;
mod kinematics;
mod memory;
mod pressure;
mod reference;
mod restart;
mod rough;
mod scenes;
mod seams;
mod shear;
mod sizes;
mod spheres;
mod spheres_walls;
mod sweep;
mod theory;
mod transients;
mod validation;
mod vibrating;
mod walls;
