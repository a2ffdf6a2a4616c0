// The file browser of Open, Save As and Export, without a window: the paths it names, the folder
// listing and its filter, and what a confirmation accepts.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "editor/canvas/file_browser.hpp"
#include "editor/model/recovery.hpp"

namespace grotto::editor {
namespace {

namespace fs = std::filesystem;

class FileBrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "caves");
    fs::create_directories(dir_ / ".hidden");
    for (const char* f : {"b.json", "a.json", "cave.glb", "notes.txt"})
      std::ofstream(dir_ / f) << "{}";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_ = fs::path(::testing::TempDir()) /
                  ("grotto_browser_" + std::to_string(::getpid()) + "_" +
                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
};

// Issue 12: Save As adds .json to a name typed without it.
TEST_F(FileBrowserTest, ANameWithoutTheExtensionGetsIt) {
  FileBrowser b = make_file_browser((dir_ / "cave.json").string(), ".json", false);
  EXPECT_EQ(b.folder, dir_.string());
  EXPECT_EQ(b.name, "cave.json");
  b.name = "mycave";
  EXPECT_EQ(chosen_path(b), (dir_ / "mycave.json").string());
  b.name = "mycave.json";
  EXPECT_EQ(chosen_path(b), (dir_ / "mycave.json").string());
  b.name = "/elsewhere/x";  // a whole path typed in the field
  EXPECT_EQ(chosen_path(b), "/elsewhere/x.json");
  // Export's default stays relative to the working directory.
  EXPECT_EQ(chosen_path(make_file_browser("out/cave.glb", ".glb", false)), "out/cave.glb");
}

TEST_F(FileBrowserTest, ListsFoldersThenFilesOfTheExtensionOnly) {
  FileBrowser b = make_file_browser((dir_ / "x.json").string(), ".json", true);
  const FolderListing l = list_folder(b);
  EXPECT_EQ(l.folders, std::vector<std::string>{"caves"});
  EXPECT_EQ(l.files, (std::vector<std::string>{"a.json", "b.json"}));
  b.extension = ".glb";
  EXPECT_EQ(list_folder(b).files, std::vector<std::string>{"cave.glb"});
}

TEST_F(FileBrowserTest, OpenAcceptsOnlyAnExistingFile) {
  FileBrowser b = make_file_browser((dir_ / "a.json").string(), ".json", true);
  EXPECT_TRUE(accept_file_browser(b));
  b.name = "missing";
  EXPECT_FALSE(accept_file_browser(b));
  EXPECT_NE(b.error.find("missing.json does not exist"), std::string::npos) << b.error;
  b.name = "";
  EXPECT_FALSE(accept_file_browser(b));
}

// Issue 12: a recent-files list, newest first, each once, at most ten.
TEST_F(FileBrowserTest, RecentFilesKeepTheNewestFirstOnce) {
  ASSERT_EQ(::setenv("XDG_STATE_HOME", (dir_ / "state").c_str(), 1), 0);
  EXPECT_TRUE(load_recent_files().empty());
  add_recent_file((dir_ / "a.json").string());
  add_recent_file((dir_ / "b.json").string());
  const auto list = add_recent_file((dir_ / "a.json").string());
  EXPECT_EQ(list,
            (std::vector<std::string>{(dir_ / "a.json").string(), (dir_ / "b.json").string()}));
  EXPECT_EQ(load_recent_files(), list);
  for (int i = 0; i < 20; ++i)
    add_recent_file((dir_ / ("f" + std::to_string(i) + ".json")).string());
  EXPECT_EQ(load_recent_files().size(), kRecentFileCount);
  EXPECT_EQ(load_recent_files()[0], (dir_ / "f19.json").string());
  ::unsetenv("XDG_STATE_HOME");
}

}  // namespace
}  // namespace grotto::editor
