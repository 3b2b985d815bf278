//! The readers and writers on small files written in the tests.

use super::*;
use crate::text::Delimiter;
use posekit::Vector3;

fn read(text: &str, format: PoseFormat) -> Result<Trajectory> {
    read_bytes("f.txt", text.as_bytes(), format, &ReadSettings::default())
}

fn input_error(r: Result<Trajectory>) -> String {
    match r {
        Err(e @ Error::Parse { .. }) => e.to_string(),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn formats_parse_and_print() {
    for s in [
        "tum",
        "kitti",
        "g2o",
        "pose:quat",
        "pose:euler:ZYX",
        "stamped-pose:rotvec",
    ] {
        assert_eq!(s.parse::<PoseFormat>().unwrap().to_string(), s);
    }
    assert!("pose:euler:ABC".parse::<PoseFormat>().is_err());
    assert!("csv"
        .parse::<PoseFormat>()
        .unwrap_err()
        .contains("unknown pose format"));
    assert_eq!("auto".parse::<FormatChoice>(), Ok(FormatChoice::Auto));
}

#[test]
fn tum_lines_parse_with_line_numbers() {
    let t = read(
        "# timestamp tx ty tz qx qy qz qw\n1.5 1 2 3 0 0 0 2\n\n2.5 1 2 3 0 0 1 0\n",
        PoseFormat::Tum,
    )
    .unwrap();
    assert_eq!(t.entries.len(), 2);
    assert_eq!(t.entries[0].line, 2);
    assert_eq!(t.entries[1].line, 4);
    assert_eq!(t.stamps(), Some(vec![1.5, 2.5]));
    // normalised on input
    assert_eq!(t.entries[0].pose.rotation().w(), 1.0);
    let e = input_error(read("1 2 3 4 5 6 7 8\n1 2 3\n", PoseFormat::Tum));
    assert!(e.starts_with("f.txt:2: expected 8 values for tum"), "{e}");
    let e = input_error(read(
        "1 2 3 4 5 6 7 8\n\n1 2 x 4 5 6 7 8\n",
        PoseFormat::Tum,
    ));
    assert_eq!(e, "f.txt:3: 'x' is not a number (column 3)");
    let e = input_error(read("1 2 3 4 0 0 0 0\n", PoseFormat::Tum));
    assert!(e.starts_with("f.txt:1: the rotation (quat):"), "{e}");
    let e = input_error(read("1 2 nan 4 0 0 0 1\n", PoseFormat::Tum));
    assert_eq!(
        e,
        "f.txt:1: expected a finite number, found 'NaN' (column 3)"
    );
}

#[test]
fn kitti_lines_parse() {
    let t = read(
        "1 0 0 10 0 1 0 20 0 0 1 30\n0 -1 0 1 1 0 0 2 0 0 1 3\n",
        PoseFormat::Kitti,
    )
    .unwrap();
    assert_eq!(
        t.entries[0].pose.translation(),
        Vector3::new(10.0, 20.0, 30.0)
    );
    let q = t.entries[1].pose.rotation();
    assert!((q.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let e = input_error(read("1 0 0 10 0 1 0 20 0 0 2 30\n", PoseFormat::Kitti));
    assert!(e.starts_with("f.txt:1: the rotation (matrix):"), "{e}");
    assert!(e.contains("--matrix-tolerance"), "{e}");
}

#[test]
fn g2o_vertices_sorted_by_id() {
    let text = "VERTEX_SE3:QUAT 2 1 0 0 0 0 0 1\nEDGE_SE3:QUAT 0 2 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 \
                0 0 0 1 0 0 0 1 0 0 1 0 1\nVERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_XY 5 1 2\n";
    let t = read(text, PoseFormat::G2o).unwrap();
    assert_eq!(t.ids(), Some(vec![0, 2]));
    let extras = t.g2o.unwrap();
    assert_eq!((extras.edges, extras.se2_vertices), (1, 0));
    let e = input_error(read(
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n\nVERTEX_SE3:QUAT 0 1 0 0 0 0 0 1\n",
        PoseFormat::G2o,
    ));
    assert!(
        e.starts_with("f.txt:3: vertex id 0 repeated (first at line 1)"),
        "{e}"
    );
    let e = input_error(read("VERTEX_SE3:QUAT 0 0 0 0 0 0 x 1\n", PoseFormat::G2o));
    assert!(e.starts_with("f.txt:1: column "), "{e}");
}

#[test]
fn detection() {
    let d = |name: &str, text: &str| detect(name, Path::new(name), text.as_bytes());
    assert_eq!(
        d("a.txt", "# c\n1 2 3 4 5 6 7 8\n").unwrap(),
        PoseFormat::Tum
    );
    assert_eq!(
        d("a.txt", "1 2 3 4 5 6 7 8 9 10 11 12\n").unwrap(),
        PoseFormat::Kitti
    );
    assert_eq!(d("a.txt", "VERTEX_SE2 0 0 0 0\n").unwrap(), PoseFormat::G2o);
    assert_eq!(d("a.g2o", "").unwrap(), PoseFormat::G2o);
    assert!(
        matches!(d("a.txt", "1,2,3\n"), Err(e @ Error::Parse { .. }) if e.to_string().starts_with("a.txt:1: cannot tell"))
    );
}

#[test]
fn pose_tables_round_trip() {
    let t = read(
        "0.5,1,2,3,0,0,0,1\n",
        PoseFormat::StampedPose(Representation::Quat),
    )
    .unwrap();
    let settings = WriteSettings {
        degrees: true,
        delimiter: Delimiter::Comma,
        header: true,
        precision: None,
        matrix_tolerance: 1e-6,
    };
    let mut out = Vec::new();
    let fmt: PoseFormat = "pose:euler:ZYX".parse().unwrap();
    let s = write(&t, fmt, &settings, &mut out, "out").unwrap();
    assert_eq!(
        String::from_utf8(out).unwrap(),
        "tx,ty,tz,Z,Y,X\n1,2,3,0,0,0\n"
    );
    assert_eq!(s.warnings.len(), 1);
    let mut out = Vec::new();
    write(&t, PoseFormat::Kitti, &settings, &mut out, "out").unwrap();
    assert_eq!(
        String::from_utf8(out).unwrap(),
        "# r00 r01 r02 tx r10 r11 r12 ty r20 r21 r22 tz\n1 0 0 1 0 1 0 2 0 0 1 3\n"
    );
}

#[test]
fn euroc_files_parse_and_are_detected() {
    let text = "#timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, v_x\n\
                1403715524907143168,0.5,2.0,0.97,0.5,0.5,0.5,0.5,9\n\
                1403715524912143104,0.6,2.0,0.97,1,0,0,0,9\n";
    let t = read(text, PoseFormat::Euroc).unwrap();
    assert_eq!(t.len(), 2);
    // evo's stamps: the nanoseconds read as a double, divided by 1e9.
    assert_eq!(t.entries[0].stamp, Some(1403715524907143168.0 / 1e9));
    // Scalar first: (w, x, y, z) = (0.5, 0.5, 0.5, 0.5) is 120° about (1, 1, 1).
    let q = t.entries[0].pose.rotation();
    assert_eq!(q.to_array(), [0.5, 0.5, 0.5, 0.5]);
    assert_eq!(t.entries[1].line, 3);
    let d = |text: &str| detect("data.csv", Path::new("data.csv"), text.as_bytes());
    assert_eq!(d(text).unwrap(), PoseFormat::Euroc);
    // A comma table with a seconds stamp is not EuRoC.
    assert!(d("1.5,0,0,0,1,0,0,0\n").is_err());
    let e = input_error(read("1403715524907143168,0.5,2.0\n", PoseFormat::Euroc));
    assert!(
        e.starts_with("f.txt:1: expected at least 8 values for euroc"),
        "{e}"
    );
    let e = input_error(read(
        "1403715524907143168,0,0,0,0,0,0,0\n",
        PoseFormat::Euroc,
    ));
    assert!(e.starts_with("f.txt:1: the rotation (quat:wxyz):"), "{e}");
}

#[test]
fn euroc_round_trips_through_tum() {
    let t = read(
        "1403715524907143168,0.5,2,0.97,0.5,0.5,0.5,0.5\n",
        PoseFormat::Euroc,
    )
    .unwrap();
    let mut out = Vec::new();
    write(
        &t,
        PoseFormat::Euroc,
        &WriteSettings::default(),
        &mut out,
        "o",
    )
    .unwrap();
    let back = read(std::str::from_utf8(&out).unwrap(), PoseFormat::Euroc).unwrap();
    assert_eq!(back.entries[0].pose, t.entries[0].pose);
    // 1403715524.907143168 s has an ulp of 2.4e-7 s: the nanoseconds come back to it.
    assert!((back.entries[0].stamp.unwrap() - t.entries[0].stamp.unwrap()).abs() < 3e-7);
}
