// The undo commands: one class per kind of change to the document. They are the only code that
// reaches Document's raw mutators (through DocumentCommand).
#pragma once

#include <QUndoCommand>

#include <utility>
#include <vector>

#include "app/document.h"

namespace amesh::app {

class DocumentCommand : public QUndoCommand {
 protected:
  explicit DocumentCommand(Document* doc) : doc_(doc) {}
  ItemId new_id() { return doc_->next_id(); }
  void insert(const Item& item, std::size_t position) { doc_->insert_raw(item, position); }
  Item take(ItemId id, std::size_t* position) { return doc_->take_raw(id, position); }
  void update(const Item& item) { doc_->update_raw(item); }
  Document* doc_;
};

// Adds an item (opened, duplicated or made by an operation) at the end.
class AddItemCommand : public DocumentCommand {
 public:
  AddItemCommand(Document* doc, Item item, const QString& text);
  ItemId item_id() const { return item_.id; }
  void redo() override;
  void undo() override;

 private:
  Item item_;
};

// Removes an item with all its descendants.
class RemoveItemsCommand : public DocumentCommand {
 public:
  RemoveItemsCommand(Document* doc, ItemId root);
  void redo() override;
  void undo() override;

 private:
  std::vector<ItemId> ids_;  // parent before children
  std::vector<std::pair<Item, std::size_t>> removed_;
};

// Base of the commands that replace one item by a changed copy of it.
class ChangeItemCommand : public DocumentCommand {
 public:
  void redo() override { update(after_); }
  void undo() override { update(before_); }

 protected:
  ChangeItemCommand(Document* doc, const Item& before, const Item& after, const QString& text);
  Item before_, after_;
};

class RenameItemCommand : public ChangeItemCommand {
 public:
  RenameItemCommand(Document* doc, const Item& item, const QString& name);
};

class SetVisibilityCommand : public ChangeItemCommand {
 public:
  SetVisibilityCommand(Document* doc, const Item& item, bool visible);
};

// Changes that a continuous gesture (a slider drag) makes many of: consecutive commands of the
// same class, item and gesture number (> 0) merge into one undo step.
class GestureCommand : public ChangeItemCommand {
 public:
  int id() const override { return gesture_ > 0 ? kind_ : -1; }
  bool mergeWith(const QUndoCommand* other) override;

 protected:
  GestureCommand(Document* doc, const Item& before, const Item& after, const QString& text, int kind, int gesture)
      : ChangeItemCommand(doc, before, after, text), kind_(kind), gesture_(gesture) {}

 private:
  int kind_, gesture_;
};

class SetImageParamsCommand : public GestureCommand {
 public:
  SetImageParamsCommand(Document* doc, const Item& item, const image::ImageMeshParams& params, int gesture);
};

class SetTransformCommand : public GestureCommand {
 public:
  SetTransformCommand(Document* doc, const Item& item, const Transform& transform, int gesture);
};

}  // namespace amesh::app
