# `dense`: heavy traffic and occlusion. A narrower street, queues of vehicles that stop and
# start, crowds on the sidewalks, many parked cars hiding pedestrians. Laid over default.yaml.
name: dense
street:
  parking_lane_width_m: 2.4
  building_gap_max_m: 2.0
ego:
  speed_mps: 5.0
population:
  parked_vehicles: 16.0
  moving_vehicles: 14.0
  stopping_fraction: 0.5
  pedestrians: 24.0
  crossing_fraction: 0.35
  cyclists: 5.0
  motorcyclists: 3.0
  parked_bicycles: 4.0
  trees: 10.0
  poles: 8.0
  signs: 6.0
  cones: 8.0
  truck_fraction: 0.15
  bus_fraction: 0.1
