//! ROS bags: the bags under tests/data/bags/ were written by rosbags (an implementation
//! independent of posekit) with the committed script tests/data/make_bags.py, from the TUM
//! files beside them; each container must give back exactly those poses and stamps, the
//! same evaluation as the TUM files, and survive a round trip through posekit's writers.

use posekit::{Pose3, Quat, Vector3};
use posekit_traj::format::bag::{self, Ros2Storage};
use posekit_traj::format::{read_path, ReadSettings};
use posekit_traj::{evaluate, AlignMethod, EvalOptions, FormatChoice, PoseFormat, Trajectory};
use std::path::{Path, PathBuf};

fn data(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/bags")
        .join(p)
}

fn tum(name: &str) -> Trajectory {
    read_path(
        &data(name),
        FormatChoice::Fixed(PoseFormat::Tum),
        &ReadSettings::default(),
    )
    .unwrap()
}

const CONTAINERS: [&str; 5] = [
    "ros1.bag",
    "ros1_lz4.bag",
    "ros1_bz2.bag",
    "ros2_sqlite",
    "ros2_mcap",
];

fn same(a: &Trajectory, b: &Trajectory, what: &str) {
    assert!(!a.is_empty(), "{what}: no poses");
    assert_eq!(a.len(), b.len(), "{what}: pose count");
    for (i, (x, y)) in a.entries.iter().zip(&b.entries).enumerate() {
        assert_eq!(x.stamp, y.stamp, "{what}: stamp {i}");
        assert_eq!(x.pose, y.pose, "{what}: pose {i}");
    }
}

#[test]
fn every_container_and_message_type_reads_back_the_tum_poses() {
    let (gt, est) = (tum("gt.tum"), tum("est.tum"));
    assert_eq!((gt.len(), est.len()), (520, 50));
    for c in CONTAINERS {
        let b = bag::open(&data(c)).unwrap_or_else(|e| panic!("{c}: {e}"));
        for (topic, want) in [
            ("/gt/pose", &gt),
            ("/gt/transform", &gt),
            ("/est/pose_cov", &est),
            ("/est/odom", &est),
        ] {
            let t = b
                .trajectory(topic)
                .unwrap_or_else(|e| panic!("{c} {topic}: {e}"));
            same(&t, want, &format!("{c} {topic}"));
            assert_eq!(t.name, format!("{}:{topic}", data(c).display()));
        }
        let topics = b.trajectory_topics();
        assert_eq!(topics.len(), 6, "{c}: {topics:?}");
    }
}

#[test]
fn bag_arguments_name_a_topic() {
    let arg = format!("{}:/gt/pose", data("ros1.bag").display());
    let t = read_path(
        Path::new(&arg),
        FormatChoice::Auto,
        &ReadSettings::default(),
    )
    .unwrap();
    same(&t, &tum("gt.tum"), "ros1.bag:/gt/pose");
    // A bag without a topic: the error lists its topics.
    let e = read_path(
        &data("ros2_mcap"),
        FormatChoice::Auto,
        &ReadSettings::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("name the topic as") && e.contains("/est/odom (nav_msgs/msg/Odometry, 50)"),
        "{e}"
    );
    let b = bag::open(&data("ros2_sqlite")).unwrap();
    let e = b.trajectory("/nope").unwrap_err().to_string();
    assert!(
        e.contains("no topic /nope") && e.contains("/gt/pose"),
        "{e}"
    );
    let e = b.trajectory("/tf").unwrap_err().to_string();
    assert!(
        e.contains("a TF topic: name a transform as /tf:PARENT.CHILD"),
        "{e}"
    );
    let e = b.trajectory("/tf:map.nowhere").unwrap_err().to_string();
    assert!(e.contains("are not connected in the TF tree"), "{e}");
}

#[test]
fn a_bag_gives_the_numbers_of_the_equivalent_tum_files() {
    let options = EvalOptions {
        align: AlignMethod::Se3,
        ..EvalOptions::default()
    };
    let want = evaluate(&tum("gt.tum"), &tum("est.tum"), &options).unwrap();
    assert!(want.matched > 40, "{}", want.matched);
    for c in CONTAINERS {
        let b = bag::open(&data(c)).unwrap();
        let got = evaluate(
            &b.trajectory("/gt/pose").unwrap(),
            &b.trajectory("/est/odom").unwrap(),
            &options,
        )
        .unwrap();
        assert_eq!(got.errors, want.errors, "{c}");
        assert_eq!(got.stats, want.stats, "{c}");
    }
}

fn pose(v: &serde_json::Value) -> Pose3 {
    let f = |i: usize| v[i].as_f64().unwrap();
    Pose3::from_parts(
        Quat::from_xyzw(f(3), f(4), f(5), f(6)).unwrap(),
        Vector3::new(f(0), f(1), f(2)),
    )
}

#[test]
fn tf_chains_compose_static_and_moving_transforms() {
    let fixed: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data("tf.json")).unwrap()).unwrap();
    let map_from_odom = pose(&fixed["map_from_odom"]);
    let base_from_camera = pose(&fixed["base_link_from_camera"]);
    let gt = tum("gt.tum");
    for c in CONTAINERS {
        let b = bag::open(&data(c)).unwrap();
        // map -> odom (static) -> base_link (moving: the reference) -> camera (static).
        let t = b
            .trajectory("/tf:map.camera")
            .unwrap_or_else(|e| panic!("{c}: {e}"));
        assert_eq!(t.len(), gt.len(), "{c}");
        for (e, g) in t.entries.iter().zip(&gt.entries) {
            assert_eq!(e.stamp, g.stamp);
            let want = map_from_odom.compose(g.pose).compose(base_from_camera);
            assert!(
                e.pose.approx_eq(want, 1e-15, 1e-14),
                "{c}: {:?} vs {want:?}",
                e.pose
            );
        }
        // The other way round: camera_from_map.
        let inv = b.trajectory("/tf:camera.map").unwrap();
        assert!(inv.entries[7]
            .pose
            .approx_eq(t.entries[7].pose.inverse(), 1e-15, 1e-14));
        // The moving transform alone equals the reference.
        same(&b.trajectory("/tf:odom.base_link").unwrap(), &gt, c);
    }
}

#[test]
fn ros1_constants_are_those_rosbags_writes() {
    let b = bag::open(&data("ros1.bag")).unwrap();
    let c = b
        .connections
        .iter()
        .find(|c| c.topic == "/gt/pose")
        .unwrap();
    assert_eq!(c.msgtype, "geometry_msgs/PoseStamped");
    assert_eq!(c.md5sum, bag::ROS1_POSE_STAMPED_MD5);
}

#[test]
fn ros2_constants_are_those_rosbags_writes() {
    let bytes = std::fs::read(data("ros2_mcap/ros2_mcap.mcap")).unwrap();
    let m = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .find(|m| m.channel.topic == "/gt/pose")
        .unwrap();
    let schema = m.channel.schema.as_ref().unwrap();
    assert_eq!(
        (schema.name.as_str(), schema.encoding.as_str()),
        ("geometry_msgs/msg/PoseStamped", "ros2msg")
    );
    assert_eq!(
        std::str::from_utf8(&schema.data).unwrap(),
        bag::ROS2_POSE_STAMPED_DEFINITION
    );
    let db = rusqlite::Connection::open(data("ros2_sqlite/ros2_sqlite.db3")).unwrap();
    let hash: String = db
        .query_row(
            "SELECT type_description_hash FROM topics WHERE name = '/gt/pose'",
            [],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(hash, bag::ROS2_POSE_STAMPED_HASH);
}

#[test]
fn round_trips_through_every_writer() {
    let gt = tum("gt.tum");
    let dir = tempfile::tempdir().unwrap();
    for (name, storage) in [
        ("out.bag", Ros2Storage::Sqlite),
        ("out.mcap", Ros2Storage::Sqlite),
        ("out_sqlite", Ros2Storage::Sqlite),
        ("out_mcap", Ros2Storage::Mcap),
    ] {
        let path = dir.path().join(name);
        let n = bag::write_bag(&path, &gt, "/traj", "world", storage).unwrap();
        assert_eq!(n, gt.len());
        let back =
            bag::read_bag_trajectory(&path, "/traj").unwrap_or_else(|e| panic!("{name}: {e}"));
        same(&back, &gt, name);
        // Not overwritten.
        assert!(bag::write_bag(&path, &gt, "/traj", "world", storage).is_err());
    }
    assert!(dir.path().join("out_sqlite/metadata.yaml").is_file());
    assert!(dir.path().join("out_mcap/out_mcap_0.mcap").is_file());
    // A trajectory without stamps cannot be a bag.
    let kitti = Trajectory::from_poses("k", vec![Pose3::IDENTITY], None).unwrap();
    assert!(bag::write_bag(
        &dir.path().join("k.bag"),
        &kitti,
        "/t",
        "w",
        Ros2Storage::Sqlite
    )
    .is_err());
}

#[test]
fn corrupt_bags_are_errors_not_panics() {
    let bytes = std::fs::read(data("ros1.bag")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for cut in [20, 4200, bytes.len() / 2, bytes.len() - 3] {
        let p = dir.path().join(format!("cut{cut}.bag"));
        std::fs::write(&p, &bytes[..cut]).unwrap();
        let r = bag::open(&p).and_then(|b| b.trajectory("/gt/pose"));
        assert!(r.is_err() || r.unwrap().len() < 520, "cut at {cut}");
    }
    let mcap = std::fs::read(data("ros2_mcap/ros2_mcap.mcap")).unwrap();
    let p = dir.path().join("cut.mcap");
    std::fs::write(&p, &mcap[..mcap.len() / 2]).unwrap();
    assert!(bag::open(&p).is_err());
    let p = dir.path().join("junk.db3");
    std::fs::write(&p, b"not a database at all, just text").unwrap();
    assert!(bag::open(&p).is_err());
}
