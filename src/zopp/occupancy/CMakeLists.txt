# zopp::occupancy: 4D occupancy and flow from the fused scene (paper section 3.4). Pure: core
# types in, core types out, no file I/O (the pipeline's occupancy stage reads and writes).
# One concept a file: the cell table and shards, surfel fusion, moving objects and their flow,
# ray casting and visibility, and the grid decode in named steps (decode.hpp lists them).
zopp_add_library(occupancy
  SOURCES config.cpp cell_table.cpp fusion.cpp flow.cpp rays.cpp
          candidates.cpp decide.cpp fill.cpp decode.cpp scene.cpp
          tiles.cpp world_stream.cpp stream.cpp
  DEPS zopp::core zopp::parallel)
