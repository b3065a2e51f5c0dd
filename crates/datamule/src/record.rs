//! Between the plan file's `SegmentRecord` (plain arrays, in `datamule-format`) and the
//! geometry crate's `Segment`.
//!
//! ```
//! use datamule::record::{record_segment, segment_record};
//! use datamule::{SegmentRole, geometry::{Line, Segment}};
//! use glam::DVec2;
//! let line = Segment::Line(Line { from: DVec2::ZERO, to: DVec2::new(8.0, 0.0) });
//! let record = segment_record(&line, SegmentRole::Travel, 1.0, 3.0);
//! assert_eq!((record.start_time(), record.end_time()), (1.0, 3.0));
//! assert_eq!(record_segment(&record), line);
//! ```

use datamule_format::{SegmentRecord, SegmentRole};
use datamule_geometry::{Arc, Line, Segment};
use glam::DVec2;

/// A record of `segment` driven from `start_time` to `end_time`.
pub fn segment_record(
    segment: &Segment,
    role: SegmentRole,
    start_time: f64,
    end_time: f64,
) -> SegmentRecord {
    match segment {
        Segment::Line(line) => SegmentRecord::Line {
            role,
            from: line.from.to_array(),
            to: line.to.to_array(),
            start_time,
            end_time,
        },
        Segment::Arc(arc) => SegmentRecord::Arc {
            role,
            center: arc.center.to_array(),
            radius: arc.radius,
            start_angle: arc.start_angle,
            sweep: arc.sweep,
            start_time,
            end_time,
        },
    }
}

/// A record of `segment` driven from `start_time` at speed `speed` (m/s).
pub fn segment_record_at_speed(
    segment: &Segment,
    role: SegmentRole,
    start_time: f64,
    speed: f64,
) -> SegmentRecord {
    segment_record(
        segment,
        role,
        start_time,
        start_time + segment.length() / speed,
    )
}

/// The geometric segment a record describes.
pub fn record_segment(record: &SegmentRecord) -> Segment {
    match *record {
        SegmentRecord::Line { from, to, .. } => Segment::Line(Line {
            from: DVec2::from_array(from),
            to: DVec2::from_array(to),
        }),
        SegmentRecord::Arc {
            center,
            radius,
            start_angle,
            sweep,
            ..
        } => Segment::Arc(Arc {
            center: DVec2::from_array(center),
            radius,
            start_angle,
            sweep,
        }),
    }
}
