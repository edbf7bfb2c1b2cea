// file_browser_test.cpp — the file browser's model (app/faceplay/file_browser.h): folders first, files filtered by
// type and sorted, hidden entries left out; recent files newest first, deduplicated, capped and kept across runs.
#include <catch2/catch.hpp>
#include <filesystem>

#include "app/faceplay/file_browser.h"
#include "core/error.h"
#include "core/file_io.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("file_browser: a folder lists its sub-folders, then the files of the types asked for", "[app]") {
  const std::string dir = test::tmpDir("file_browser_list");
  std::filesystem::create_directories(dir + "/rigs");
  std::filesystem::create_directories(dir + "/.hidden");
  for (const char* f : {"b.csv", "a.CSV", "pose.json", "face.glb", ".dot.csv"}) core::writeFileAtomic(dir + "/" + f, "x");
  const auto entries = app::listFolder(dir, {".csv"});
  REQUIRE(entries.size() == 3);
  REQUIRE(entries[0].name == "rigs");
  REQUIRE(entries[0].folder);
  REQUIRE(entries[1].name == "a.CSV");  // extensions compare case-insensitively
  REQUIRE(entries[2].name == "b.csv");
  REQUIRE(app::listFolder(dir, {}).size() == 5);  // no filter: every visible entry
  REQUIRE_THROWS_AS(app::listFolder(dir + "/none", {}), FileError);
}

TEST_CASE("file_browser: the listing is read once per folder and filter, again only after refresh", "[app]") {
  const std::string dir = test::tmpDir("file_browser_listing");
  core::writeFileAtomic(dir + "/a.csv", "x");
  app::FolderListing l;
  REQUIRE(l.entries(dir, {".csv"}).size() == 1);
  core::writeFileAtomic(dir + "/b.csv", "x");
  for (int frame = 0; frame < 5; ++frame) REQUIRE(l.entries(dir, {".csv"}).size() == 1);  // drawn every frame
  REQUIRE(l.reads() == 1);
  l.refresh();  // the Refresh button (and opening the browser)
  REQUIRE(l.entries(dir, {".csv"}).size() == 2);
  REQUIRE(l.entries(dir, {}).size() == 2);  // another filter: read again
  REQUIRE(l.reads() == 3);
  REQUIRE(l.entries(dir + "/none", {}).empty());  // an unreadable folder: no entries, the reason, read once
  REQUIRE_THAT(l.error(), Catch::Contains(dir + "/none"));
  REQUIRE(l.entries(dir + "/none", {}).empty());
  REQUIRE(l.reads() == 4);
  REQUIRE(l.entries(dir, {}).size() == 2);  // back to a good folder: the error goes
  REQUIRE(l.error().empty());
}

TEST_CASE("file_browser: recent files are newest first, once each, at most kMaxRecent, kept on disk", "[app]") {
  const std::string dir = test::tmpDir("file_browser_recent");
  const std::string store = dir + "/cfg/recent.json";
  {
    app::RecentFiles r(store);
    REQUIRE(r.files().empty());
    r.add(dir + "/a.glb");
    r.add(dir + "/b.csv");
    r.add(dir + "/a.glb");
    REQUIRE(r.files() == std::vector<std::string>{dir + "/a.glb", dir + "/b.csv"});
  }
  app::RecentFiles again(store);
  REQUIRE(again.files() == std::vector<std::string>{dir + "/a.glb", dir + "/b.csv"});
  for (int i = 0; i < 20; ++i) again.add(dir + "/f" + std::to_string(i) + ".json");
  REQUIRE(again.files().size() == app::RecentFiles::kMaxRecent);
  REQUIRE(again.files().front() == dir + "/f19.json");
  core::writeFileAtomic(store, "not json");
  REQUIRE(app::RecentFiles(store).files().empty());  // a broken list is a convenience lost, not an error
}
