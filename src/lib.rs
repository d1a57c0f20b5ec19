//! `anticipator`: the trajectory predictor of Payeur, Le-Huy and Gosselin
//! (IEEE Trans. Industrial Electronics 42(2), 1995) and cycle-approximate
//! emulators of the hardware the paper names to run it on.
//!
//! # The data path
//! ```text
//! measurements (CSV, or a generated scenario with seeded noise)      motion
//!   -> window: the six latest samples of every DOF                     predict
//!   -> preconditioning: 1st, 2nd or 3rd differences / rho              predict
//!   -> displacement map: paper's cubic, exact cubic, or the network    predict, net
//!   -> postconditioning: add back the latest values, divide by T, T^2  predict
//!   -> prediction at t0 + T of position, velocity, acceleration
//! ```
//! Everything after the window can also run on an emulated chip: see
//! [`hardware`] for the [`hardware::Implementation`] trait that the f64
//! reference and every chip model implement, and [`harness`] for the
//! comparison of each implementation with the reference.
//!
//! # Example
//! ```
//! use anticipator::predict::{FloatPredictor, ObjectKind, PaperCubic, Rho, RhoTable, StreamingPredictor};
//! let predictor = FloatPredictor::new(PaperCubic, RhoTable::uniform(3, Rho::uniform(22.5)), 0.04)?;
//! let mut stream = StreamingPredictor::new(predictor, ObjectKind::Planar, 1);
//! let mut last = None;
//! for k in 0..6 {
//!     let t = k as f64 * 0.04;
//!     last = stream.push(&[100.0 * t, 50.0 * t, 30.0 * t])?;
//! }
//! let p = last.expect("six samples are in");
//! assert!((p.position[0] - 100.0 * 0.24).abs() < 1e-9); // exact on linear motion
//! # Ok::<(), anticipator::Error>(())
//! ```

#![warn(missing_docs)]

pub mod app;
pub mod error;
pub mod experiments;
pub mod hardware;
pub mod harness;
pub mod io;
pub mod motion;
pub mod net;
pub mod placement;
pub mod plot;
pub mod predict;
pub mod render;
pub mod studies;
pub mod work;

pub use error::{CommandOption, Error, Result};
