// The studio's exports (screenshots, charts, tables, frames) through core's one writer
// (io::write_file): complete before they replace the target, every write checked, and the reason of
// a failure in the error ("no space left on device (the disk is full)").
#pragma once

#include <QByteArray>
#include <QImage>
#include <QString>

namespace amesh::views {

// `bytes` as the file `path`; throws amesh::FileError.
void save_bytes(const QString& path, const QByteArray& bytes);
// `image` encoded as PNG at `path`; throws amesh::FileError.
void save_png(const QString& path, const QImage& image);

}  // namespace amesh::views
