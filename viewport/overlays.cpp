#include "overlays.h"

#include "anim/skeleton.h"

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace mpml3d::viewport {

namespace {

QColor agentColor(size_t i)
{
    static const QColor palette[] = {QColor(0x2f, 0x7d, 0xe1), QColor(0xe0, 0x6c, 0x1f),
                                     QColor(0x23, 0x9a, 0x5f), QColor(0xb8, 0x3a, 0x8c),
                                     QColor(0x6a, 0x5a, 0xcd), QColor(0x9a, 0x7b, 0x12)};
    return palette[i % std::size(palette)];
}

const QColor kHighlight(0xff, 0xc4, 0x00);

/// A label in a dark rounded box, its bottom centre at `anchor`; returns the box.
QRectF label(QPainter &p, QPointF anchor, const QString &text, const QColor &accent)
{
    const QFontMetricsF fm(p.font());
    QRectF box(anchor.x() - fm.horizontalAdvance(text) / 2 - 6, anchor.y() - fm.height() - 4,
               fm.horizontalAdvance(text) + 12, fm.height() + 4);
    box.moveTop(std::max(box.top(), p.viewport().top() + 1.0)); // kept inside the view
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(20, 22, 28, 190));
    p.drawRoundedRect(box, 4, 4);
    p.setBrush(accent);
    p.drawRect(QRectF(box.left(), box.top() + 3, 3, box.height() - 6));
    p.setPen(Qt::white);
    p.drawText(box, Qt::AlignCenter, text);
    return box;
}

/// A speech-bubble-like box with `text` (wrapped), its tail pointing down at `tip`.
QRectF bubble(QPainter &p, QPointF tip, const QString &text, float bottomGap)
{
    const QFontMetricsF fm(p.font());
    const qreal maxWidth = std::max<qreal>(120, fm.averageCharWidth() * 28);
    QRectF r = fm.boundingRect(QRectF(0, 0, maxWidth, 1000), Qt::TextWordWrap, text);
    r.setSize(r.size() + QSizeF(20, 14));
    r.moveCenter(QPointF(tip.x(), tip.y() - bottomGap - r.height() / 2));
    // Kept inside the view; the tail still points at the head if there is room for it.
    const QRectF view = p.viewport();
    r.moveTop(std::max(r.top(), view.top() + 2));
    r.moveLeft(std::clamp(r.left(), view.left() + 2,
                          std::max(view.left() + 2, view.right() - r.width() - 2)));
    QPainterPath path;
    path.addRoundedRect(r, 9, 9);
    if (r.bottom() + 4 < tip.y()) {
        QPolygonF tail;
        const qreal x = std::clamp(tip.x(), r.left() + 12, r.right() - 12);
        tail << QPointF(x - 7, r.bottom() - 1) << QPointF(x + 7, r.bottom() - 1)
             << QPointF(tip.x() + 2, tip.y() - 2);
        path.addPolygon(tail);
    }
    path.setFillRule(Qt::WindingFill);
    p.setPen(QPen(QColor(40, 44, 52), 1.5));
    p.setBrush(QColor(255, 255, 250));
    p.drawPath(path.simplified());
    p.setPen(QColor(20, 20, 24));
    p.drawText(r.adjusted(10, 7, -10, -7), Qt::TextWordWrap | Qt::AlignCenter, text);
    return r;
}

void paintSubtitles(QPainter &p, const std::vector<AgentOverlay> &agents, QSize size)
{
    QFont font = p.font();
    font.setPixelSize(std::clamp(size.height() / 26, 11, 30));
    p.setFont(font);
    const QFontMetricsF fm(font);
    qreal y = size.height() - fm.height() * 0.6;
    for (size_t i = agents.size(); i-- > 0;) {
        const player::Player::AgentStatus &s = agents[i].status;
        if (s.speech.isEmpty()) continue;
        const QString who = agents[i].name + QStringLiteral(": ");
        QString before = s.speech, word, after;
        if (s.wordBegin >= 0 && s.wordEnd > s.wordBegin) {
            before = s.speech.left(s.wordBegin);
            word = s.speech.mid(s.wordBegin, s.wordEnd - s.wordBegin);
            after = s.speech.mid(s.wordEnd);
        }
        // A long sentence keeps the word spoken now in view: the start is cut first.
        const qreal room = size.width() * 0.92 - fm.horizontalAdvance(who);
        while (fm.horizontalAdvance(before + word + after) > room && before.size() > 1)
            before = QStringLiteral("\u2026") + before.mid(before.indexOf(u' ', 2) + 1);
        after = fm.elidedText(after, Qt::ElideRight,
                              std::max<qreal>(0, room - fm.horizontalAdvance(before + word)));
        const qreal width = fm.horizontalAdvance(who + before + word + after);
        qreal x = (size.width() - width) / 2;
        const QRectF box(x - 10, y - fm.ascent() - 5, width + 20, fm.height() + 8);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(0, 0, 0, 165));
        p.drawRoundedRect(box, 6, 6);
        auto run = [&](const QString &t, const QColor &c) {
            p.setPen(c);
            p.drawText(QPointF(x, y), t);
            x += fm.horizontalAdvance(t);
        };
        run(who, agentColor(i).lighter(150));
        run(before, QColor(235, 235, 235));
        run(word, kHighlight);
        run(after, QColor(235, 235, 235));
        y -= fm.height() + 12;
    }
}

} // namespace

std::optional<OverlayOptions> parseOverlays(const QString &list, QString *error)
{
    OverlayOptions o{false, false, false, false, false};
    for (const QString &raw : list.split(u',', Qt::SkipEmptyParts)) {
        const QString name = raw.trimmed();
        if (name == u"all") {
            o = {true, true, true, true, true};
        } else if (name == u"none") {
            o = {false, false, false, false, false};
        } else if (name == u"skeleton") {
            o.skeleton = true;
        } else if (name == u"gaze") {
            o.gazeRays = true;
        } else if (name == u"subtitles") {
            o.subtitles = true;
        } else if (name == u"bubbles") {
            o.bubbles = true;
        } else if (name == u"tasks") {
            o.status = true;
        } else {
            if (error)
                *error = QStringLiteral("unknown overlay '%1': use skeleton, gaze, subtitles, "
                                        "bubbles, tasks, all or none, separated by commas")
                             .arg(name);
            return std::nullopt;
        }
    }
    return o;
}

Projection::Projection(const Camera &camera, QSize size)
    : m_viewProjection(camera.projection(float(size.width()) / float(std::max(1, size.height()))) *
                       camera.view()),
      m_size(size)
{
}

std::optional<QPointF> Projection::operator()(const glm::vec3 &p) const
{
    const glm::vec4 clip = m_viewProjection * glm::vec4(p, 1.0f);
    if (clip.w <= 1e-4f) return std::nullopt;
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    return QPointF((ndc.x * 0.5 + 0.5) * m_size.width(), (0.5 - ndc.y * 0.5) * m_size.height());
}

std::optional<QPointF> project(const Camera &camera, QSize size, const glm::vec3 &p)
{
    return Projection(camera, size)(p);
}

void paintOverlays(QPainter &p, const std::vector<AgentOverlay> &agents,
                   const std::vector<ObjectOverlay> &objects, const Camera &camera, QSize size,
                   const OverlayOptions &options, const JointRef &selected, const JointRef &hovered)
{
    const Projection toScreen(camera, size);
    p.save();
    p.setRenderHint(QPainter::Antialiasing);
    p.setRenderHint(QPainter::TextAntialiasing);
    QFont base = p.font();
    base.setPixelSize(std::clamp(size.height() / 48, 10, 16));
    p.setFont(base);
    for (size_t i = 0; i < agents.size(); ++i) {
        const AgentOverlay &a = agents[i];
        const QColor color = agentColor(i);
        std::vector<std::optional<QPointF>> at(a.joints.size());
        for (size_t j = 0; j < a.joints.size(); ++j)
            at[j] = toScreen(a.joints[j]);
        if (options.skeleton && a.skeleton) {
            p.setPen(QPen(color, 2.0, Qt::SolidLine, Qt::RoundCap));
            for (int j = 0; j < a.skeleton->size(); ++j) {
                const int parent = (*a.skeleton)[j].parent;
                if (parent >= 0 && at[size_t(j)] && at[size_t(parent)])
                    p.drawLine(*at[size_t(parent)], *at[size_t(j)]);
            }
            p.setPen(QPen(color.darker(130), 1.2));
            p.setBrush(Qt::white);
            for (const auto &q : at)
                if (q) p.drawEllipse(*q, 2.6, 2.6);
        }
        if (options.gazeRays && a.status.gazePoint) {
            const auto from = toScreen(a.eyes);
            const auto to = toScreen(*a.status.gazePoint);
            if (from && to) {
                p.setPen(QPen(color, 1.6, Qt::DashLine));
                p.drawLine(*from, *to);
                p.setBrush(Qt::NoBrush);
                p.drawEllipse(*to, 5, 5);
            }
        }
        auto jointAt = [&](const JointRef &r) -> std::optional<QPointF> {
            if (r.agent != a.name || r.joint.empty() || !a.skeleton) return std::nullopt;
            const int j = a.skeleton->find(r.joint);
            return j >= 0 ? at[size_t(j)] : std::nullopt;
        };
        if (const auto q = jointAt(selected)) {
            p.setPen(QPen(kHighlight, 2.6));
            p.setBrush(QColor(255, 196, 0, 90));
            p.drawEllipse(*q, 7, 7);
            label(p, *q - QPointF(0, 10), QString::fromStdString(selected.joint), kHighlight);
        }
        if (const auto q = jointAt(hovered); q && !(hovered == selected))
            label(p, *q - QPointF(0, 8), QString::fromStdString(hovered.joint), color);

        const auto top = toScreen(a.top);
        if (!top) continue;
        qreal above = 6; // how far above the head the next box goes
        if (options.status || (selected.agent == a.name && selected.joint.empty())) {
            QString text = a.name;
            if (options.status) {
                if (!a.status.task.isEmpty()) text += QStringLiteral("  \u25b8 ") + a.status.task;
                if (!a.status.gesture.isEmpty())
                    text += (a.status.inTransition ? QStringLiteral("  \u2192 ")
                                                   : QStringLiteral("  \u25cf ")) +
                            a.status.gesture;
            }
            const QColor accent = selected.agent == a.name ? kHighlight : color;
            above += label(p, *top - QPointF(0, above), text, accent).height() + 6;
        }
        if (options.bubbles && !a.status.written.isEmpty()) {
            QFont f = base;
            f.setPixelSize(base.pixelSize() + 2);
            p.setFont(f);
            bubble(p, *top - QPointF(0, above - 6), a.status.written, 6);
            p.setFont(base);
        }
    }
    if (options.status)
        for (const ObjectOverlay &o : objects)
            if (const auto q = toScreen(o.top)) label(p, *q, o.name, QColor(150, 150, 150));
    if (options.subtitles) paintSubtitles(p, agents, size);
    p.restore();
}

std::optional<JointRef> pickJoint(const std::vector<AgentOverlay> &agents, const Camera &camera,
                                  QSize size, QPointF at, float radius)
{
    const Projection toScreen(camera, size);
    std::optional<JointRef> best;
    qreal bestDistance = radius;
    for (const AgentOverlay &a : agents) {
        if (!a.skeleton) continue;
        for (size_t j = 0; j < a.joints.size(); ++j) {
            const auto q = toScreen(a.joints[j]);
            if (!q) continue;
            const qreal d = std::hypot(q->x() - at.x(), q->y() - at.y());
            if (d <= bestDistance) {
                bestDistance = d;
                best = JointRef{a.name, (*a.skeleton)[int(j)].name};
            }
        }
    }
    return best;
}

} // namespace mpml3d::viewport
