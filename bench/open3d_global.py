#!/usr/bin/python3
"""Open3D's global registration pipeline, the peer of texgrid's registration without a guess in
bench/register_global_bench (Open3D's tutorial: FPFH + RANSAC with correspondence checkers, then
point-to-plane ICP).

Reads a JSON spec {seed: n, pairs: [{name, target, source, voxel}]} (PLY files of texgrid's
preprocessed clouds); writes {name: {pose: 4x4 T_target_source, seconds: s}}. Timed per pair: the
thinning, normals and FPFH of both clouds, RANSAC and ICP (files read before).
"""
import json
import sys
import time

import numpy as np
import open3d as o3d

reg = o3d.pipelines.registration


def features(cloud, voxel):
    down = cloud.voxel_down_sample(voxel)
    down.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
    fpfh = reg.compute_fpfh_feature(down, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * voxel, max_nn=100))
    return down, fpfh


def register(target, source, voxel):
    t, ft = features(target, voxel)
    s, fs = features(source, voxel)
    distance = 1.5 * voxel
    coarse = reg.registration_ransac_based_on_feature_matching(
        s, t, fs, ft, True, distance, reg.TransformationEstimationPointToPoint(False), 3,
        [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9), reg.CorrespondenceCheckerBasedOnDistance(distance)],
        reg.RANSACConvergenceCriteria(100000, 0.999))
    # The tutorial refines on the full clouds within 0.4 x voxel.
    target.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
    fine = reg.registration_icp(source, target, 0.4 * voxel, coarse.transformation,
                                reg.TransformationEstimationPointToPlane())
    return fine.transformation


def main():
    spec = json.load(open(sys.argv[1]))
    o3d.utility.random.seed(spec.get("seed", 0))
    out = {}
    for pair in spec["pairs"]:
        target = o3d.io.read_point_cloud(pair["target"])
        source = o3d.io.read_point_cloud(pair["source"])
        start, cpu = time.perf_counter(), time.process_time()
        T = register(target, source, pair["voxel"])
        out[pair["name"]] = {"pose": np.asarray(T).tolist(), "seconds": time.perf_counter() - start,
                             "cpu_seconds": time.process_time() - cpu}
    json.dump(out, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
