// Runs the amesh command as a user does, for the CLI tests.
#pragma once

#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QtTest>

#include "test_support.h"

namespace amesh::test {

struct Run {
  int code = -1;
  QString out;
  QString err;
};

inline Run amesh_cli(const QStringList& args,
                     const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment()) {
  QProcess p;
  p.setProcessEnvironment(env);
  p.start(AMESH_BINARY, args);
  p.waitForFinished(60000);
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, QString::fromUtf8(p.readAllStandardOutput()),
          QString::fromUtf8(p.readAllStandardError())};
}

inline QJsonObject json_of(const Run& r) {
  QJsonParseError error;
  const QJsonDocument d = QJsonDocument::fromJson(r.out.toUtf8(), &error);
  if (error.error != QJsonParseError::NoError) qWarning() << "bad JSON:" << error.errorString() << r.out.left(300);
  return d.object();
}

}  // namespace amesh::test
