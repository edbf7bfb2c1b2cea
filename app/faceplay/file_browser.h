// file_browser.h — the in-app file browser's model (no native dialogs): a folder's entries filtered by the file
// types an action accepts (file_kind.h), and the recent files, kept across runs in
// $XDG_CONFIG_HOME/faceplay/recent.json (else ~/.config/faceplay/recent.json), newest first, at most kMaxRecent.
// The modal that shows it is drawPopups (panel_menu.cpp).
#pragma once
#include <string>
#include <vector>

namespace fplay::app {

struct BrowserEntry {
  std::string name;  ///< file or folder name
  bool folder = false;
};

/// Folders first, then files whose extension is in `extensions` (lower case with the dot; empty = every file),
/// each group sorted by name; hidden entries (".x") left out. Throws FileError naming the folder when it cannot be
/// read.
std::vector<BrowserEntry> listFolder(const std::string& folder, const std::vector<std::string>& extensions);

/// listFolder's result for the browser, which is drawn every frame: the folder is read again only when the folder
/// or the filter changes or after refresh() (the browser opening, its Refresh button), not once per frame.
class FolderListing {
 public:
  /// The entries of `folder` for `extensions` (listFolder). A folder that cannot be read gives no entries and its
  /// FileError's message in error(), also kept until the folder changes or refresh().
  const std::vector<BrowserEntry>& entries(const std::string& folder, const std::vector<std::string>& extensions);
  const std::string& error() const { return error_; }
  void refresh() { valid_ = false; }
  long long reads() const { return reads_; }  ///< folders listed so far (tests)

 private:
  bool valid_ = false;
  std::string folder_;
  std::vector<std::string> extensions_;
  std::vector<BrowserEntry> entries_;
  std::string error_;
  long long reads_ = 0;
};

class RecentFiles {
 public:
  static constexpr std::size_t kMaxRecent = 12;
  RecentFiles() = default;  ///< not persisted
  explicit RecentFiles(std::string path);  ///< loads `path` when it exists (a malformed file is ignored)
  static std::string defaultPath();        ///< "" without XDG_CONFIG_HOME or HOME

  const std::vector<std::string>& files() const { return files_; }
  /// Moves `file` (made absolute) to the front and saves (atomically; a failed save is ignored: recent files are a
  /// convenience).
  void add(const std::string& file);

 private:
  std::string path_;
  std::vector<std::string> files_;
};

}  // namespace fplay::app
