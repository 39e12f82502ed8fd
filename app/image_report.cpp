#include "app/image_report.h"

#include <QLocale>

#include <cmath>

namespace amesh::app {
namespace {

QString strategy_text(const image::ImageMeshReport& r) {
  if (r.strategy != image::Strategy::Error) return QStringLiteral("threshold");
  return r.budget ? QStringLiteral("error-driven, budget %1 vertices%2")
                        .arg(format_count(r.budget), r.quality_insertion ? " with Steiner points" : "")
                  : QStringLiteral("error-driven, target %1 dB (%2 meshes searched)")
                        .arg(format_number(r.psnr_target, 1))
                        .arg(r.search_meshes);
}

QString chosen_text(const image::ImageMeshReport& r) {
  if (r.strategy != image::Strategy::Error)
    return QStringLiteral("%1, %2 after thinning")
        .arg(format_count(r.important_before), format_count(r.important_after));
  return r.quality_insertion
             ? QStringLiteral("%1 (%2 on the boundary; chosen on the quality mesh, %3 meshes made)")
                   .arg(format_count(r.important_before), format_count(r.greedy_initial), format_count(r.search_meshes))
             : QStringLiteral("%1 (%2 on the boundary; greedy with sampled colours %3 dB)")
                   .arg(format_count(r.important_before), format_count(r.greedy_initial),
                        format_number(r.greedy_psnr, 2));
}

QString time_text(const image::ImageMeshReport& r) {
  const auto& t = r.times;
  return r.strategy == image::Strategy::Error
             ? QStringLiteral("classify %1, insertion %2, remesh %3, colours %4 ms")
                   .arg(format_number(1000 * t.classify), format_number(1000 * t.importance),
                        format_number(1000 * t.remesh), format_number(1000 * t.colour))
             : QStringLiteral("classify %1, mask %2, thinning %3, remesh %4, colours %5 ms")
                   .arg(format_number(1000 * t.classify), format_number(1000 * t.importance),
                        format_number(1000 * t.thinning), format_number(1000 * t.remesh),
                        format_number(1000 * t.colour));
}

}  // namespace

QString format_number(double v, int digits) { return QLocale(QLocale::English).toString(v, 'f', digits); }

QString format_count(std::size_t v) { return QLocale(QLocale::English).toString(static_cast<qulonglong>(v)); }

std::vector<std::pair<QString, QString>> report_rows(const image::ImageMeshReport& r) {
  const bool error = r.strategy == image::Strategy::Error;
  const QString psnr =
      std::isfinite(r.fidelity.psnr_db) ? format_number(r.fidelity.psnr_db, 2) + " dB" : QStringLiteral("exact");
  return {
      {"Strategy", strategy_text(r)},
      {"Pixels", QStringLiteral("%1 (%2 x %3), %4 kept")
                     .arg(format_count(r.pixels))
                     .arg(r.width)
                     .arg(r.height)
                     .arg(format_count(r.kept_pixels))},
      {error ? "Chosen pixels" : "Important vertices", chosen_text(r)},
      {"Engine input", QStringLiteral("%1 points, %2 boundary segments")
                           .arg(format_count(r.input_points), format_count(r.constraints))},
      {"Vertices", format_count(r.vertices)},
      {"Triangles", format_count(r.triangles)},
      {"Steiner points", format_count(r.steiner_points)},
      {"Minimum angle", format_number(r.min_angle, 2) + " deg"},
      {"PSNR", psnr + ", " + QString::fromUtf8(image::vertex_colours_name(r.colours).data()) + " colours"},
      {"Compression", format_number(r.compression, 1) + " pixels per vertex"},
      {"Time", time_text(r)},
  };
}

}  // namespace amesh::app
