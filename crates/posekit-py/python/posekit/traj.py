"""Trajectory evaluation (the ``posekit-traj`` crate): TUM, KITTI, EuRoC, g2o and pose-table
files and ROS bags in and out; evo's APE and RPE (evo 1.38's definitions and numbers) with
its options, 4-DoF alignment, the KITTI devkit's odometry metric. See ``traj.pyi``::

    gt = posekit.traj.read("groundtruth.tum")
    est = posekit.traj.read("run.bag:/odom")            # a bag topic
    r = posekit.traj.ape(gt, est, align="se3")
    r.stats["rmse"], r.errors                           # a dict, an (n,) array
    est.stamps, est.poses                               # (n,) array, RigidTransform
"""

from posekit._posekit import traj as _traj

Trajectory = _traj.Trajectory
Evaluation = _traj.Evaluation
read = _traj.read
write = _traj.write
associate = _traj.associate
ape = _traj.ape
rpe = _traj.rpe
kitti = _traj.kitti

__all__ = ["Trajectory", "Evaluation", "read", "write", "associate", "ape", "rpe", "kitti"]
