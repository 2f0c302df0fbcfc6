# zopp::io: every file format. Reads validate strictly and throw zopp::io::InputError with one
# line naming the file and the field; writes are atomic (temporary file + rename).
zopp_add_library(io
  SOURCES error.cpp atomic_file.cpp json_fields.cpp image_io.cpp sequence_io.cpp lidar_io.cpp
          boxes_io.cpp points_io.cpp npy.cpp npz.cpp occupancy_io.cpp
  DEPS zopp::core nlohmann_json::nlohmann_json zopp_opencv::imgcodecs zopp_opencv::imgproc
       zopp_opencv::core ZLIB::ZLIB)
