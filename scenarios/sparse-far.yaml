# `sparse-far`: small and distant objects. A wide avenue, few things, kept at least 30 m from
# the ego (distance_scale 2.5), so most of them have few LiDAR points (Waymo L2) and cover a
# few pixels. Laid over default.yaml.
name: sparse-far
street:
  lanes_per_direction: 3
  sidewalk_width_m: 5.0
  building_setback_max_m: 12.0
  cross_street_spacing_m: 160.0
ego:
  speed_mps: 10.0
population:
  view_ahead_m: 110.0
  parked_vehicles: 3.0
  moving_vehicles: 4.0
  pedestrians: 6.0
  crossing_fraction: 0.1
  cyclists: 2.0
  motorcyclists: 1.0
  parked_bicycles: 1.0
  trees: 5.0
  bushes: 3.0
  poles: 4.0
  signs: 4.0
  cones: 6.0
  distance_scale: 2.5
