#include "editor/canvas/file_browser.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace grotto::editor {
namespace {

namespace fs = std::filesystem;

fs::path listed(const FileBrowser& b) {
  return b.folder.empty() ? fs::path(".") : fs::path(b.folder);
}

}  // namespace

FileBrowser make_file_browser(const std::string& current_path, std::string extension,
                              bool is_existing_only) {
  FileBrowser b;
  const fs::path p(current_path);
  b.folder = p.parent_path().string();
  b.name = p.filename().string();
  b.extension = std::move(extension);
  b.is_existing_only = is_existing_only;
  return b;
}

std::string chosen_path(const FileBrowser& b) {
  fs::path p(b.name);
  if (!p.has_extension() || p.extension() != b.extension) p += b.extension;
  if (p.is_absolute() || b.folder.empty()) return p.string();
  return (fs::path(b.folder) / p).string();
}

FolderListing list_folder(const FileBrowser& b) {
  FolderListing out;
  std::error_code ec;
  for (fs::directory_iterator it(listed(b), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code type_ec;
    if (it->is_directory(type_ec))
      out.folders.push_back(name);
    else if (it->path().extension() == b.extension)
      out.files.push_back(name);
  }
  std::sort(out.folders.begin(), out.folders.end());
  std::sort(out.files.begin(), out.files.end());
  return out;
}

bool draw_file_browser(FileBrowser& b, float width) {
  std::error_code ec;
  const fs::path shown = fs::weakly_canonical(fs::absolute(listed(b), ec), ec);
  if (ImGui::SmallButton("Up")) {
    b.folder = shown.parent_path().string();
  }
  ImGui::SameLine();
  ImGui::TextDisabled("%s", shown.string().c_str());  // the current folder
  const FolderListing listing = list_folder(b);
  bool is_confirmed = false;
  ImGui::BeginChild("##files", {width, 260}, true);
  for (const auto& f : listing.folders)
    if (ImGui::Selectable((f + "/").c_str(), false)) {
      b.folder = b.folder.empty() ? f : (fs::path(b.folder) / f).string();
    }
  for (const auto& f : listing.files) {
    if (ImGui::Selectable(f.c_str(), f == b.name, ImGuiSelectableFlags_AllowDoubleClick)) {
      b.name = f;
      b.error.clear();
      if (ImGui::IsMouseDoubleClicked(0)) is_confirmed = true;
    }
  }
  if (listing.folders.empty() && listing.files.empty())
    ImGui::TextDisabled("no folders or %s files here", b.extension.c_str());
  ImGui::EndChild();
  ImGui::SetNextItemWidth(width - 60);
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  if (ImGui::InputText("name", &b.name, ImGuiInputTextFlags_EnterReturnsTrue)) is_confirmed = true;
  ImGui::TextDisabled("-> %s", chosen_path(b).c_str());
  if (!b.error.empty()) ImGui::TextColored({1.0f, 0.45f, 0.4f, 1.0f}, "%s", b.error.c_str());
  return is_confirmed;
}

bool accept_file_browser(FileBrowser& b) {
  b.error.clear();
  if (b.name.empty()) {
    b.error = "type a file name";
    return false;
  }
  std::error_code ec;
  if (b.is_existing_only && !fs::is_regular_file(chosen_path(b), ec)) {
    b.error = chosen_path(b) + " does not exist";
    return false;
  }
  return true;
}

}  // namespace grotto::editor
