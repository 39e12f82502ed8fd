#include "app/recent_files.h"

#include <QAction>
#include <QFileInfo>
#include <QMenu>
#include <QSettings>

namespace amesh::app {

RecentFiles::RecentFiles(QMenu* menu, std::function<void(const QString&)> open, QObject* parent)
    : QObject(parent), menu_(menu), open_(std::move(open)) {
  rebuild_menu();
}

void RecentFiles::load() {
  QSettings s;
  files_ = s.value("recent").toStringList();
  last_dir_ = s.value("last_dir").toString();
  rebuild_menu();
}

void RecentFiles::save() const {
  QSettings s;
  s.setValue("recent", files_);
  s.setValue("last_dir", last_dir_);
}

void RecentFiles::add(const QString& path) {
  const QString absolute = QFileInfo(path).absoluteFilePath();
  files_.removeAll(absolute);
  files_.prepend(absolute);
  while (files_.size() > 10) files_.removeLast();
  last_dir_ = QFileInfo(absolute).absolutePath();
  QSettings().setValue("recent", files_);
  rebuild_menu();
}

void RecentFiles::set_folder_of(const QString& path) { last_dir_ = QFileInfo(path).absolutePath(); }

void RecentFiles::rebuild_menu() {
  menu_->clear();
  for (const QString& path : files_)
    connect(menu_->addAction(path), &QAction::triggered, this, [this, path] { open_(path); });
  menu_->setEnabled(!files_.isEmpty());
}

}  // namespace amesh::app
