//! Output of analysis results: tables for people, CSV, and SVG plots.

pub mod api684_out;
pub mod atomic;
pub mod blade_out;
pub mod bladed_out;
pub mod bladed_plots;
pub mod campbell_out;
pub mod csv_out;
pub mod disk_plots;
pub mod finite;
pub mod forced;
pub mod hb_out;
pub mod modal_out;
pub mod plots;
pub mod run_up_out;
pub mod signals_out;
pub mod stability_out;
pub mod static_out;
pub mod svg;
pub mod sweep_out;
pub mod table;
pub mod time_history;
pub mod transient_out;
