#!/usr/bin/env python3
# Usage: scripts/noisy_labels.py SEQUENCE RUN: writes RUN/points/ from SEQUENCE/gt/points with
# label noise (docs/boxes.md, "Noisy input"); single-LiDAR sequences (lidar_TOP.bin) only.
# Noisy labels from the ground truth: per frame, 5% of instance points dropped (instance 0),
# 5% relabelled to another instance of the frame, and outliers: background points within 3 m of
# an instance's centroid given its id (5% of its count), plus 0.5% as many random far points.
import array, random, sys, os, math, collections
seq, out = sys.argv[1], sys.argv[2]
random.seed(7)
os.makedirs(out + '/points', exist_ok=True)
n_frames = len(os.listdir(seq + '/gt/points'))
for f in range(n_frames):
    lab = array.array('I'); lab.frombytes(open(seq + '/gt/points/%06d.bin' % f, 'rb').read())
    xyz = array.array('f'); xyz.frombytes(open(seq + '/frames/%06d/lidar_TOP.bin' % f, 'rb').read())
    n = len(lab) // 2
    inst = [lab[2*i+1] for i in range(n)]
    ids = sorted(set(i for i in inst if i))
    members = collections.defaultdict(list)
    for i, v in enumerate(inst):
        if v: members[v].append(i)
    cent = {k: (sum(xyz[4*i] for i in v)/len(v), sum(xyz[4*i+1] for i in v)/len(v)) for k, v in members.items()}
    new = inst[:]
    for i, v in enumerate(inst):
        if not v: continue
        r = random.random()
        if r < 0.05: new[i] = 0
        elif r < 0.10 and len(ids) > 1: new[i] = random.choice([k for k in ids if k != v])
    background = [i for i in range(n) if inst[i] == 0 and xyz[4*i+2] > 0.2]
    for k, v in members.items():
        cx, cy = cent[k]
        near = [i for i in random.sample(background, min(len(background), 4000)) if math.hypot(xyz[4*i]-cx, xyz[4*i+1]-cy) < 3.0]
        for i in near[:max(1, len(v)//20)]: new[i] = k
        for i in random.sample(background, max(0, len(v)//200)): new[i] = k
    for i in range(n):
        lab[2*i+1] = new[i]
    open(out + '/points/%06d.bin' % f, 'wb').write(lab.tobytes())
print('frames', n_frames)
