// Autosave and crash recovery. While a document has unsaved changes, the editor writes it every
// few seconds, and whenever an evaluation starts, to a recovery file beside it (or in the user's
// state folder when untitled). Only a save, or the user choosing to discard the changes, deletes
// it; if it is still there at the next start (or when the file is opened again), the last session
// ended without saving and the editor offers to restore it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "editor/model/document.hpp"

namespace grotto::editor {

// `<graph path>.recovery.json`, or `<state dir>/untitled.recovery.json` for an untitled graph,
// where the state dir is $XDG_STATE_HOME/grotto, else $HOME/.local/state/grotto, else /tmp.
std::string recovery_path(const std::string& document_path);
// The editor's state folder: $XDG_STATE_HOME/grotto, else $HOME/.local/state/grotto, else /tmp.
std::string state_dir();

// Recent files (File > Open Recent): absolute paths, newest first, at most kRecentFileCount, kept
// in state_dir()/recent.txt (one path a line). A missing or unreadable list is empty.
constexpr std::size_t kRecentFileCount = 10;
std::vector<std::string> load_recent_files();
// Puts `path` first (once) and writes the list atomically; returns it.
std::vector<std::string> add_recent_file(const std::string& path);

class Autosaver {
 public:
  // Writes at most once per `interval_s` seconds, and only when the graph changed since.
  explicit Autosaver(double interval_s = 5.0) : interval_s_(interval_s) {}

  // Call every frame with a monotonic clock in seconds. Returns an error if writing failed.
  graph::Status tick(const Document& doc, double now_s);
  // Writes the recovery file now if the document is dirty and changed since the last write.
  // When the document is clean (e.g. undone back to its file), removes only a recovery file this
  // Autosaver wrote: a file left by a crashed session stays until the user decides.
  graph::Status flush(const Document& doc);
  // Deletes the document's recovery file and the one last written for it under an earlier name
  // (after a save or Save As, or when the user discards the changes).
  void discard(const Document& doc);
  // The document was replaced (New, Open): stop tracking the old one without deleting anything.
  void forget();

 private:
  double interval_s_;
  double last_write_s_ = -1e9;
  std::uint64_t written_revision_ = ~std::uint64_t{0};
  std::string written_path_;
};

// The text of a recovery file left for `document_path`, if any is there and is newer than the
// document itself (or the document does not exist).
std::optional<std::string> find_recovery(const std::string& document_path);
// Deletes the recovery file of `document_path` ("" = the untitled one), if any.
void remove_recovery(const std::string& document_path);

}  // namespace grotto::editor
