#!/usr/bin/python3
"""Open3D point-to-plane ICP, the peer of `texgrid register` in bench/register_bench.

Reads a JSON spec {factor: k, jobs: [{name, levels: [m...], map_voxel: m, scans: [{file, init: 4x4 rows}]}]};
the first scan of a job is the anchor. Every other scan is aligned, coarse to fine, to the merged
cloud of the scans aligned before it, starting from its initial pose corrected by the previous
scan's correction. Writes {name: {poses: [4x4...], seconds: s}} (ICP time only, files read before).
"""
import json
import sys
import time

import numpy as np
import open3d as o3d

reg = o3d.pipelines.registration


def align(target, source, init, levels, factor):
    T = init
    for voxel in levels:
        t = target.voxel_down_sample(voxel)
        s = source.voxel_down_sample(voxel)
        t.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2.5 * voxel, max_nn=16))
        result = reg.registration_icp(s, t, factor * voxel, T, reg.TransformationEstimationPointToPlane(),
                                      reg.ICPConvergenceCriteria(max_iteration=40))
        T = result.transformation
    return T


def run_job(job, levels, factor, map_voxel):
    clouds = [o3d.io.read_point_cloud(s["file"]) for s in job["scans"]]
    inits = [np.array(s["init"], dtype=float) for s in job["scans"]]
    start = time.perf_counter()
    poses = [inits[0]]
    merged = o3d.geometry.PointCloud(clouds[0]).transform(inits[0])
    for k in range(1, len(clouds)):
        correction = poses[k - 1] @ np.linalg.inv(inits[k - 1])
        T = align(merged, clouds[k], correction @ inits[k], levels, factor)
        poses.append(T)
        merged += o3d.geometry.PointCloud(clouds[k]).transform(T)
        merged = merged.voxel_down_sample(map_voxel)
    seconds = time.perf_counter() - start
    return {"poses": [p.tolist() for p in poses], "seconds": seconds}


def main():
    spec = json.load(open(sys.argv[1]))
    out = {job["name"]: run_job(job, job["levels"], spec["factor"], job["map_voxel"]) for job in spec["jobs"]}
    json.dump(out, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
