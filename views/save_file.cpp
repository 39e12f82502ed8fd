#include "views/save_file.h"

#include <QBuffer>

#include "core/errors.h"
#include "core/io/output_file.h"

namespace amesh::views {

void save_bytes(const QString& path, const QByteArray& bytes) {
  io::write_file(path.toStdString(), {bytes.constData(), static_cast<std::size_t>(bytes.size())});
}

void save_png(const QString& path, const QImage& image) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (image.isNull() || !image.save(&buffer, "PNG"))
    throw FileError(path.toStdString() + ": cannot encode the picture as PNG");
  save_bytes(path, bytes);
}

}  // namespace amesh::views
