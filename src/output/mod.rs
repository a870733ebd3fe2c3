//! Output: `history.csv` (one row per accepted step), `summary.json`, VTU fields with a `.pvd`
//! time series for ParaView, with the `hdf5` feature the same fields as one XDMF + HDF5 time
//! series ([`xdmf`]), and PNG figures.
//!
//! The VTU/PVD writers and the plotting helpers are written here by hand on purpose: no crate
//! writes VTK XML with the quadratic cells monofrac needs and rejects NaN, and plotters needs an
//! embedded font to draw text on machines without fontconfig (DejaVu Sans, in `assets/`).

pub mod fields;
pub mod history;
pub mod plot;
pub mod pvd;
pub mod vtu;
#[cfg(feature = "hdf5")]
pub mod xdmf;
