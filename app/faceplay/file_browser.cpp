// file_browser.cpp — folder listing and recent files (file_browser.h).
#include "app/faceplay/file_browser.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_guard.h"

namespace fplay::app {

namespace fs = std::filesystem;

std::vector<BrowserEntry> listFolder(const std::string& folder, const std::vector<std::string>& extensions) {
  std::error_code ec;
  fs::directory_iterator it(folder.empty() ? "." : folder, fs::directory_options::skip_permission_denied, ec);
  if (ec) throw FileError(folder + ": cannot list the folder: " + ec.message());
  std::vector<BrowserEntry> folders, files;
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code ec2;
    if (e.is_directory(ec2)) {
      folders.push_back({name, true});
    } else if (extensions.empty() || std::find(extensions.begin(), extensions.end(),
                                               core::fileExtension(name)) != extensions.end()) {
      files.push_back({name, false});
    }
  }
  auto byName = [](const BrowserEntry& a, const BrowserEntry& b) { return a.name < b.name; };
  std::sort(folders.begin(), folders.end(), byName);
  std::sort(files.begin(), files.end(), byName);
  folders.insert(folders.end(), files.begin(), files.end());
  return folders;
}

const std::vector<BrowserEntry>& FolderListing::entries(const std::string& folder,
                                                         const std::vector<std::string>& extensions) {
  if (valid_ && folder == folder_ && extensions == extensions_) return entries_;
  folder_ = folder;
  extensions_ = extensions;
  valid_ = true;
  ++reads_;
  error_.clear();
  try {
    entries_ = listFolder(folder, extensions);
  } catch (const FileError& e) {
    entries_.clear();
    error_ = e.what();
  }
  return entries_;
}

RecentFiles::RecentFiles(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  if (path_.empty() || !fs::exists(path_, ec)) return;
  try {
    const nlohmann::json j = core::parseCheckedJson(core::readFileText(path_), path_, "recent-files list");
    if (!j.is_object() || !j.contains("recent") || !j["recent"].is_array()) return;
    for (const auto& f : j["recent"])
      if (f.is_string() && files_.size() < kMaxRecent) files_.push_back(f.get<std::string>());
  } catch (const std::exception&) {  // unreadable: start with none
  }
}

std::string RecentFiles::defaultPath() {
  if (const char* cfg = std::getenv("XDG_CONFIG_HOME"); cfg && *cfg) return std::string(cfg) + "/faceplay/recent.json";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.config/faceplay/recent.json";
  return "";
}

void RecentFiles::add(const std::string& file) {
  std::error_code ec;
  std::string abs = fs::absolute(file, ec).lexically_normal().string();
  if (ec) abs = file;
  files_.erase(std::remove(files_.begin(), files_.end(), abs), files_.end());
  files_.insert(files_.begin(), abs);
  if (files_.size() > kMaxRecent) files_.resize(kMaxRecent);
  if (path_.empty()) return;
  try {
    fs::create_directories(fs::path(path_).parent_path(), ec);
    core::writeFileAtomic(path_, nlohmann::json{{"recent", files_}}.dump(2) + "\n");
  } catch (const std::exception&) {  // a convenience: never an error popup
  }
}

}  // namespace fplay::app
