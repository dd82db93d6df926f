#pragma once

// The golden trace cases (tests/runtime/traces): one folder each with the script, its seed,
// an optional input file and the expected JSON Lines. tst_traces compares the trace with
// them; tst_events compares the typed events with the same traces.

#include "mpml/validator.h"
#include "player/inputscript.h"
#include "player/player.h"

#include <QDir>
#include <QFile>
#include <QtTest>

#include <optional>

namespace mpml3d::test {

inline QByteArray readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

/// The rows of a data function: a column "dir" with each case's folder.
inline void addGoldenTraceRows()
{
    QTest::addColumn<QString>("dir");
    const QDir cases(QStringLiteral(MPML3D_SOURCE_DIR "/tests/runtime/traces"));
    const QStringList names = cases.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name);
    QVERIFY(names.size() >= 9);
    for (const QString &n : names)
        QTest::newRow(qPrintable(n)) << cases.absoluteFilePath(n);
}

/// What a case plays: its script's check, the player's options (the case's seed) and its
/// input, if it has one. The caller asserts the check has no errors before it plays.
struct GoldenCase
{
    CheckResult check;
    player::Player::Options options;
    std::optional<player::InputScript> input;
};

inline GoldenCase loadGoldenCase(const QString &dir)
{
    GoldenCase c;
    c.check = checkFile(dir + QStringLiteral("/script.mpml3d"));
    c.options.seed = QString::fromUtf8(readAll(dir + QStringLiteral("/seed"))).trimmed().toUInt();
    if (QFile::exists(dir + QStringLiteral("/input.txt")))
        c.input = player::InputScript::parseFile(dir + QStringLiteral("/input.txt"));
    return c;
}

} // namespace mpml3d::test
