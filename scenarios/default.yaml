# The `default` synthetic scenario: a city street with a few dozen objects of every class.
# This file restates the built-in defaults (src/zopp/synth/scenario.hpp) with their meaning; a
# test checks that the two agree. Other scenarios, built-in or yours, are laid over these
# defaults, so they list only what they change. Unknown keys are errors. See docs/synth.md.
name: default
frames: 50               # frames when --frames is not given
frame_rate_hz: 10.0

street:
  lanes_per_direction: 2
  lane_width_m: 3.5
  parking_lane_width_m: 2.5      # per side, part of the road; parked vehicles stand here
  curb_height_m: 0.15            # the step between road and sidewalk
  curb_width_m: 0.3              # the curb's top strip (class curb)
  sidewalk_width_m: 4.0
  walkable_width_m: 3.0          # walkable ground between sidewalk and buildings
  cross_street_spacing_m: 120.0
  cross_street_width_m: 12.0
  first_cross_street_m: 30.0     # world x of the first cross street; the ego starts at x = 0
  building_setback_max_m: 6.0
  building_height_min_m: 6.0
  building_height_max_m: 24.0
  building_length_min_m: 8.0
  building_length_max_m: 30.0
  building_gap_max_m: 6.0
  tree_pit_size_m: 1.2           # other_ground square around each street tree
  lane_marker_width_m: 0.15

ego:
  speed_mps: 8.0
  lane: 0                        # 0 = next to the centre line
  lateral_wobble_m: 0.15
  wobble_period_s: 7.0

# Counts are per 100 m of street over the stretch the ego sees: from view_behind_m behind its
# start to view_ahead_m ahead of where it ends. Fractions split a kind into behaviours.
population:
  view_behind_m: 60.0
  view_ahead_m: 90.0
  parked_vehicles: 9.0
  moving_vehicles: 6.0
  oncoming_fraction: 0.5
  turning_fraction: 0.3          # turn right into a cross street
  stopping_fraction: 0.35        # brake to a standstill, wait, start again
  lane_change_fraction: 0.2
  pedestrians: 9.0
  crossing_fraction: 0.3
  standing_fraction: 0.25
  cyclists: 2.0
  motorcyclists: 1.5
  parked_bicycles: 1.5
  trees: 8.0
  bushes: 6.0
  poles: 6.0
  signs: 4.0
  cones: 4.0
  truck_fraction: 0.12           # vehicle shapes; the rest are cars
  bus_fraction: 0.06
  other_vehicle_fraction: 0.06
  vehicle_speed_min_mps: 5.0
  vehicle_speed_max_mps: 12.0
  distance_scale: 1.0            # > 1 keeps things (distance_scale - 1) * 20 m from the ego

lidar:
  name: TOP
  x_m: 1.5
  height_m: 2.1                  # higher than the cameras: parallax occlusion is real
  beams: 64
  min_elevation_deg: -17.6
  max_elevation_deg: 2.4
  azimuth_steps: 2650            # rays per beam per revolution
  max_range_m: 75.0
  min_range_m: 1.0
  range_noise_m: 0.02            # standard deviation, truncated at 3 sigma
  dropout: 0.03                  # base probability of a lost return
  intensity_noise: 0.03

cameras:                         # FRONT, FRONT_LEFT, FRONT_RIGHT, SIDE_LEFT, SIDE_RIGHT
  width_px: 320
  height_px: 200
  x_m: 1.6
  height_m: 1.6
  front_hfov_deg: 50.0
  side_hfov_deg: 60.0
  front_side_yaw_deg: 45.0
  side_yaw_deg: 90.0
  k1: -0.05                      # radial-tangential distortion; all 0 = ideal pinhole
  k2: 0.01
  p1: 0.0
  p2: 0.0
  k3: 0.0
  texture_noise: 0.06
  pixel_noise: 2.0               # grey levels
  sun_elevation_deg: 50.0
  sun_azimuth_deg: 30.0

occupancy:                       # Occ3D grid in each frame's vehicle frame
  voxel_m: 0.4
  min_x_m: -40.0
  min_y_m: -40.0
  min_z_m: -1.0
  max_x_m: 40.0
  max_y_m: 40.0
  max_z_m: 5.4
  camera_ray_stride_px: 2        # camera visibility traced through every 2nd pixel

truth:
  box_range_m: 75.0              # things farther from the LiDAR get no box
  parallax_margin_m: 0.5         # depth gap that makes a LiDAR point hidden from a camera
