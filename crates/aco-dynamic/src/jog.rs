//! Delaying a robot by a chosen amount on a leg: an S-jog on one of the alternative's lines
//! ([`datamule_geometry::jogged_line`]), clear of every hull and inside the field. Not in the
//! paper: its only delay is a whole waiting loop, which moves the phase at the next circle by
//! a fixed step.

use datamule_geometry::{HullIndex, JOG_SLIVER, Rect, Rotation, Segment, jogged_line_turning};
use serde::{Deserialize, Serialize};

use crate::{Alternative, BOUNDARY_TOLERANCE};

/// The jog of a lengthened [`Alternative`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Jog {
    /// Index in [`Alternative::segments`] of the jog's first arc; its three arcs follow each
    /// other.
    pub first_arc: usize,
    /// The length the jog adds, metres.
    pub extra: f64,
}

impl Jog {
    /// Whether segment `index` of the alternative is one of the jog's arcs.
    pub fn holds(&self, index: usize) -> bool {
        (self.first_arc..self.first_arc + 3).contains(&index)
    }
}

/// Whether the jogged line `pieces` has its three arcs, none entering a hull of `hulls` or
/// leaving `boundary`.
fn arcs_free(pieces: &[Segment], hulls: &HullIndex, boundary: Option<&Rect>) -> bool {
    let arcs: Vec<&Segment> = pieces
        .iter()
        .filter(|piece| matches!(piece, Segment::Arc(_)))
        .collect();
    arcs.len() == 3
        && arcs.iter().all(|piece| {
            hulls.is_clear(piece)
                && boundary.is_none_or(|field| field.excursion(piece) <= BOUNDARY_TOLERANCE)
        })
}

/// Where on a line a jog is tried, as shares of the room left beside its footprint: the
/// middle first.
const PLACES: [f64; 5] = [0.5, 0.25, 0.75, 0.0, 1.0];

impl Alternative {
    /// This alternative made `extra` metres longer by an S-jog of arcs of radius `radius` on
    /// one of its lines (the longest first; along it the middle, then either side; swerving
    /// left, then right), the first placement whose arcs enter no hull of `hulls` and stay
    /// inside `boundary`. Same departure and arrival; `None` when no placement is free or the
    /// jog's whole extra is beyond one jog ([`datamule_geometry::MAX_JOG_TURN`]). An
    /// alternative that already has a jog gets one jog of both extras instead (placed anew).
    ///
    /// ```
    /// use datamule_aco_dynamic::Alternative;
    /// use datamule_geometry::{HullIndex, Line, Segment};
    /// use glam::DVec2;
    /// let line = Line { from: DVec2::ZERO, to: DVec2::new(40.0, 0.0) };
    /// let direct = Alternative {
    ///     segments: vec![Segment::Line(line)], length: 40.0, depart_angle: 0.0,
    ///     arrive_angle: 0.0, passes: Vec::new(), jog: None,
    /// };
    /// let longer = direct.lengthened(2.0, 4.0, &HullIndex::new(Vec::new()), None).unwrap();
    /// assert!((longer.length - 42.0).abs() < 1e-9);
    /// assert_eq!(longer.jog.unwrap().extra, 2.0);
    /// ```
    pub fn lengthened(
        &self,
        extra: f64,
        radius: f64,
        hulls: &HullIndex,
        boundary: Option<&Rect>,
    ) -> Option<Alternative> {
        if let Some(jog) = self.jog {
            return self
                .without_jog(jog)
                .lengthened(jog.extra + extra, radius, hulls, boundary);
        }
        let mut lines: Vec<(usize, datamule_geometry::Line)> = self
            .segments
            .iter()
            .enumerate()
            .filter_map(|(index, segment)| match segment {
                Segment::Line(line) => Some((index, *line)),
                Segment::Arc(_) => None,
            })
            .collect();
        lines.sort_by(|a, b| b.1.length().total_cmp(&a.1.length()).then(a.0.cmp(&b.0)));
        let turn = datamule_geometry::jog_turn(radius, extra)?;
        let footprint = datamule_geometry::jog_footprint(radius, turn);
        for (index, line) in lines {
            let room = line.length() - footprint;
            if room < 0.0 {
                continue;
            }
            let last = self.segments.len() - 1;
            for share in PLACES {
                let at = 0.5 * footprint + share * room;
                // A jog flush with the circle it leaves or joins could have its first or last
                // arc on that circle (same radius, same sense): the stay would seem to begin
                // early or end late.
                let flush_start = index == 0 && at - 0.5 * footprint <= JOG_SLIVER;
                let flush_end = index == last && at + 0.5 * footprint >= line.length() - JOG_SLIVER;
                if flush_start || flush_end {
                    continue;
                }
                for first in [Rotation::CounterClockwise, Rotation::Clockwise] {
                    let Some(pieces) = jogged_line_turning(&line, turn, radius, first, at) else {
                        continue;
                    };
                    if !arcs_free(&pieces, hulls, boundary) {
                        continue;
                    }
                    return Some(self.with_jogged_line(index, pieces, extra));
                }
            }
        }
        None
    }
}

impl Alternative {
    /// This alternative's jog grown in place by `more` metres: the same line, the same centre
    /// point, the same side, arcs of radius `radius` (a time buffer's room for an early robot,
    /// `docs/model.md`, Time buffers). `None` when it has no jog, the grown jog does not fit
    /// on its line or beyond one jog, or an arc enters a hull of `hulls` or leaves `boundary`.
    ///
    /// ```
    /// use datamule_aco_dynamic::Alternative;
    /// use datamule_geometry::{HullIndex, Line, Segment};
    /// use glam::DVec2;
    /// let line = Line { from: DVec2::ZERO, to: DVec2::new(40.0, 0.0) };
    /// let direct = Alternative {
    ///     segments: vec![Segment::Line(line)], length: 40.0, depart_angle: 0.0,
    ///     arrive_angle: 0.0, passes: Vec::new(), jog: None,
    /// };
    /// let none = HullIndex::new(Vec::new());
    /// let jogged = direct.lengthened(2.0, 4.0, &none, None).unwrap();
    /// let grown = jogged.grown(1.0, 4.0, &none, None).unwrap();
    /// assert!((grown.length - 43.0).abs() < 1e-9);
    /// assert_eq!(grown.jog.unwrap().extra, 3.0);
    /// assert!(direct.grown(1.0, 4.0, &none, None).is_none());
    /// ```
    pub fn grown(
        &self,
        more: f64,
        radius: f64,
        hulls: &HullIndex,
        boundary: Option<&Rect>,
    ) -> Option<Alternative> {
        let jog = self.jog?;
        let arcs = self.segments.get(jog.first_arc..jog.first_arc + 3)?;
        let Segment::Arc(first_sweep) = arcs[0] else {
            return None;
        };
        let enter = arcs[0].start_pose().position;
        let leave = arcs[2].end_pose().position;
        let first = if first_sweep.sweep > 0.0 {
            Rotation::CounterClockwise
        } else {
            Rotation::Clockwise
        };
        let base = self.without_jog(jog);
        let index = jog.first_arc
            - usize::from(matches!(
                jog.first_arc
                    .checked_sub(1)
                    .and_then(|i| self.segments.get(i)),
                Some(Segment::Line(_))
            ));
        let Some(Segment::Line(line)) = base.segments.get(index) else {
            return None;
        };
        let at = line.from.distance((enter + leave) * 0.5);
        let extra = jog.extra + more;
        let pieces = datamule_geometry::jogged_line(line, extra, radius, first, at)?;
        arcs_free(&pieces, hulls, boundary).then(|| base.with_jogged_line(index, pieces, extra))
    }

    /// This alternative with its line `index` replaced by `pieces` (that line with a jog of
    /// `extra` metres, [`datamule_geometry::jogged_line`]).
    fn with_jogged_line(&self, index: usize, pieces: Vec<Segment>, extra: f64) -> Alternative {
        let first_arc = index
            + pieces
                .iter()
                .take_while(|p| matches!(p, Segment::Line(_)))
                .count();
        let mut segments = self.segments[..index].to_vec();
        segments.extend(pieces);
        segments.extend_from_slice(&self.segments[index + 1..]);
        Alternative {
            length: segments.iter().map(Segment::length).sum(),
            segments,
            depart_angle: self.depart_angle,
            arrive_angle: self.arrive_angle,
            passes: self.passes.clone(),
            jog: Some(Jog { first_arc, extra }),
        }
    }

    /// This alternative with `jog`'s three arcs (and the two parts of the line around them)
    /// replaced by the line they were cut from.
    fn without_jog(&self, jog: Jog) -> Alternative {
        let arcs = jog.first_arc..jog.first_arc + 3;
        let line_at = |index: Option<usize>| match index.and_then(|i| self.segments.get(i)) {
            Some(Segment::Line(line)) => Some(*line),
            _ => None,
        };
        // Two lines never meet in an alternative of Algorithms 3-4, so a line right before or
        // after the arcs is a part of the jogged line.
        let before = line_at(jog.first_arc.checked_sub(1));
        let after = line_at(Some(arcs.end));
        let from = before.map_or_else(
            || self.segments[arcs.start].start_pose().position,
            |line| line.from,
        );
        let to = after.map_or_else(
            || self.segments[arcs.end - 1].end_pose().position,
            |line| line.to,
        );
        let first = arcs.start - usize::from(before.is_some());
        let last = arcs.end + usize::from(after.is_some());
        let mut segments = self.segments[..first].to_vec();
        segments.push(Segment::Line(datamule_geometry::Line { from, to }));
        segments.extend_from_slice(&self.segments[last..]);
        Alternative {
            length: self.length - jog.extra,
            segments,
            depart_angle: self.depart_angle,
            arrive_angle: self.arrive_angle,
            passes: self.passes.clone(),
            jog: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use datamule_geometry::{Line, Path, jog_turn, safety_hull};
    use glam::DVec2;

    fn straight(length: f64) -> Alternative {
        let line = Line {
            from: DVec2::ZERO,
            to: DVec2::new(length, 0.0),
        };
        Alternative {
            segments: vec![Segment::Line(line)],
            length,
            depart_angle: 0.0,
            arrive_angle: 0.0,
            passes: Vec::new(),
            jog: None,
        }
    }

    #[test]
    fn a_jog_swerves_away_from_a_hull_beside_the_line() {
        // An obstacle just left of the line's middle: the jog goes right, or along the line
        // where there is room.
        let obstacle = [
            DVec2::new(18.0, 2.0),
            DVec2::new(22.0, 2.0),
            DVec2::new(20.0, 5.0),
        ];
        let hulls = HullIndex::new(vec![safety_hull(&obstacle, 0.5, 4.0).unwrap()]);
        let longer = straight(40.0).lengthened(2.0, 4.0, &hulls, None).unwrap();
        let path = Path::new(longer.segments.clone());
        assert!((path.length() - 42.0).abs() < 1e-9);
        assert!(path.max_position_gap() < 1e-9 && path.max_heading_gap() < 1e-9);
        assert!(longer.segments.iter().all(|piece| hulls.is_clear(piece)));
        let jog = longer.jog.unwrap();
        assert!(
            (0..longer.segments.len())
                .filter(|&i| jog.holds(i))
                .all(|i| matches!(longer.segments[i], Segment::Arc(_)))
        );
    }

    #[test]
    fn no_jog_outside_the_field_or_without_room() {
        let hulls = HullIndex::new(Vec::new());
        // The line runs along the field's lower edge: only a left swerve stays inside.
        let field = Rect::new(DVec2::new(-1.0, 0.0), DVec2::new(41.0, 20.0));
        let longer = straight(40.0)
            .lengthened(2.0, 4.0, &hulls, Some(&field))
            .unwrap();
        assert!(
            longer
                .segments
                .iter()
                .all(|p| field.excursion(p) <= BOUNDARY_TOLERANCE)
        );
        let flat = Rect::new(DVec2::new(-1.0, -0.5), DVec2::new(41.0, 0.5));
        assert!(
            straight(40.0)
                .lengthened(2.0, 4.0, &hulls, Some(&flat))
                .is_none()
        );
        assert!(straight(5.0).lengthened(2.0, 4.0, &hulls, None).is_none());
    }

    #[test]
    fn no_jog_is_flush_with_the_circle_a_leg_leaves_or_joins() {
        let none = HullIndex::new(Vec::new());
        let footprint = datamule_geometry::jog_footprint(4.0, jog_turn(4.0, 2.0).unwrap());
        // A leg exactly one footprint long has no place that keeps off both circles.
        assert!(
            straight(footprint)
                .lengthened(2.0, 4.0, &none, None)
                .is_none()
        );
        // With room, the jog keeps off both ends.
        let jogged = straight(footprint + 1.0)
            .lengthened(2.0, 4.0, &none, None)
            .unwrap();
        let jog = jogged.jog.unwrap();
        assert!(jog.first_arc > 0 && jog.first_arc + 3 < jogged.segments.len());
    }

    #[test]
    fn lengthening_a_jogged_alternative_makes_one_jog_of_both() {
        let hulls = HullIndex::new(Vec::new());
        let once = straight(40.0).lengthened(2.0, 4.0, &hulls, None).unwrap();
        // The same jog with no line left before or after its arcs.
        let arcs: Vec<Segment> = once
            .segments
            .iter()
            .copied()
            .filter(|s| matches!(s, Segment::Arc(_)))
            .collect();
        let bare = Alternative {
            length: arcs.iter().map(Segment::length).sum(),
            segments: arcs,
            jog: Some(Jog {
                first_arc: 0,
                extra: 2.0,
            }),
            ..straight(0.0)
        };
        for (jogged, length) in [(&once, 40.0), (&bare, bare.length - 2.0)] {
            let back = jogged.without_jog(jogged.jog.unwrap());
            assert_eq!(back.segments.len(), 1);
            let Segment::Line(line) = back.segments[0] else {
                panic!("a line");
            };
            let start = jogged.segments[0].start_pose().position;
            assert!((line.from - start).length() < 1e-9);
            assert!((line.length() - length).abs() < 1e-9);
            assert!((back.length - length).abs() < 1e-9);
        }
        let twice = once.lengthened(1.0, 4.0, &hulls, None).unwrap();
        assert_eq!(twice.jog.unwrap().extra, 3.0);
        assert!((twice.length - 43.0).abs() < 1e-9);
        let path = Path::new(twice.segments.clone());
        assert!((path.length() - twice.length).abs() < 1e-9);
        assert!(path.max_position_gap() < 1e-9 && path.max_heading_gap() < 1e-9);
        let arcs = twice
            .segments
            .iter()
            .filter(|s| matches!(s, Segment::Arc(_)));
        assert_eq!(arcs.count(), 3);
    }
}
