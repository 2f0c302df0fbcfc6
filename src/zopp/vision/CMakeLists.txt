# zopp::vision: the 2D stage's algorithms (paper 3.1.1): the oracle backend that emulates a
# SAM-Track run from ground-truth masks, and the pure parts of the torch backend (letterbox,
# detection selection, the mask tracker, mask rendering, prompt synonyms). Pure: core (+ TBB)
# only, no I/O and no libtorch (the models are reached through zopp::nn by the pipeline stage).
zopp_add_library(vision
  SOURCES oracle.cpp oracle_profiles.cpp oracle_track.cpp oracle_render.cpp oracle_table.cpp
          letterbox.cpp letterbox_avx2.cpp detections.cpp mask_tracker.cpp mask_render.cpp
          prompt_synonyms.cpp
  DEPS zopp::core TBB::tbb)
