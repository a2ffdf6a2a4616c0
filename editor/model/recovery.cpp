#include "editor/model/recovery.hpp"

#include <algorithm>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "graph/serialize.hpp"

namespace grotto::editor {
namespace fs = std::filesystem;

std::string state_dir() {
  if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x)
    return (fs::path(x) / "grotto").string();
  if (const char* h = std::getenv("HOME"); h && *h)
    return (fs::path(h) / ".local" / "state" / "grotto").string();
  return (fs::temp_directory_path() / "grotto").string();
}

std::string recovery_path(const std::string& document_path) {
  if (!document_path.empty()) return document_path + ".recovery.json";
  return (fs::path(state_dir()) / "untitled.recovery.json").string();
}

std::vector<std::string> load_recent_files() {
  std::vector<std::string> out;
  std::ifstream in(fs::path(state_dir()) / "recent.txt");
  for (std::string line; std::getline(in, line) && out.size() < kRecentFileCount;)
    if (!line.empty()) out.push_back(line);
  return out;
}

std::vector<std::string> add_recent_file(const std::string& path) {
  std::error_code ec;
  const std::string full = fs::absolute(path, ec).lexically_normal().string();
  std::vector<std::string> list = load_recent_files();
  list.erase(std::remove(list.begin(), list.end(), full), list.end());
  list.insert(list.begin(), full);
  if (list.size() > kRecentFileCount) list.resize(kRecentFileCount);
  std::string text;
  for (const auto& f : list) text += f + "\n";
  fs::create_directories(state_dir(), ec);
  (void)graph::write_file_atomic((fs::path(state_dir()) / "recent.txt").string(), text);
  return list;
}

graph::Status Autosaver::flush(const Document& doc) {
  const std::string path = recovery_path(doc.path());
  std::error_code ec;
  if (!doc.is_dirty()) {
    if (path == written_path_) fs::remove(path, ec);  // ours, and the file holds the same graph
    written_path_.clear();
    written_revision_ = doc.revision();
    return graph::ok_status();
  }
  if (doc.revision() == written_revision_ && path == written_path_) return graph::ok_status();
  if (!written_path_.empty() && written_path_ != path)
    fs::remove(written_path_, ec);  // the document was renamed (Save As) while dirty
  fs::create_directories(fs::path(path).parent_path(), ec);
  auto st = graph::write_file_atomic(path, doc.file_text());
  if (st) {
    written_path_ = path;
    written_revision_ = doc.revision();
  }
  return st;
}

graph::Status Autosaver::tick(const Document& doc, double now_s) {
  if (doc.revision() == written_revision_ && recovery_path(doc.path()) == written_path_)
    return graph::ok_status();
  if (now_s - last_write_s_ < interval_s_) return graph::ok_status();
  last_write_s_ = now_s;
  return flush(doc);
}

void Autosaver::discard(const Document& doc) {
  std::error_code ec;
  fs::remove(recovery_path(doc.path()), ec);
  if (!written_path_.empty()) fs::remove(written_path_, ec);
  written_path_.clear();
  written_revision_ = doc.revision();
}

void Autosaver::forget() {
  written_path_.clear();
  written_revision_ = ~std::uint64_t{0};
}

void remove_recovery(const std::string& document_path) {
  std::error_code ec;
  fs::remove(recovery_path(document_path), ec);
}

std::optional<std::string> find_recovery(const std::string& document_path) {
  const std::string path = recovery_path(document_path);
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  if (!document_path.empty() && fs::exists(document_path, ec) &&
      fs::last_write_time(document_path, ec) > fs::last_write_time(path, ec))
    return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) return std::nullopt;
  return text.str();
}

}  // namespace grotto::editor
