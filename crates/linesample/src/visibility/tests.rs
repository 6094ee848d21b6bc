//! Hand-worked visibility cases (Jones & Perry Fig. 2: occlusion and interpenetration).

use super::*;

fn seg(t0: f64, t1: f64, depth_c: f64, depth_slope: f64, source: u32) -> Segment {
    Segment {
        t0,
        t1,
        depth_c,
        depth_slope,
        tri: source,
        source,
        edge0: (t0 > -1.0).then_some(0),
        edge1: (t1 < 1.0).then_some(1),
    }
}

fn run(segs: &[Segment]) -> Visible {
    let mut out = Visible::default();
    resolve(segs, 1.0, &mut Scratch::default(), &mut out);
    out
}

fn piece(t0: f64, t1: f64, seg: Option<usize>) -> Piece {
    Piece { t0, t1, seg }
}

fn edge_at(t: f64, seg: usize, edge: u8) -> Option<Boundary> {
    Some(Boundary {
        t,
        kind: BoundaryKind::Edge { seg, edge },
    })
}

#[test]
fn nearer_segment_hides_the_start_of_the_farther() {
    // A (near) covers [−1, 0.2]; B (far) covers [−0.5, 1]. B's starting edge at −0.5 is
    // hidden behind A and must not appear; A's end at 0.2 is the one visible edge.
    let v = run(&[seg(-1.0, 0.2, 1.0, 0.0, 0), seg(-0.5, 1.0, 2.0, 0.0, 1)]);
    assert_eq!(
        v.pieces,
        vec![piece(-1.0, 0.2, Some(0)), piece(0.2, 1.0, Some(1))]
    );
    assert_eq!(v.boundaries, vec![edge_at(0.2, 0, 1)]);
}

#[test]
fn occluder_splits_the_farther_segment_in_two() {
    let v = run(&[seg(-1.0, 1.0, 1.0, 0.0, 0), seg(-0.3, 0.3, 0.0, 0.0, 1)]);
    assert_eq!(
        v.pieces,
        vec![
            piece(-1.0, -0.3, Some(0)),
            piece(-0.3, 0.3, Some(1)),
            piece(0.3, 1.0, Some(0))
        ]
    );
    assert_eq!(v.boundaries, vec![edge_at(-0.3, 1, 0), edge_at(0.3, 1, 1)]);
}

#[test]
fn input_order_does_not_matter() {
    let a = run(&[seg(-1.0, 1.0, 1.0, 0.0, 0), seg(-0.3, 0.3, 0.0, 0.0, 1)]);
    let b = run(&[seg(-0.3, 0.3, 0.0, 0.0, 1), seg(-1.0, 1.0, 1.0, 0.0, 0)]);
    let map = |v: &Visible| v.pieces.iter().map(|p| (p.t0, p.t1)).collect::<Vec<_>>();
    assert_eq!(map(&a), map(&b));
}

#[test]
fn interpenetrating_segments_swap_at_their_crossing() {
    // z_A = t, z_B = −t: A is nearer for t < 0, B for t > 0; they cross at 0.
    let v = run(&[seg(-1.0, 1.0, 0.0, 1.0, 0), seg(-1.0, 1.0, 0.0, -1.0, 1)]);
    assert_eq!(
        v.pieces,
        vec![piece(-1.0, 0.0, Some(0)), piece(0.0, 1.0, Some(1))]
    );
    assert_eq!(
        v.boundaries,
        vec![Some(Boundary {
            t: 0.0,
            kind: BoundaryKind::Created { a: 0, b: 1 }
        })]
    );
}

#[test]
fn crossing_outside_the_common_range_is_ignored() {
    // A: [−0.8, 0.6], z = 0.5 + t; B: [−0.4, 0.9], z = 0. The depth lines cross at −0.5,
    // outside the overlap [−0.4, 0.6], where B is nearer throughout.
    let v = run(&[seg(-0.8, 0.6, 0.5, 1.0, 0), seg(-0.4, 0.9, 0.0, 0.0, 1)]);
    assert_eq!(
        v.pieces,
        vec![
            piece(-1.0, -0.8, None),
            piece(-0.8, -0.4, Some(0)),
            piece(-0.4, 0.9, Some(1)),
            piece(0.9, 1.0, None)
        ]
    );
    assert_eq!(
        v.boundaries,
        vec![edge_at(-0.8, 0, 0), edge_at(-0.4, 1, 0), edge_at(0.9, 1, 1)]
    );
}

#[test]
fn crossing_inside_hides_the_farther_start_and_creates_an_edge() {
    // A: [−0.8, 0.6], z = 0.2 + t; B: [−0.4, 0.9], z = 0. They cross at t = −0.2: A is in
    // front on [−0.8, −0.2] (hiding B's start at −0.4), B from −0.2 to its end at 0.9.
    let v = run(&[seg(-0.8, 0.6, 0.2, 1.0, 0), seg(-0.4, 0.9, 0.0, 0.0, 1)]);
    let t = -0.2; // computed the same way as the implementation: (0 − 0.2)/(1 − 0)
    assert_eq!(
        v.pieces,
        vec![
            piece(-1.0, -0.8, None),
            piece(-0.8, t, Some(0)),
            piece(t, 0.9, Some(1)),
            piece(0.9, 1.0, None)
        ]
    );
    assert_eq!(
        v.boundaries,
        vec![
            edge_at(-0.8, 0, 0),
            Some(Boundary {
                t,
                kind: BoundaryKind::Created { a: 0, b: 1 }
            }),
            edge_at(0.9, 1, 1)
        ]
    );
}

#[test]
fn exact_depth_tie_goes_to_the_lower_source() {
    let v = run(&[seg(-1.0, 1.0, 0.0, 0.0, 7), seg(-1.0, 1.0, 0.0, 0.0, 3)]);
    assert_eq!(v.pieces, vec![piece(-1.0, 1.0, Some(1))]);
}

#[test]
fn empty_sample_is_all_background() {
    let v = run(&[]);
    assert_eq!(v.pieces, vec![piece(-1.0, 1.0, None)]);
    assert!(v.boundaries.is_empty());
}
