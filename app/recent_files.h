// File > Open Recent: the ten files opened last (most recent first, kept in QSettings), and the
// folder the file dialogs start in.
#pragma once

#include <QObject>
#include <QStringList>
#include <functional>

class QMenu;

namespace amesh::app {

class RecentFiles : public QObject {
  Q_OBJECT
 public:
  RecentFiles(QMenu* menu, std::function<void(const QString&)> open, QObject* parent);

  // Reads the list and the folder from the settings.
  void load();
  // Writes them.
  void save() const;
  // `path` opened: first in the list, its folder the dialogs' folder.
  void add(const QString& path);
  // `path` written (an export): its folder the dialogs' folder; the list keeps what was opened.
  void set_folder_of(const QString& path);
  const QStringList& files() const { return files_; }
  const QString& last_dir() const { return last_dir_; }

 private:
  void rebuild_menu();

  QMenu* menu_;
  std::function<void(const QString&)> open_;
  QStringList files_;
  QString last_dir_;
};

}  // namespace amesh::app
