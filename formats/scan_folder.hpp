#pragma once
// A folder of point-cloud files as a scan set (`texgrid ingest scans DIR`): one scan per file, one
// per /data3D scan of an .e57 file; ids from the file names; a pose only where the file carries
// one (E57 scan poses), so that `register` finds the rest.
#include <filesystem>

#include "formats/cloud_io.hpp"
#include "formats/scan_set.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

/// Whether read_cloud reads `path` (by extension, case-insensitive; .laz is not read).
bool is_cloud_file(const std::filesystem::path& path);

struct ScanFolderFile {
  std::filesystem::path path;
  std::size_t points = 0;  ///< read (E57: declared, every scan)
};

struct ScanFolder {
  ScanSet set;  ///< scan files relative to the given base folder
  std::vector<ScanFolderFile> files;  ///< the files taken, in name order
  /// Files that are not point clouds: other extensions, and .txt / .csv files that do not read as
  /// points (a LICENSE.txt beside the scans), each with why.
  std::vector<std::pair<std::filesystem::path, std::string>> skipped;
};

/// The point-cloud files directly in `dir` (not its subfolders), sorted by name, as a scan set
/// whose files are written relative to `base_dir` (the folder the scans.yaml goes to). Every file
/// is read (E57: its header and XML) so that a broken one fails here, naming it (kBadInput); only
/// a .txt or .csv file that does not read as points is skipped instead (text files of every kind).
/// Ids: the file's stem (characters outside [A-Za-z0-9_-] become '_'), made unique with a suffix;
/// an .e57 file with several scans gives <stem>_<scan name or NN>. Georeferenced E57 poses are
/// moved next to the world origin by the set's `origin` (as `ingest e57`).
Result<ScanFolder> list_scan_folder(const std::filesystem::path& dir, const std::filesystem::path& base_dir,
                                    const ProgressFn& progress = {});

}  // namespace texgrid::formats
