#include "sim/io/output_folder.hpp"

#include <cerrno>
#include <csignal>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/output_error.hpp"

namespace uavsec {
namespace fs = std::filesystem;
namespace {

struct Manifest {
  bool present{false};
  std::string command;
  std::vector<std::string> files;
};

// A run killed between naming a finished file and renaming it over its
// target (AtomicFileWriter::Commit, a few microseconds) leaves a whole copy
// named `<file>.tmp.<pid>`. Such temporaries of a process that is gone are
// removed when the folder is claimed again: only regular files whose name
// is exactly that form, never through a symbolic link.
void RemoveStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    const std::string name = it->path().filename().string();
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at == 0 || at + 5 == name.size()) continue;
    const std::string digits = name.substr(at + 5);
    if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      continue;
    }
    const long pid = std::stol(digits);
    if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    stale.push_back(it->path());
  }
  for (const fs::path& f : stale) fs::remove(f, ec);
}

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
    const std::string message =
        command + ": cannot use '" + dir + "' as the output folder" + (ec ? ": " + ec.message() : ": it is not a folder");
    // A folder the run may not create (read-only, no permission) fails the
    // run (exit 1); a path through a file is the user's mistake (exit 2).
    if (ec && !IsPathMistake(ec.value())) throw OutputError(message);
    throw InputError(message);
  }
  RemoveStaleTemporaries(d);
  // Written now (which also proves the folder writable): an interrupted run
  // leaves a folder that the next run of this command takes, and that run
  // still knows the earlier files.
  WriteManifest(d, command, m.files);
  return OutputFolder(command, dir, m.files, FilesWrittenCount());
}

void OutputFolder::Finish(const std::vector<std::string>& also_written) const {
  std::error_code ec;
  const fs::path root = fs::canonical(dir_, ec);
  if (ec) throw InputError(command_ + ": " + dir_ + ": " + ec.message());
  // What this run wrote: its own atomic writes under the folder since the
  // claim, and what the caller names (the plotting tool's files).
  std::set<std::string> mine;
  auto add = [&](const fs::path& written) {
    std::error_code e;
    const fs::path rel = fs::weakly_canonical(written, e).lexically_relative(root);
    if (e || rel.empty() || *rel.begin() == ".." || rel == kManifest) return;
    if (fs::is_regular_file(root / rel, e)) mine.insert(rel.generic_string());
  };
  for (const std::string& f : FilesWrittenSince(written_mark_)) add(f);
  for (const std::string& f : also_written) add(fs::path(dir_) / f);
  std::set<fs::path> parents;
  for (const std::string& f : previous_) {
    if (mine.count(f)) continue;
    // Only a regular file that really lies inside the folder, reached
    // without a symbolic link: a manifest is no way to remove files elsewhere.
    const fs::path rel(f);
    bool through_link = false;
    fs::path at = root;
    for (const fs::path& part : rel) {
      at /= part;
      if (fs::is_symlink(at, ec)) through_link = true;
    }
    if (through_link || !fs::is_regular_file(fs::symlink_status(root / rel, ec))) continue;
    fs::remove(root / rel, ec);
    for (fs::path p = rel.parent_path(); !p.empty(); p = p.parent_path()) parents.insert(p);
  }
  // Deepest first: a folder emptied by the removals goes too.
  for (auto it = parents.rbegin(); it != parents.rend(); ++it) {
    const fs::path p = root / *it;
    if (fs::is_directory(fs::symlink_status(p, ec)) && fs::is_empty(p, ec)) fs::remove(p, ec);
  }
  WriteManifest(root, command_, std::vector<std::string>(mine.begin(), mine.end()));
}

}  // namespace uavsec
