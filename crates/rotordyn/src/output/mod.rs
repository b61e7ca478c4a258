//! Output of analysis results: tables for people, CSV, and SVG plots.

pub mod bladed_plots;
pub mod csv_out;
pub mod forced;
pub mod plots;
pub mod svg;
pub mod table;
pub mod transient_out;
