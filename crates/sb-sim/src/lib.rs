//! # sb-sim — hybrid simulator of the Switchblade perching robot (issue 5)
//!
//! §III-G of *Stair Climbing via Successive Perching*: the full nonlinear dynamics (eq 12) are
//! integrated with a variable-step Runge–Kutta method (Dormand & Prince 1980, the paper's
//! reference \[24\]), the controller runs in discrete time with a zero-order hold on u, and the
//! stiction constraint S_β switches at zero crossings of logical functions of the state.
//!
//! Module map:
//! - [`integrator`]: adaptive Dormand–Prince 5(4) with dense output and event location; one
//!   call integrates one mode segment and stops at the first mode-switching event.
//! - [`plant`]: the hybrid plant: contact modes, breakaway and sticking (inelastic impacts),
//!   energy bookkeeping.
//! - [`hybrid`]: the plant stepped in time with a held command, events handled.
//! - [`sensors`]: encoder-edge and IMU models feeding sb-estim's estimators and fusion.
//! - [`closed_loop`]: sensors → estimator → controller → ZOH → plant, every 10 ms.
//! - [`trace`]: what a run records, the end reason, Table II statistics.
//! - [`scenario`]: the named presets `balance`, `traverse`, `climb`, `descend`.
//! - [`floating`]: the floating base on the stair (issue 16); [`transfer_scenario`]: the floor →
//!   edge transfer flown on it, with its log (`switchblade transfer`, [`transfer_cli`]);
//!   [`stairs_scenario`]: the staircase's step flown whole, refused first by the planner's
//!   verdict where the robot cannot climb it (`switchblade stairs`, [`stairs_cli`]).
//! - [`calibration`]: eq (17) solved for the moments a robot at rest measures; [`perch`]: the
//!   perch procedure of a run (where it rests, what it measures, what it is designed for).
//! - [`study`]: the estimator study (completion over seeds and plant draws), on rayon.
//! - [`log`]: MCAP logs (JSON messages with JSON schemas) and reading them back.
//! - [`plot`]: SVG charts of a run for the CLI.
//! - [`cli`]: the scenario commands of the `switchblade` CLI; [`params_file`]: parameter files.
#![warn(missing_docs)]

pub mod calibration;
pub mod cli;
pub mod closed_loop;
pub mod design_study;
pub mod edge_timing;
pub mod floating;
pub mod hybrid;
pub mod integrator;
pub mod log;
pub mod memo;
pub mod params_file;
pub mod perch;
pub mod plan_cli;
pub mod plan_file;
pub mod plant;
pub mod plot;
pub mod scenario;
pub mod scene;
pub mod sensors;
pub mod stairs_cli;
pub mod stairs_scenario;
pub mod study;
pub mod telemetry;
pub mod transfer_cli;
pub mod transfer_scenario;
pub mod sweep;
pub mod trace;
