// undo_stack.cpp — snapshot history.
#include "app/faceplay/undo_stack.h"

#include <utility>

namespace fplay::app {

void UndoStack::push(EditState before, std::string label) {
  undo_.push_back({std::move(before), std::move(label)});
  if (undo_.size() > capacity_) undo_.erase(undo_.begin());
  redo_.clear();
}

bool UndoStack::undo(EditState& current) {
  if (undo_.empty()) return false;
  Entry e = std::move(undo_.back());
  undo_.pop_back();
  std::swap(current, e.state);
  redo_.push_back(std::move(e));
  return true;
}

bool UndoStack::redo(EditState& current) {
  if (redo_.empty()) return false;
  Entry e = std::move(redo_.back());
  redo_.pop_back();
  std::swap(current, e.state);
  undo_.push_back(std::move(e));
  return true;
}

const std::string& UndoStack::nextUndoLabel() const {
  static const std::string none;
  return undo_.empty() ? none : undo_.back().label;
}

}  // namespace fplay::app
