//! Figures: every function takes plain data and labels, draws the figure once per backend and
//! writes both `<stem>.svg` and `<stem>.png` (atomically), returning their paths.
//!
//! Nothing here knows about the rotor model or the solvers. All figures share one look
//! ([`style`]): the bundled DejaVu Sans font, the colour-blind-safe Okabe–Ito palette,
//! labelled axes with units, light grids, legends placed in the emptiest corner. Invalid data
//! (empty series, NaN or infinite values, mismatched lengths, non-positive values on a log
//! axis) give [`crate::Error::Input`] naming the figure and the offending series — never a
//! panic or a blank figure. Constant data are drawn with a padded range.
//!
//! | function | figure |
//! |---|---|
//! | [`line_plot`] | curves in stacked panels: unbalance response (amplitude, phase), time histories |
//! | [`campbell`](fn@campbell) | natural frequencies vs speed, forward/backward whirl, 1X line, critical speeds |
//! | [`orbit`] | y–z orbits at equal axis scales, one or a grid of small multiples |
//! | [`spectrum`](fn@spectrum) | amplitude vs order of 1X with labelled peaks |
//! | [`full_spectrum`](fn@full_spectrum) | two-sided spectrum of y + iz: backward whirl left, forward right |
//! | [`waterfall`] | spectrum cascade (pseudo-3-D, hidden lines removed) |
//! | [`poincare`] | Poincaré sections, small multiples with verdicts |
//! | [`bifurcation`] | Poincaré values vs a parameter |
//! | [`verdict_map`] | verdict categories over two parameters |
//! | [`mode_shape`](fn@mode_shape) | normalised mode shapes along the shaft |
//! | [`polar`](fn@polar) | polar (Nyquist) plot of a tracked order vector with speed marks |

pub mod line;
mod pen;
pub mod probe;
pub mod render;
pub mod style;

pub use line::{line_plot, Band, LinePlot, Panel, Series, VMarker};
pub use render::{figure_paths, FigureFiles};
pub mod campbell;
pub mod full_spectrum;
pub mod spectrum;
pub use campbell::{campbell, campbell_crossings, CampbellCurve, CampbellPlot, Crossing, Whirl};
pub use full_spectrum::{full_spectrum, FullSpectrumPlot};
pub use spectrum::{
    order_label, spectrum, waterfall, Peaks, SpectrumPlot, WaterfallLine, WaterfallPlot,
};
pub mod xy;
pub use xy::{orbit, poincare, OrbitData, OrbitPlot, PoincarePanel, PoincarePlot};
pub mod mode_shape;
pub mod polar;
pub mod verdict;
pub use mode_shape::{mode_shape, ModeShapeData, ModeShapePlot};
pub use polar::{polar, PolarPlot};
pub use verdict::{
    bifurcation, verdict_map, BifurcationColumn, BifurcationPlot, Category, VerdictMap,
};
