//! The benchmark files: counts as in shared/data/pgo/SOURCES.md, lossless round trips, and
//! the positive definiteness of every information matrix.
//!
//! The two small files are shipped in tests/data/ and always tested; the others are read
//! from ../../../shared/data/pgo (relative to this crate) and skipped, with a message, when
//! that folder is absent.

mod common;

use common::{shared, shipped};
use posekit_pgo::{AnyPoseGraph, G2oFile, GraphPose, PoseGraph, ReadOptions, Record};
use std::path::PathBuf;

/// file, 3D?, poses n, edges m, odometry, loop closures, VERTEX lines
type Row = (&'static str, bool, usize, usize, usize, usize, usize);

const TABLE: &[Row] = &[
    ("tinyGrid3D.g2o", true, 9, 11, 8, 3, 9),
    ("smallGrid3D.g2o", true, 125, 297, 124, 173, 125),
    ("sphere2500.g2o", true, 2500, 4949, 2499, 2450, 2500),
    ("parking-garage.g2o", true, 1661, 6275, 1660, 4615, 1661),
    ("torus3D.g2o", true, 5000, 9048, 4999, 4049, 5000),
    ("intel.g2o", false, 1728, 2512, 1727, 785, 1728),
    ("CSAIL.g2o", false, 1045, 1172, 1044, 128, 0),
    ("M3500.g2o", false, 3500, 5453, 3499, 1954, 3500),
];

/// Every file of the table that can be found: shipped copies first.
fn files() -> Vec<(PathBuf, &'static Row)> {
    let mut out = Vec::new();
    for row in TABLE {
        let local = shipped(row.0);
        if local.exists() {
            out.push((local, row));
        }
        if let Some(p) = shared(row.0) {
            out.push((p, row));
        }
    }
    out
}

/// Every number of a record, as bits (and the ids), for bit-exact comparison.
fn bits(r: &Record) -> Vec<u64> {
    let f = |xs: &[f64]| xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    match r {
        Record::VertexSe3(v) => [vec![0, v.id], f(&v.translation), f(&v.quaternion_xyzw)].concat(),
        Record::EdgeSe3(e) => [
            vec![1, e.from, e.to],
            f(&e.translation),
            f(&e.quaternion_xyzw),
            f(&e.information_upper),
        ]
        .concat(),
        Record::VertexSe2(v) => [vec![2, v.id], f(&v.pose)].concat(),
        Record::EdgeSe2(e) => [
            vec![3, e.from, e.to],
            f(&e.measurement),
            f(&e.information_upper),
        ]
        .concat(),
        Record::Fix(x) => [vec![4], x.ids.clone()].concat(),
        _ => vec![u64::MAX],
    }
}

fn graph_bits<P: GraphPose>(g: &PoseGraph<P>) -> String {
    // Debug of f64 is shortest round-trip too, and distinguishes -0 from 0: equal strings
    // mean bit-identical numbers.
    format!(
        "{:?}|{:?}|{:?}",
        g.vertices(),
        g.edges()
            .iter()
            .map(|e| (e.from, e.to, e.measurement, e.information))
            .collect::<Vec<_>>(),
        g.fixed()
    )
}

#[test]
fn counts_match_sources_table() {
    for (path, &(name, is_3d, n, m, odo, loops, vertex_lines)) in files() {
        let file = G2oFile::read(&path, &ReadOptions::default()).unwrap();
        let vlines = file
            .records
            .iter()
            .filter(|r| matches!(r, Record::VertexSe3(_) | Record::VertexSe2(_)))
            .count();
        assert_eq!(vlines, vertex_lines, "{name}: VERTEX lines");
        let (nn, mm, oo) = match AnyPoseGraph::from_g2o(&file).unwrap() {
            AnyPoseGraph::Se3(g) => {
                assert!(is_3d, "{name} read as 3D");
                g.check_connected().unwrap();
                (
                    g.num_vertices(),
                    g.num_edges(),
                    g.edges().iter().filter(|e| g.is_odometry(e)).count(),
                )
            }
            AnyPoseGraph::Se2(g) => {
                assert!(!is_3d, "{name} read as 2D");
                g.check_connected().unwrap();
                (
                    g.num_vertices(),
                    g.num_edges(),
                    g.edges().iter().filter(|e| g.is_odometry(e)).count(),
                )
            }
        };
        assert_eq!(
            (nn, mm, oo, mm - oo),
            (n, m, odo, loops),
            "{name}: n, m, odometry, loop closures"
        );
    }
}

#[test]
fn round_trip_is_lossless() {
    for (path, &(name, is_3d, ..)) in files() {
        let text = std::fs::read_to_string(&path).unwrap();
        // File → records → text → records: the file's own numbers, bit for bit.
        let a = G2oFile::parse(&text).unwrap();
        let b = G2oFile::parse(&a.to_g2o_string()).unwrap();
        assert_eq!(a.records.len(), b.records.len(), "{name}");
        for (x, y) in a.records.iter().zip(&b.records) {
            assert_eq!(bits(x), bits(y), "{name}: line {}", x.line());
        }
        // Graph → text → graph: bit-identical (normalised quaternions stay put).
        if is_3d {
            let g = posekit_pgo::PoseGraph3::from_g2o(&a).unwrap();
            let h = posekit_pgo::PoseGraph3::from_g2o(
                &G2oFile::parse(&g.to_g2o().unwrap().to_g2o_string()).unwrap(),
            )
            .unwrap();
            assert_eq!(graph_bits(&g), graph_bits(&h), "{name}: graph round trip");
        } else {
            let g = posekit_pgo::PoseGraph2::from_g2o(&a).unwrap();
            let h = posekit_pgo::PoseGraph2::from_g2o(
                &G2oFile::parse(&g.to_g2o().unwrap().to_g2o_string()).unwrap(),
            )
            .unwrap();
            assert_eq!(graph_bits(&g), graph_bits(&h), "{name}: graph round trip");
        }
    }
}

#[test]
fn information_matrices_are_positive_definite() {
    // SOURCES.md: every information matrix of these files is positive definite (checked
    // here by a Cholesky attempt on every edge).
    for (path, &(name, is_3d, ..)) in files() {
        let report = if is_3d {
            posekit_pgo::PoseGraph3::read_g2o(&path)
                .unwrap()
                .check_information()
                .unwrap()
        } else {
            posekit_pgo::PoseGraph2::read_g2o(&path)
                .unwrap()
                .check_information()
                .unwrap()
        };
        eprintln!("{name}: {report}");
        assert_eq!(report.not_positive_definite, 0, "{name}: {report}");
    }
}

#[test]
fn shipped_copies_are_byte_identical() {
    for name in ["tinyGrid3D.g2o", "smallGrid3D.g2o"] {
        if let Some(p) = shared(name) {
            assert_eq!(
                std::fs::read(shipped(name)).unwrap(),
                std::fs::read(p).unwrap(),
                "{name}"
            );
        }
    }
}

#[test]
fn csail_vertices_are_implied_without_initial_values() {
    let Some(p) = shared("CSAIL.g2o") else { return };
    let g = posekit_pgo::PoseGraph2::read_g2o(p).unwrap();
    assert!(g
        .vertices()
        .iter()
        .all(|v| v.initial.is_none() && v.line.is_none()));
    assert!(g
        .vertices()
        .iter()
        .enumerate()
        .all(|(k, v)| v.id == k as u64));
    // written back without VERTEX lines, read again: the same graph
    let again = posekit_pgo::PoseGraph2::from_g2o(
        &G2oFile::parse(&g.to_g2o().unwrap().to_g2o_string()).unwrap(),
    )
    .unwrap();
    assert_eq!(graph_bits(&g), graph_bits(&again));
    // one pose pair is measured twice (SOURCES.md)
    let mut pairs: Vec<_> = g
        .edges()
        .iter()
        .map(|e| (e.from.min(e.to), e.from.max(e.to)))
        .collect();
    pairs.sort_unstable();
    let before = pairs.len();
    pairs.dedup();
    assert_eq!(before - pairs.len(), 1);
}
