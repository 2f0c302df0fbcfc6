# zopp::synth: the procedural driving world with complete ground truth. Pure: no file I/O (the
# pipeline's synth_writer writes the sequence folder). Eigen through zopp::core, TBB for loops.
zopp_add_library(synth
  SOURCES scenario.cpp primitive.cpp bvh.cpp street.cpp trajectory.cpp
          object_parts.cpp objects_vehicles.cpp objects_people.cpp objects_street.cpp
          footprint.cpp generator.cpp generator_static.cpp generator_agents.cpp world.cpp
          scene.cpp lidar.cpp camera_render.cpp occupancy_truth.cpp frame.cpp
  DEPS zopp::core zopp::parallel)
