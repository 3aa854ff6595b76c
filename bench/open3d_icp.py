#!/usr/bin/python3
"""Open3D point-to-plane ICP, the peer of `texgrid register` in bench/register_bench.

Reads a JSON spec {factor: k, jobs: [{name, levels: [m...], scans: [{file, init: 4x4 rows}]}]};
the files are texgrid's preprocessed clouds (its voxels and outlier removal), the same ones
texgrid's alignment starts from. The first scan of a job is the anchor. Preparation, once per scan
and level: voxel_down_sample and estimate_normals. Alignment: every other scan, coarse to fine, to
the prepared clouds of the scans aligned before it (concatenated, moved by their poses: no
re-downsampling, no normals re-estimated), starting from its initial pose corrected by the previous
scan's correction. Writes {name: {poses: [4x4...], prepare_seconds, icp_seconds, prepare_cpu, icp_cpu}} (wall and
process CPU seconds, all threads); files
are read before the clock starts. Open3D's thread count: its OpenMP default (all cores); its wait
policy the caller's OMP_WAIT_POLICY (register_bench sets PASSIVE: spinning waits count as CPU).
"""
import json
import sys
import time

import numpy as np
import open3d as o3d

reg = o3d.pipelines.registration


def prepare(cloud, levels):
    out = []
    for voxel in levels:
        c = cloud.voxel_down_sample(voxel)
        c.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2.5 * voxel, max_nn=16))
        out.append(c)
    return out


def run_job(job, factor):
    levels = job["levels"]
    clouds = [o3d.io.read_point_cloud(s["file"]) for s in job["scans"]]
    inits = [np.array(s["init"], dtype=float) for s in job["scans"]]
    start, cpu_start = time.perf_counter(), time.process_time()
    prepared = [prepare(c, levels) for c in clouds]
    prepare_seconds, prepare_cpu = time.perf_counter() - start, time.process_time() - cpu_start
    start, cpu_start = time.perf_counter(), time.process_time()
    poses = [inits[0]]
    targets = [o3d.geometry.PointCloud(p).transform(inits[0]) for p in prepared[0]]
    for k in range(1, len(clouds)):
        correction = poses[k - 1] @ np.linalg.inv(inits[k - 1])
        T = correction @ inits[k]
        for level, voxel in enumerate(levels):
            result = reg.registration_icp(prepared[k][level], targets[level], factor * voxel, T,
                                          reg.TransformationEstimationPointToPlane(),
                                          reg.ICPConvergenceCriteria(max_iteration=40))
            T = result.transformation
        poses.append(T)
        for level in range(len(levels)):
            targets[level] += o3d.geometry.PointCloud(prepared[k][level]).transform(T)
    icp_seconds, icp_cpu = time.perf_counter() - start, time.process_time() - cpu_start
    return {"poses": [p.tolist() for p in poses], "prepare_seconds": prepare_seconds, "icp_seconds": icp_seconds,
            "prepare_cpu": prepare_cpu, "icp_cpu": icp_cpu}


def main():
    spec = json.load(open(sys.argv[1]))
    out = {job["name"]: run_job(job, spec["factor"]) for job in spec["jobs"]}
    json.dump(out, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
