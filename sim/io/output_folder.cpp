#include "sim/io/output_folder.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"

namespace uavsec {
namespace fs = std::filesystem;
namespace {

struct Manifest {
  bool present{false};
  std::string command;
  std::vector<std::string> files;
};

Manifest ReadManifest(const fs::path& dir) {
  Manifest m;
  std::ifstream in(dir / OutputFolder::kManifest);
  if (!in) return m;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("command") || !j["command"].is_string() || !j.contains("files") ||
      !j["files"].is_array()) {
    throw InputError((dir / OutputFolder::kManifest).string() +
                     ": damaged (not a uavsec output manifest); remove it, or use another folder");
  }
  m.present = true;
  m.command = j["command"].get<std::string>();
  for (const auto& f : j["files"]) {
    if (!f.is_string()) continue;
    const fs::path p(f.get<std::string>());
    // Only plain relative paths inside the folder: a manifest is no way to
    // remove files elsewhere.
    const fs::path norm = p.lexically_normal();
    if (norm.empty() || norm.is_absolute() || *norm.begin() == "..") continue;
    m.files.push_back(norm.generic_string());
  }
  return m;
}

void WriteManifest(const fs::path& dir, const std::string& command, const std::vector<std::string>& files) {
  const nlohmann::json j = {{"command", command}, {"files", files}};
  WriteFileAtomically((dir / OutputFolder::kManifest).string(), j.dump(2) + "\n");
}

}  // namespace

OutputFolder::Snapshot OutputFolder::Files(const std::string& dir) {
  Snapshot out;
  std::error_code ec;
  const fs::path d(dir);
  for (auto it = fs::recursive_directory_iterator(d, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file() || it->path().filename() == kManifest) continue;
    struct stat st {};
    if (::stat(it->path().c_str(), &st) != 0) continue;
    out[it->path().lexically_relative(d).generic_string()] =
        Stamp{static_cast<std::uint64_t>(st.st_ino), static_cast<std::int64_t>(st.st_size),
              static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
  }
  return out;
}

OutputFolder OutputFolder::Claim(const std::string& command, const std::string& dir, bool force) {
  const fs::path d(dir);
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec)) {
    throw InputError(command + ": cannot use '" + dir + "' as the output folder: it is a file");
  }
  Manifest m;
  if (fs::is_directory(d, ec)) {
    m = ReadManifest(d);
    bool empty = true;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      if (e.path().filename() != kManifest) empty = false;
    }
    const bool ours = m.present && m.command == command;
    if (!empty && !ours && !force) {
      throw InputError(command + ": --out " + dir + " is not empty and " +
                       (m.present ? "holds the output of uavsec " + m.command
                                  : std::string("is not an earlier output of uavsec ") + command) +
                       "; choose another folder, or add --force to write into it (the files of an earlier uavsec "
                       "run there are then replaced; other files are kept)");
    }
  }
  fs::create_directories(d, ec);
  if (ec || !fs::is_directory(d)) {
    throw InputError(command + ": cannot use '" + dir + "' as the output folder" +
                     (ec ? ": " + ec.message() : ": it is not a folder"));
  }
  // Written now (which also proves the folder writable): an interrupted run
  // leaves a folder that the next run of this command takes, and that run
  // still knows the earlier files.
  WriteManifest(d, command, m.files);
  return OutputFolder(command, dir, m.files, Files(dir));
}

void OutputFolder::Finish() const {
  const fs::path d(dir_);
  std::error_code ec;
  std::vector<std::string> mine;  // sorted: the snapshot is a map
  for (const auto& [path, stamp] : Files(dir_)) {
    const auto before = at_claim_.find(path);
    if (before == at_claim_.end() || before->second != stamp) mine.push_back(path);
  }
  const std::set<std::string> keep(mine.begin(), mine.end());
  std::set<fs::path> parents;
  for (const std::string& f : previous_) {
    if (keep.count(f)) continue;
    fs::remove(d / f, ec);
    for (fs::path p = fs::path(f).parent_path(); !p.empty(); p = p.parent_path()) parents.insert(p);
  }
  // Deepest first: a folder emptied by the removals goes too.
  for (auto it = parents.rbegin(); it != parents.rend(); ++it) {
    if (fs::is_directory(d / *it, ec) && fs::is_empty(d / *it, ec)) fs::remove(d / *it, ec);
  }
  WriteManifest(d, command_, mine);
}

}  // namespace uavsec
