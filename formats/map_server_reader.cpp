#include "formats/map_server_reader.hpp"

#include "formats/image_file.hpp"
#include "formats/map_server_decode.hpp"

namespace texgrid::formats {

Result<Grid2D> read_map_server(const std::filesystem::path& yaml_path) {
  return read_map_server_with(yaml_path, read_gray_image);
}

}  // namespace texgrid::formats
