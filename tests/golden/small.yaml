# A small drive for the byte-identity test (tests/golden/demo_small.sha256): fewer LiDAR rays and
# camera pixels than the default, so that it runs in seconds, but the default occupancy grid
# (0.4 m voxels), so that every occupancy step runs as in the demo. Laid over the defaults.
name: small
frames: 6
lidar: {beams: 32, azimuth_steps: 900}
cameras: {width_px: 384, height_px: 256}
