// `mpml3d render`: frames of a presentation, drawn offscreen by the viewport's renderer.
#include "render.h"

#include "presentation.h"

#include "mpml/diagnostic.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/player.h"
#include "viewport/playerscene.h"

#include <QDir>
#include <QGuiApplication>
#include <QImage>

#include <cstdio>

namespace mpml3d::cli {

namespace {

int fail(const QString &message, int code = 1)
{
    std::fprintf(stderr, "mpml3d render: %s\n", qPrintable(message));
    return code;
}

} // namespace

int render(int argc, char **argv)
{
    QGuiApplication app(argc, argv);
    QStringList args = app.arguments().mid(2); // past "mpml3d render"
    QString file, input, out;
    QList<double> times;
    QSize size(640, 480);
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        const bool more = i + 1 < args.size();
        if (a == u"--input" && more) {
            input = args[++i];
        } else if (a == u"--out" && more) {
            out = args[++i];
        } else if (a == u"--at" && more) {
            for (const QString &t : args[++i].split(u',', Qt::SkipEmptyParts)) {
                bool ok = false;
                times << t.toDouble(&ok);
                if (!ok || times.last() < 0)
                    return fail("--at takes times in seconds, e.g. --at 0.5,1,2.5", 2);
            }
        } else if (a == u"--size" && more) {
            const QStringList wh = args[++i].split(u'x');
            if (wh.size() != 2 || wh[0].toInt() < 16 || wh[1].toInt() < 16 ||
                wh[0].toInt() > 8192 || wh[1].toInt() > 8192)
                return fail("--size takes WIDTHxHEIGHT, e.g. 640x480", 2);
            size = QSize(wh[0].toInt(), wh[1].toInt());
        } else if (a.startsWith(u'-')) {
            return fail("unknown option " + a, 2);
        } else {
            file = a;
        }
    }
    if (file.isEmpty() || out.isEmpty() || times.isEmpty())
        return fail("usage: mpml3d render FILE [--input IN] --at T1,T2,... --out DIR [--size WxH]",
                    2);
    std::sort(times.begin(), times.end());
    const ResourceLocator resources;
    const auto player = loadPresentation(file, input, player::Player::Options{}, resources);
    if (!player) return 1;
    player::Player &p = *player;
    if (!QDir().mkpath(out)) return fail("cannot create " + out);
    viewport::OffscreenRenderer renderer;
    QString error;
    if (!renderer.create(size, &error)) return fail(error);
    p.start();
    // The camera frames everybody at the start and stays, so that frames compare.
    const viewport::PlayerScene first = viewport::PlayerScene::of(p);
    const viewport::Camera camera =
        viewport::Camera::framing(first.min, first.max, float(size.width()) / float(size.height()));
    for (double t : times) {
        while (p.time() < t - 1e-9)
            p.step();
        const QImage image = renderer.render(viewport::PlayerScene::of(p).characters, camera);
        const QString path = QDir(out).filePath(QStringLiteral("frame-%1.png").arg(t, 0, 'f', 3));
        if (image.isNull() || !image.save(path)) return fail("cannot write " + path);
        std::printf("%s\n", qPrintable(path));
    }
    return 0;
}

} // namespace mpml3d::cli
