//! SVG figures of a plan (the paper's Fig. 4): [`plan_svg`](crate::svg::plan_svg), drawn through a [`Frame`](crate::svg::Frame) that maps
//! world metres (y up) to pixels (y down). The charts are in [`crate::chart`].

/// World metres to pixels, and path data for segments, arcs and hulls.
pub mod frame;
/// The plan figure.
pub mod plan;

pub use frame::{
    DRAWING_SIZE, FULL_TURN_TOLERANCE, Frame, LEGEND_WIDTH, MARGIN, arc_commands, canvas_size,
    full_turns, hull_path, segments_path_data,
};
pub use plan::{field_layer, plan_svg};
