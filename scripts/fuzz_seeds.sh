#!/usr/bin/env bash
# Real seeds for the fuzz harnesses (scripts/fuzz.sh calls it; it can also run alone):
#   bash scripts/fuzz_seeds.sh SEEDS [ZOPP]
# adds to SEEDS/<harness>/ what zopp itself writes through its CLI (a tiny synthetic drive run
# end to end, exported as KITTI; the real samples converted into sequence folders) and files of
# the other tools' formats made from the real samples of ../shared/data (PCD and PLY of a real
# nuScenes sweep, KITTI .bin records of real points). Everything stays under SEEDS, in the build
# folder: the samples' licences forbid committing them or anything made from them.
# Each step is skipped, with a note, when its input or the zopp binary is absent.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
SEEDS="$1"
ZOPP="${2:-build/bin/zopp}"
SHARED="$(cd .. && pwd)/shared/data"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/zopp-fuzz-seeds.XXXXXX")"
trap 'rm -rf "${WORK}"' EXIT
mkdir -p "${SEEDS}"

note() { echo "fuzz_seeds: $*" >&2; }

if [[ -x "${ZOPP}" ]]; then
  # A tiny drive (few rays and pixels: seconds to run), its run and its KITTI exports.
  printf 'name: tiny\nlidar: {beams: 16, azimuth_steps: 600}\ncameras: {width_px: 96, height_px: 60}\noccupancy: {voxel_m: 1.6}\n' \
    >"${WORK}/tiny.yaml"
  if "${ZOPP}" synth --out "${WORK}/seq" --frames 3 --seed 1 --scenario "${WORK}/tiny.yaml" \
       >/dev/null 2>"${WORK}/synth.err" &&
     "${ZOPP}" run "${WORK}/seq" --out "${WORK}/run" --set occupancy.voxel_m=1.6 --threads 1 \
       >/dev/null 2>"${WORK}/run.err" &&
     "${ZOPP}" export "${WORK}/run" --to kitti,kitti-tracking --out "${WORK}/exp" \
       >/dev/null 2>"${WORK}/export.err"; then
    :
  else
    note "the synthetic run or export failed: $(cat "${WORK}"/*.err | head -1)"
  fi
  # The real samples, converted as a user would (zopp convert), for the sequence-file harnesses.
  for sample in nuscenes:nuscenes/seq11_lidarseg_boxes_surroundocc \
                nuscenes:nuscenes/scene-0061_keyframe_mmdet3d_demo \
                av2:argoverse2/sensor_val_7fab2350 \
                waymo:waymo/pvps_one_frame/pvps_data_one_frame.tfrecord; do
    from="${sample%%:*}"
    path="${SHARED}/${sample#*:}"
    [[ -e "${path}" ]] || { note "${path} is absent"; continue; }
    "${ZOPP}" convert --from "${from}" "${path}" --out "${WORK}/real/$(basename "${path}")" \
      >/dev/null 2>"${WORK}/convert.err" || note "convert ${path}: $(head -1 "${WORK}/convert.err")"
  done
else
  note "${ZOPP} is absent: no seeds from zopp's CLI (build it first)"
fi

/usr/bin/python3 - "${WORK}" "${SEEDS}" "${SHARED}" <<'PY'
import glob, json, os, struct, sys

work, seeds, shared = sys.argv[1:4]

def put(harness, name, data):
    os.makedirs(os.path.join(seeds, harness), exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(seeds, harness, name), "wb") as f:
        f.write(data)

def put_file(harness, name, path, limit=65536):
    if os.path.isfile(path):
        put(harness, name, open(path, "rb").read()[:limit])

# KITTI: the exporter's calibration, label and Velodyne files of the synthetic run.
exp = os.path.join(work, "exp")
for i, path in enumerate(sorted(glob.glob(exp + "/**/calib/**/*.txt", recursive=True))[:4]):
    put_file("fuzz_kitti_calib", "export_%d.txt" % i, path)
for i, path in enumerate(sorted(glob.glob(exp + "/**/label_2/*.txt", recursive=True))[:4]):
    put_file("fuzz_kitti_label", "export_%d.txt" % i, path)
for i, path in enumerate(sorted(glob.glob(exp + "/**/velodyne/**/*.bin", recursive=True))[:2]):
    data = open(path, "rb").read()
    put("fuzz_kitti_bin", "export_%d.bin" % i, data[: 16 * 2048])

# The sequence files: the synthetic drive's and the converted real samples'. The harnesses
# replace one file of a 3-frame test sequence (cameras FRONT, FRONT_LEFT; LiDAR TOP), so poses
# and boxes are cut to 3 frames (else the first check ends every input), and tracks to 2 cameras.
folders = [os.path.join(work, "seq")] + sorted(glob.glob(os.path.join(work, "real", "*")))
folders += sorted(glob.glob(os.path.join(work, "real", "*", "*")))
for folder in folders:
    tag = os.path.basename(folder).replace(".", "_")
    if os.path.isfile(os.path.join(folder, "sequence.json")):
        put_file("fuzz_sequence_json", tag + ".json", os.path.join(folder, "sequence.json"))
    poses = os.path.join(folder, "poses.json")
    if os.path.isfile(poses):
        doc = json.load(open(poses))
        doc["frames"] = doc.get("frames", [])[:3]
        put("fuzz_poses_json", tag + ".json", json.dumps(doc, indent=1))
    boxes = os.path.join(folder, "gt", "boxes.json")
    if os.path.isfile(boxes):
        doc = json.load(open(boxes))
        for track in doc.get("tracks", []):
            track["boxes"] = [b for b in track.get("boxes", []) if b.get("frame", 0) < 3]
        doc["tracks"] = [t for t in doc.get("tracks", []) if t["boxes"]][:40]
        put("fuzz_boxes_json", tag + ".json", json.dumps(doc, indent=1))
run = os.path.join(work, "run")
for name in ("tracks.json", "vision_tracks.json"):
    path = os.path.join(run, "masks", name)
    if os.path.isfile(path):
        doc = json.load(open(path))
        cameras = doc.get("cameras", {})
        doc["cameras"] = {c: cameras[c][:10] for c in ("FRONT", "FRONT_LEFT") if c in cameras}
        put("fuzz_tracks_json", "run_" + name, json.dumps(doc, indent=1))
if os.path.isfile(os.path.join(run, "boxes.json")):
    put_file("fuzz_boxes_json", "run_boxes.json", os.path.join(run, "boxes.json"))

# PCD and PLY of a real nuScenes sweep (x, y, z, intensity of its first 1024 points), and the
# same points as KITTI .bin records.
sweeps = sorted(glob.glob(os.path.join(shared, "nuscenes/scene-0061_keyframe_mmdet3d_demo/*.pcd.bin")))
if sweeps:
    raw = open(sweeps[0], "rb").read()
    points = [struct.unpack_from("<5f", raw, 20 * i)[:4] for i in range(min(1024, len(raw) // 20))]
    n = len(points)
    head = ("VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
            "WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\n" % (n, n))
    put("fuzz_pcd", "nuscenes_ascii.pcd",
        head + "DATA ascii\n" + "".join("%g %g %g %g\n" % p for p in points))
    packed = b"".join(struct.pack("<4f", *p) for p in points)
    put("fuzz_pcd", "nuscenes_binary.pcd", head.encode() + b"DATA binary\n" + packed)
    by_field = b"".join(struct.pack("<%df" % n, *[p[k] for p in points]) for k in range(4))
    lzf = b"".join(bytes([len(by_field[a:a + 32]) - 1]) + by_field[a:a + 32]
                   for a in range(0, len(by_field), 32))  # literal runs only: valid LZF
    put("fuzz_pcd", "nuscenes_binary_compressed.pcd",
        head.encode() + b"DATA binary_compressed\n" + struct.pack("<II", len(lzf), len(by_field)) + lzf)
    ply = ("ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
           "property float z\nproperty float intensity\nend_header\n")
    put("fuzz_ply", "nuscenes_ascii.ply",
        ply % ("ascii", n) + "".join("%g %g %g %g\n" % p for p in points))
    put("fuzz_ply", "nuscenes_le.ply", (ply % ("binary_little_endian", n)).encode() + packed)
    put("fuzz_ply", "nuscenes_be.ply", (ply % ("binary_big_endian", n)).encode() +
        b"".join(struct.pack(">4f", *p) for p in points))
    put("fuzz_kitti_bin", "nuscenes.bin", packed)

# The real Waymo frame's calibration as a generic rig (its TOP LiDAR and FRONT camera; the
# intrinsics scaled to the rig's 8x6 test images, the camera axes turned from Waymo's x forward,
# y left, z up to zopp's x right, y down, z forward), so the rig harness starts from real numbers.
frame_json = os.path.join(shared, "waymo/pvps_one_frame/derived/frame.json")
if os.path.isfile(frame_json):
    ctx = json.load(open(frame_json)).get("context", {})
    def matrix(transform):
        t = transform["transform"]
        return [t[4 * r:4 * r + 4] for r in range(4)]
    axes = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]  # zopp camera axes in Waymo camera coordinates
    def camera_matrix(transform):
        m = matrix(transform)
        rows = [[sum(m[r][k] * axes[k][c] for k in range(3)) for c in range(3)] + [m[r][3]]
                for r in range(3)]
        return rows + [[0, 0, 0, 1]]
    lidars = [{"name": "top", "T_vehicle_lidar": matrix(l["extrinsic"])}
              for l in ctx.get("laser_calibrations", []) if l.get("name") == "TOP"]
    cams = []
    for c in [c for c in ctx.get("camera_calibrations", []) if c.get("name") == "FRONT"]:
        fu, fv, cu, cv, k1, k2, p1, p2, k3 = c["intrinsic"]
        sx, sy = 8 / c["width"], 6 / c["height"]
        cams.append({"name": "cam", "width": 8, "height": 6, "K": [fu * sx, fv * sy, cu * sx, cv * sy],
                     "distortion": {"model": "radtan", "coefficients": [k1, k2, p1, p2, k3]},
                     "T_vehicle_camera": camera_matrix(c["extrinsic"])})
    if lidars and cams:
        put("fuzz_rig_json", "waymo_rig.json",
            json.dumps({"format": "zopp-rig/1", "name": str(ctx.get("name", "waymo")),
                        "lidars": lidars, "cameras": cams}, indent=1))
PY
for harness in "${SEEDS}"/*/; do
  echo "fuzz_seeds: $(basename "${harness}"): $(find "${harness}" -type f | wc -l) seeds" >&2
done
