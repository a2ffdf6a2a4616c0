// An ImGui-drawn file browser for Open, Save As and Export: the current folder, its sub-folders
// and the files with one extension (.json or .glb), and a name field that also takes a whole
// path. Dear ImGui and std::filesystem only: testable without a window.
#pragma once

#include <string>
#include <vector>

namespace grotto::editor {

struct FileBrowser {
  std::string folder;  // the folder listed; "" = the working directory (paths stay relative)
  std::string name;  // the name field: a file name in `folder`, or a relative or absolute path
  std::string extension;  // ".json" or ".glb": the filter, added to a name without it
  bool is_existing_only = false;  // Open: the file must exist
  std::string error;  // why the last confirmation was refused ("" = none)
};

// Starts browsing for `extension` files: at `current_path`'s folder with its file name in the
// name field ("" = the working directory, empty name).
FileBrowser make_file_browser(const std::string& current_path, std::string extension,
                              bool is_existing_only);
// The path the name field names: a bare name lies in `folder`; the extension is added when the
// name has none ("cave" -> "cave.json").
std::string chosen_path(const FileBrowser& browser);
// Folders first, then files with the extension, sorted; no hidden entries. Names only.
struct FolderListing {
  std::vector<std::string> folders, files;
};
FolderListing list_folder(const FileBrowser& browser);
// Draws the folder line (with "Up"), the listing and the name field into the current window.
// Clicking a folder enters it; clicking a file puts its name in the field. Returns true when the
// user confirmed: Enter in the name field or a double-click on a file. `width` in pixels.
bool draw_file_browser(FileBrowser& browser, float width);
// Checks a confirmation: true when chosen_path() may be used, else sets browser.error.
bool accept_file_browser(FileBrowser& browser);

}  // namespace grotto::editor
