#pragma once

// The editor tests' gestures file: the mannequin's folder copied into a temporary folder,
// with a gesture of three adverbs added, open in a workspace that the catalog pane follows.

#include "documents/catalogdocument.h"
#include "editor/adverbs/catalogpane.h"
#include "waits.h"
#include "workspace/workspace.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <memory>

namespace mpml3d::test {

using editor::CatalogPane;
using studio::CatalogDocument;
using studio::Workspace;

inline constexpr int kWait = kEventTimeoutMs;
inline const QString kMannequin =
    QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");

/// A gesture with three adverbs, made of the beat's samples, so that a slice is shown.
inline const QString kReach = QStringLiteral(
    "    <Gesture name=\"reach\" type=\"culmination\">\n"
    "        <Adverb name=\"speed\" min=\"0\" max=\"1\" default=\"0.5\"/>\n"
    "        <Adverb name=\"amplitude\" min=\"0\" max=\"2\" default=\"1\"/>\n"
    "        <Adverb name=\"height\" min=\"-1\" max=\"1\" default=\"0\"/>\n"
    "        <Sample animation=\"animations/beat_slow_small.anim.xml\" position=\"0 0 -1\"/>\n"
    "        <Sample animation=\"animations/beat_slow_large.anim.xml\" position=\"0 2 1\"/>\n"
    "        <Sample animation=\"animations/beat_fast_small.anim.xml\" position=\"1 0 1\"/>\n"
    "        <Sample animation=\"animations/beat_fast_large.anim.xml\" position=\"1 2 -1\"/>\n"
    "    </Gesture>\n");

inline QByteArray bytesOf(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

/// The mannequin's folder copied into `dir`, its gestures file with the reach gesture added.
inline QString copyMannequin(const QTemporaryDir &dir)
{
    const QDir shipped(kMannequin);
    QDirIterator files(shipped.path(), QDir::Files, QDirIterator::Subdirectories);
    while (files.hasNext()) {
        const QString from = files.next();
        const QString to =
            dir.filePath(QStringLiteral("mannequin/") + shipped.relativeFilePath(from));
        QDir().mkpath(QFileInfo(to).absolutePath());
        QFile::copy(from, to);
        QFile(to).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    }
    const QString path = dir.filePath(QStringLiteral("mannequin/gestures.xml"));
    QString text = QString::fromUtf8(bytesOf(path));
    text.insert(text.lastIndexOf(QStringLiteral("</Gestures>")), kReach);
    QFile f(path);
    if (f.open(QIODevice::WriteOnly | QIODevice::Truncate)) f.write(text.toUtf8());
    return path;
}

/// A workspace with the copied gestures file open as the front document, and the pane
/// following it, shown.
struct CatalogFixture
{
    QTemporaryDir dir;
    QString path;
    QByteArray original;
    std::unique_ptr<Workspace> ws;
    std::unique_ptr<CatalogPane> pane;
    studio::Document *document = nullptr;
    CatalogDocument *catalog = nullptr;
    bool ok = false;

    CatalogFixture()
    {
        path = copyMannequin(dir);
        original = bytesOf(path);
        ws = std::make_unique<Workspace>(dir.filePath(QStringLiteral("recovery")));
        pane = std::make_unique<CatalogPane>(ws.get());
        pane->resize(900, 760);
        QString error;
        document = ws->open(path, &error);
        if (!document) return;
        ws->setFront(document);
        catalog = ws->existingCatalogOf(document);
        pane->show();
        ok = catalog && pane->catalog() == catalog && QTest::qWaitForWindowExposed(pane.get());
    }
    int find(const char *name) const { return catalog->catalog().find(name); }
    const anim::GestureSample &sample(int g, int s) const
    {
        return catalog->catalog().gestures[size_t(g)].samples[size_t(s)];
    }
};

} // namespace mpml3d::test
