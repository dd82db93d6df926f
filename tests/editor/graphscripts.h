#pragma once

// Scripts for the graph view's tests and benchmark: a large plot made to measure.

#include <QString>

namespace mpml3d::test {

/// A valid script of `tasks` tasks over four agents' task managers and the scene's, with
/// priorities 0-4, three actions each (in a Sequential every third task, a Parallel every
/// fifth), startOn chains on begin and end, one perception per ten tasks starting a task,
/// and a scene.startTask every seventh task.
inline QString largePlot(int tasks)
{
    QString s = QStringLiteral("<MPML3D version=\"1.0\">\n  <Head>\n    <Entities>\n");
    for (int a = 0; a < 4; ++a)
        s += QStringLiteral("      <Entity type=\"human\" name=\"agent%1\"/>\n").arg(a);
    s += QStringLiteral("      <Entity type=\"user\" name=\"user\"/>\n    </Entities>\n  </Head>\n"
                        "  <Body startImmediately=\"t0, t1\">\n");
    for (int p = 0; p < tasks / 10; ++p)
        s += QStringLiteral(
                 "    <Perception name=\"p%1\" condition=\"user.attention &lt; 0.%2\"/>\n")
                 .arg(p)
                 .arg(p % 9 + 1);
    for (int t = 0; t < tasks; ++t) {
        QString attrs = QStringLiteral(" priority=\"%1\"").arg(t % 5);
        if (t % 5 != 4) attrs += QStringLiteral(" manager=\"agent%1\"").arg(t % 4);
        if (t >= 2 && t % 10 == 5 && t / 10 < tasks / 10)
            attrs += QStringLiteral(" startOn=\"p%1\"").arg(t / 10);
        else if (t >= 2)
            attrs +=
                QStringLiteral(" startOn=\"t%1.%2\"").arg(t - 2).arg(t % 3 ? u"end" : u"begin");
        s += QStringLiteral("    <Task name=\"t%1\"%2>\n").arg(t).arg(attrs);
        const QString agent = QStringLiteral("agent%1").arg(t % 4);
        const QString open = t % 3 == 0   ? QStringLiteral("      <Sequential>\n")
                             : t % 5 == 0 ? QStringLiteral("      <Parallel>\n")
                                          : QString();
        s += open;
        s += QStringLiteral("        <Action name=\"t%1a\"> %2.wait(0.%3) </Action>\n")
                 .arg(t)
                 .arg(agent)
                 .arg(t % 7 + 2);
        s += QStringLiteral("        <Action> %1.gaze(user) </Action>\n").arg(agent);
        if (t % 7 == 3 && t + 3 < tasks)
            s += QStringLiteral("        <Action> scene.startTask(\"t%1\") </Action>\n").arg(t + 3);
        else
            s += QStringLiteral("        <Action> %1.wait(0.2) </Action>\n").arg(agent);
        if (!open.isEmpty())
            s += open.contains(u"Seq") ? QStringLiteral("      </Sequential>\n")
                                       : QStringLiteral("      </Parallel>\n");
        s += QStringLiteral("    </Task>\n");
    }
    s += QStringLiteral("  </Body>\n</MPML3D>\n");
    return s;
}

} // namespace mpml3d::test
