#!/usr/bin/python3
"""Where each kitchen frame ends against its geometric optimum (bench/register_bench's kept run).

Reads the folder `TEXGRID_REGISTER_KEEP=DIR register_bench small` left (texgrid's preprocessed
clouds, Open3D's job and both tools' poses) and prints, per 7-Scenes frame and start, the
distances (cm, camera centre in the published frame, as test::pose_error) of texgrid's and
Open3D's end poses to the published pose, to each tool's end from the published poses themselves
(its own optimum: did it stop short from the moved start?), and to the frame's leave-one-out
optimum (the frame aligned by Open3D's point-to-plane ICP, coarse to fine, levels and
correspondence distances of the bench, to the other frames at their published poses, from its
published pose). Usage: register_bench_optimum.py DIR [job-prefix, default 7scenes]
"""
import json
import sys

import os

import numpy as np
import open3d as o3d

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from open3d_icp import prepare  # noqa: E402  the bench's own per-level preparation

reg = o3d.pipelines.registration


def dist_cm(A, B):
    D = np.linalg.inv(A) @ B
    return 100.0 * np.linalg.norm(D[:3, 3])


def leave_one_out(prepared, published, levels, factor):
    """Each frame aligned to all the others at their published poses, from its published pose."""
    out = []
    for k in range(len(prepared)):
        T = published[k]
        for level, voxel in enumerate(levels):
            target = o3d.geometry.PointCloud()
            for j in range(len(prepared)):
                if j != k:
                    target += o3d.geometry.PointCloud(prepared[j][level]).transform(published[j])
            T = reg.registration_icp(prepared[k][level], target, factor * voxel, T,
                                     reg.TransformationEstimationPointToPlane(),
                                     reg.ICPConvergenceCriteria(max_iteration=100, relative_fitness=1e-9,
                                                                relative_rmse=1e-9)).transformation
        out.append(T)
    return out


def main():
    folder = sys.argv[1]
    prefix = sys.argv[2] if len(sys.argv) > 2 else "7scenes"
    spec = json.load(open(folder + "/job.json"))
    poses = json.load(open(folder + "/poses.json"))
    jobs = {j["name"]: j for j in spec["jobs"] if j["name"].startswith(prefix)}
    published_name = next(n for n in jobs if n.endswith("_published"))
    job = jobs[published_name]
    levels = job["levels"]
    clouds = [o3d.io.read_point_cloud(folder + "/" + s["file"].split("/")[-1]) for s in job["scans"]]
    prepared = [prepare(c, levels) for c in clouds]
    published = [np.array(m) for m in poses[published_name]["reference"]]
    optimum = leave_one_out(prepared, published, levels, spec["factor"])
    ids = poses[published_name]["ids"]
    own = {tool: [np.array(m) for m in poses[published_name][tool]] for tool in ("texgrid", "open3d")}
    print("cm; pub = published pose, opt = leave-one-out optimum, own = the tool's end from the published poses")
    print(f"{'job':<20} {'frame':<13} {'pub-opt':>7} | {'tg-pub':>6} {'o3d-pub':>7} | {'tg-opt':>6} {'o3d-opt':>7} |"
          f" {'tg-own':>6} {'o3d-own':>7} | {'tgown-pub':>9} {'o3down-pub':>10}")
    for name in sorted(jobs, key=lambda n: (not n.endswith("_published"), n)):
        tg = [np.array(m) for m in poses[name]["texgrid"]]
        o3 = [np.array(m) for m in poses[name]["open3d"]]
        for k in range(1, len(ids)):
            P, O = published[k], optimum[k]
            row = [dist_cm(P, O), dist_cm(P, tg[k]), dist_cm(P, o3[k]), dist_cm(O, tg[k]), dist_cm(O, o3[k]),
                   dist_cm(own["texgrid"][k], tg[k]), dist_cm(own["open3d"][k], o3[k]),
                   dist_cm(P, own["texgrid"][k]), dist_cm(P, own["open3d"][k])]
            flag = " farther" if row[1] > row[2] else ""
            print(f"{name:<20} {ids[k]:<13} {row[0]:7.2f} | {row[1]:6.2f} {row[2]:7.2f} | {row[3]:6.2f} {row[4]:7.2f} |"
                  f" {row[5]:6.2f} {row[6]:7.2f} | {row[7]:9.2f} {row[8]:10.2f}{flag}")


if __name__ == "__main__":
    main()
