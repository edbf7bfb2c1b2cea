// undo_stack.h — undo/redo for slider and key edits (Ctrl+Z / Ctrl+Shift+Z), as whole-state snapshots: an edit
// pushes the state from BEFORE it; undo swaps the current state with the top of the undo list. Snapshots are the
// controls x, the edited timeline clip (keys, length, frame rate, offset layer: a few KB to a few MB for long
// captures) and how many clips the session had (undo removes clips made or imported after the snapshot); the history
// is capped (oldest dropped).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "app/faceplay/clip_edit.h"

namespace fplay::app {

struct EditState {
  Eigen::VectorXf x;               ///< primary controls
  std::optional<TimelineClip> clip;  ///< the active timeline clip, if any
  int clipIndex = -1;                ///< which clip of the session it is (-1: none active)
  std::size_t nClips = 0;            ///< the session's number of clips
};

class UndoStack {
 public:
  explicit UndoStack(std::size_t capacity = 200) : capacity_(capacity) {}
  /// Records `before` (the state before an edit named `label`) and clears the redo list.
  void push(EditState before, std::string label);
  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  /// Swaps `current` with the most recent snapshot; returns false (no change) when there is none.
  bool undo(EditState& current);
  bool redo(EditState& current);
  const std::string& nextUndoLabel() const;
  std::size_t size() const { return undo_.size(); }
  void clear() { undo_.clear(); redo_.clear(); }

 private:
  struct Entry {
    EditState state;
    std::string label;
  };
  std::size_t capacity_;
  std::vector<Entry> undo_, redo_;
};

}  // namespace fplay::app
