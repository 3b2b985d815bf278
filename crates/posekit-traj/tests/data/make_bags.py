#!/usr/bin/env python3
"""Writes the test bags of posekit-traj with rosbags (PyPI `rosbags`, which writes ROS 1
and ROS 2 bags independently of posekit), from evo's TUM fr2_desk data (tests/data/evo/):

    target/evo-venv/bin/pip install rosbags      # (evo_reference.py's venv)
    target/evo-venv/bin/python crates/posekit-traj/tests/data/make_bags.py

Into tests/data/bags/:
- gt.tum, est.tum: the first 50 ORB-SLAM poses of fr2_desk_ORB.txt and the poses of
  fr2_desk_groundtruth.txt in their time span (±0.05 s), with each stamp as a bag stores it (whole
  seconds and nanoseconds) and reads back (sec + nanosec * 1e-9, as evo): the TUM files a
  bag is equivalent to.
- ros1.bag (ROS 1, uncompressed chunks), ros1_lz4.bag and ros1_bz2.bag (compressed),
  ros2_sqlite/ (rosbag2, sqlite3 storage), ros2_mcap/ (rosbag2, MCAP storage), each with
    /gt/pose        geometry_msgs/PoseStamped               the reference
    /gt/transform   geometry_msgs/TransformStamped          the reference again
    /est/pose_cov   geometry_msgs/PoseWithCovarianceStamped the estimate
    /est/odom       nav_msgs/Odometry                       the estimate again
    /tf             tf2_msgs/TFMessage   odom -> base_link (the reference's poses)
    /tf_static      tf2_msgs/TFMessage   map -> odom and base_link -> camera (fixed)
- tf.json: the two fixed transforms (x, y, z, qx, qy, qz, qw), so that the test can
  compose /tf:map.camera itself.

Then, if a posekit binary is built (target/release or target/debug), it checks the other
direction: posekit writes gt.tum as a ROS 1 bag and as ROS 2 bags (sqlite3, mcap) and
rosbags must read back exactly the numbers of gt.tum (nothing is written for that).
"""
import subprocess
import tempfile
import json
import os
import shutil

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

HERE = os.path.dirname(os.path.abspath(__file__))
EVO = os.path.join(HERE, "evo")
OUT = os.path.join(HERE, "bags")
N = 50
MAP_FROM_ODOM = (1.0, -2.0, 0.5, 0.0, 0.0, 0.25881904510252074, 0.9659258262890683)  # 30° yaw
BASE_FROM_CAMERA = (0.1, 0.0, 0.3, -0.5, 0.5, -0.5, 0.5)  # a camera looking forward


def read_tum(path):
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    return np.array(rows, dtype=float)


def split_stamp(t):
    sec = int(t // 1)
    nanosec = int(round((t - sec) * 1e9))
    if nanosec == 1_000_000_000:
        sec, nanosec = sec + 1, 0
    return sec, nanosec


def main():
    est = read_tum(os.path.join(EVO, "fr2_desk_ORB.txt"))[:N]
    gt = read_tum(os.path.join(EVO, "fr2_desk_groundtruth.txt"))
    gt = gt[(gt[:, 0] >= est[0, 0] - 0.05) & (gt[:, 0] <= est[-1, 0] + 0.05)]
    if os.path.exists(OUT):
        shutil.rmtree(OUT)
    os.makedirs(OUT)
    for name, rows in [("gt", gt), ("est", est)]:
        with open(os.path.join(OUT, f"{name}.tum"), "w") as f:
            for r in rows:
                sec, ns = split_stamp(r[0])
                values = [sec + ns * 1e-9] + list(r[1:])
                f.write(" ".join(repr(float(v)) for v in values) + "\n")
    with open(os.path.join(OUT, "tf.json"), "w") as f:
        json.dump({"map_from_odom": MAP_FROM_ODOM, "base_link_from_camera": BASE_FROM_CAMERA}, f)

    def write(writer, store, ros1):
        t = store.types
        Time = t["builtin_interfaces/msg/Time"]
        Header = t["std_msgs/msg/Header"]
        Point, Quat, Vec3 = (t["geometry_msgs/msg/Point"], t["geometry_msgs/msg/Quaternion"],
                             t["geometry_msgs/msg/Vector3"])
        Pose, Transform = t["geometry_msgs/msg/Pose"], t["geometry_msgs/msg/Transform"]
        PoseStamped = t["geometry_msgs/msg/PoseStamped"]
        TransformStamped = t["geometry_msgs/msg/TransformStamped"]
        PoseCov = t["geometry_msgs/msg/PoseWithCovariance"]
        PoseCovStamped = t["geometry_msgs/msg/PoseWithCovarianceStamped"]
        Twist, TwistCov = t["geometry_msgs/msg/Twist"], t["geometry_msgs/msg/TwistWithCovariance"]
        Odometry = t["nav_msgs/msg/Odometry"]
        TFMessage = t["tf2_msgs/msg/TFMessage"]
        seq = [0]

        def header(stamp, frame):
            sec, ns = split_stamp(stamp)
            seq[0] += 1
            if ros1:
                return Header(seq=seq[0], stamp=Time(sec=sec, nanosec=ns), frame_id=frame)
            return Header(stamp=Time(sec=sec, nanosec=ns), frame_id=frame)

        def pose(r):
            return Pose(position=Point(x=r[1], y=r[2], z=r[3]),
                        orientation=Quat(x=r[4], y=r[5], z=r[6], w=r[7]))

        def transform(r):
            return Transform(translation=Vec3(x=r[1], y=r[2], z=r[3]),
                             rotation=Quat(x=r[4], y=r[5], z=r[6], w=r[7]))

        cov = np.arange(36, dtype=np.float64) * 1e-3
        zero_twist = TwistCov(twist=Twist(linear=Vec3(x=0.1, y=0.0, z=0.0),
                                          angular=Vec3(x=0.0, y=0.0, z=0.2)),
                              covariance=np.zeros(36))
        serialize = store.serialize_ros1 if ros1 else store.serialize_cdr
        conns = {}

        def put(topic, msg, stamp):
            msgtype = msg.__msgtype__
            if topic not in conns:
                conns[topic] = writer.add_connection(topic, msgtype, typestore=store)
            writer.write(conns[topic], int(round(stamp * 1e9)), serialize(msg, msgtype))

        static = TFMessage(transforms=[
            TransformStamped(header=header(gt[0, 0], "map"), child_frame_id="odom",
                             transform=transform((0,) + MAP_FROM_ODOM)),
            TransformStamped(header=header(gt[0, 0], "base_link"), child_frame_id="camera",
                             transform=transform((0,) + BASE_FROM_CAMERA)),
        ])
        put("/tf_static", static, gt[0, 0])
        # Messages in time order, as a recorder writes them.
        events = [(r[0], "gt", r) for r in gt] + [(r[0], "est", r) for r in est]
        events.sort(key=lambda e: (e[0], e[1]))
        for stamp, kind, r in events:
            if kind == "gt":
                put("/gt/pose", PoseStamped(header=header(stamp, "world"), pose=pose(r)), stamp)
                put("/gt/transform", TransformStamped(header=header(stamp, "world"),
                                                      child_frame_id="kinect",
                                                      transform=transform(r)), stamp)
                put("/tf", TFMessage(transforms=[TransformStamped(
                    header=header(stamp, "odom"), child_frame_id="base_link",
                    transform=transform(r))]), stamp)
            else:
                put("/est/pose_cov", PoseCovStamped(header=header(stamp, "world"),
                                                    pose=PoseCov(pose=pose(r), covariance=cov)),
                    stamp)
                put("/est/odom", Odometry(header=header(stamp, "odom"), child_frame_id="base",
                                          pose=PoseCov(pose=pose(r), covariance=cov),
                                          twist=zero_twist), stamp)

    ros1 = get_typestore(Stores.ROS1_NOETIC)
    ros1.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms",
                                     "tf2_msgs/msg/TFMessage"))
    for name, compression in [("ros1.bag", None), ("ros1_lz4.bag", Writer1.CompressionFormat.LZ4),
                              ("ros1_bz2.bag", Writer1.CompressionFormat.BZ2)]:
        w = Writer1(os.path.join(OUT, name))
        if compression is not None:
            w.set_compression(compression)
        # Small chunks, so that a bag has several.
        w.chunk_threshold = 64 * 1024
        with w:
            write(w, ros1, True)
    ros2 = get_typestore(Stores.LATEST)
    for name, plugin in [("ros2_sqlite", StoragePlugin.SQLITE3), ("ros2_mcap", StoragePlugin.MCAP)]:
        with Writer2(os.path.join(OUT, name), version=9, storage_plugin=plugin) as w:
            write(w, ros2, False)
    check_posekit_bags()
    for root, _, files in sorted(os.walk(OUT)):
        for f in sorted(files):
            p = os.path.join(root, f)
            print(f"{os.path.relpath(p, HERE)}: {os.path.getsize(p)} bytes")


def check_posekit_bags():
    from rosbags.rosbag1 import Reader as Reader1
    from rosbags.rosbag2 import Reader as Reader2
    root = os.path.normpath(os.path.join(HERE, "..", "..", "..", ".."))
    built = [p for p in (os.path.join(root, "target", k, "posekit") for k in ("release", "debug"))
             if os.path.exists(p)]
    exe = max(built, key=os.path.getmtime) if built else None
    if exe is None:
        print("no posekit binary built: posekit's bags not checked with rosbags")
        return
    want = read_tum(os.path.join(OUT, "gt.tum"))
    with tempfile.TemporaryDirectory() as tmp:
        for out, extra, reader, store, ros1 in [
            ("p.bag", [], Reader1, get_typestore(Stores.ROS1_NOETIC), True),
            ("p_sqlite", [], Reader2, get_typestore(Stores.LATEST), False),
            ("p_mcap", ["--bag-storage", "mcap"], Reader2, get_typestore(Stores.LATEST), False),
        ]:
            path = os.path.join(tmp, out)
            subprocess.run([exe, "convert", os.path.join(OUT, "gt.tum"), "--from", "tum",
                            "--to", "bag", "-o", path + ":/gt", *extra], check=True)
            rows = []
            with reader(path) as r:
                conns = [c for c in r.connections if c.topic == "/gt"]
                for c, _, raw in r.messages(connections=conns):
                    m = (store.deserialize_ros1 if ros1 else store.deserialize_cdr)(raw, c.msgtype)
                    p, s = m.pose, m.header.stamp
                    rows.append([s.sec + s.nanosec * 1e-9, p.position.x, p.position.y,
                                 p.position.z, p.orientation.x, p.orientation.y,
                                 p.orientation.z, p.orientation.w])
            if not np.array_equal(np.array(rows), want):
                raise SystemExit(f"rosbags reads posekit's {out} differently from gt.tum")
            print(f"rosbags reads posekit's {out}: {len(rows)} poses, exactly gt.tum")


if __name__ == "__main__":
    main()
