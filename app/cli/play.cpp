// `mpml3d play`: the presentation in a window, in real time.
#include "play.h"

#include "presentation.h"

#include "mpml/resources.h"
#include "viewport/playerscene.h"
#include "viewport/viewportwidget.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QLabel>
#include <QMainWindow>
#include <QTimer>
#include <QToolBar>

#include <cstdio>

namespace mpml3d::cli {

int play(int argc, char **argv)
{
    QApplication app(argc, argv);
    QStringList args = app.arguments().mid(2);
    QString file, input;
    double speed = 1;
    for (qsizetype i = 0; i < args.size(); ++i) {
        if (args[i] == u"--input" && i + 1 < args.size())
            input = args[++i];
        else if (args[i] == u"--speed" && i + 1 < args.size())
            speed = args[++i].toDouble();
        else if (args[i].startsWith(u'-')) {
            std::fprintf(stderr, "mpml3d play: unknown option %s\n", qPrintable(args[i]));
            return 2;
        } else
            file = args[i];
    }
    if (file.isEmpty() || !(speed > 0)) {
        std::fprintf(stderr, "usage: mpml3d play FILE [--input IN] [--speed S]\n");
        return 2;
    }
    const ResourceLocator resources;
    std::unique_ptr<player::Player> player =
        loadPresentation(file, input, player::Player::Options{}, resources);
    if (!player) return 1;
    player->start();

    QMainWindow window;
    window.setWindowTitle(QStringLiteral("MPML3D Player - %1").arg(file));
    auto *view = new viewport::ViewportWidget;
    window.setCentralWidget(view);
    auto *bar = window.addToolBar(QStringLiteral("Transport"));
    QAction *playPause = bar->addAction(QStringLiteral("Pause"));
    QAction *restart = bar->addAction(QStringLiteral("Restart"));
    auto *clock = new QLabel;
    bar->addSeparator();
    bar->addWidget(clock);
    window.resize(900, 700);

    bool running = true;
    double played = 0; // seconds of presentation time owed to the clock
    QElapsedTimer wall;
    wall.start();
    auto show = [&]() {
        const viewport::PlayerScene scene = viewport::PlayerScene::of(*player);
        view->setScene(scene.characters, scene.min, scene.max);
        clock->setText(QStringLiteral("  %1 s%2")
                           .arg(player->time(), 0, 'f', 2)
                           .arg(player->finished() ? "  (end)" : ""));
    };
    QObject::connect(playPause, &QAction::triggered, [&]() {
        running = !running;
        playPause->setText(running ? QStringLiteral("Pause") : QStringLiteral("Play"));
        wall.restart();
    });
    QObject::connect(restart, &QAction::triggered, [&]() {
        player = loadPresentation(file, input, player::Player::Options{}, resources);
        if (!player) { // the file no longer checks: its diagnostics went to stderr
            QApplication::exit(1);
            return;
        }
        player->start();
        played = 0;
        wall.restart();
        show();
    });
    QTimer timer;
    QObject::connect(&timer, &QTimer::timeout, [&]() {
        if (!player) return;
        if (running) {
            played += double(wall.restart()) / 1000.0 * speed;
            // Fixed steps, as in the headless player: the same script gives the same motion.
            while (played >= 1.0 / 60) {
                player->step();
                played -= 1.0 / 60;
            }
        } else {
            wall.restart();
        }
        show();
    });
    timer.start(16);
    show();
    window.show();
    return app.exec();
}

} // namespace mpml3d::cli
