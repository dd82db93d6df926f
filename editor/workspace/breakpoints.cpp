#include "breakpoints.h"

#include "formats/readfile.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>

#include <optional>

namespace mpml3d::studio {

namespace {

std::optional<Breakpoint::On> onOf(const QString &name)
{
    if (name == u"start") return Breakpoint::On::Start;
    if (name == u"preempt") return Breakpoint::On::Preempt;
    if (name == u"fire") return Breakpoint::On::Fire;
    return std::nullopt;
}

/// The 1-based line and column of a byte offset in `bytes`.
QString lineColumn(const QByteArray &bytes, qsizetype offset)
{
    offset = std::clamp<qsizetype>(offset, 0, bytes.size());
    int line = 1;
    qsizetype lineStart = 0;
    for (qsizetype i = 0; i < offset; ++i)
        if (bytes[i] == '\n') {
            ++line;
            lineStart = i + 1;
        }
    return QStringLiteral("line %1, column %2").arg(line).arg(offset - lineStart + 1);
}

} // namespace

QString onName(Breakpoint::On on)
{
    switch (on) {
    case Breakpoint::On::Start:
        return QStringLiteral("start");
    case Breakpoint::On::Preempt:
        return QStringLiteral("preempt");
    case Breakpoint::On::Fire:
        return QStringLiteral("fire");
    }
    return {};
}

bool breakpointFits(const QString &key, Breakpoint::On on)
{
    if (key.startsWith(u"task:") && key.size() > 5) return on != Breakpoint::On::Fire;
    if (key.startsWith(u"perception:") && key.size() > 11) return on == Breakpoint::On::Fire;
    return false;
}

const Breakpoint *BreakpointSet::find(const QString &node, Breakpoint::On on) const
{
    for (const Breakpoint &b : m_breakpoints)
        if (b.node == node && b.on == on) return &b;
    return nullptr;
}

Breakpoint *BreakpointSet::findMutable(const QString &node, Breakpoint::On on)
{
    for (Breakpoint &b : m_breakpoints)
        if (b.node == node && b.on == on) return &b;
    return nullptr;
}

bool BreakpointSet::stopsAt(const QString &node, Breakpoint::On on) const
{
    if (m_allDisabled) return false;
    const Breakpoint *b = find(node, on);
    return b && b->enabled;
}

bool BreakpointSet::set(const QString &node, Breakpoint::On on, bool present)
{
    if (!breakpointFits(node, on) || bool(find(node, on)) == present) return false;
    if (present)
        m_breakpoints.append({node, on, true});
    else
        m_breakpoints.removeIf([&](const Breakpoint &b) { return b.node == node && b.on == on; });
    Q_EMIT changed();
    return true;
}

bool BreakpointSet::toggle(const QString &node, Breakpoint::On on)
{
    return set(node, on, !find(node, on));
}

bool BreakpointSet::setEnabled(const QString &node, Breakpoint::On on, bool enabled)
{
    Breakpoint *b = findMutable(node, on);
    if (!b || b->enabled == enabled) return false;
    b->enabled = enabled;
    Q_EMIT changed();
    return true;
}

void BreakpointSet::setAllDisabled(bool disabled)
{
    if (disabled == m_allDisabled) return;
    m_allDisabled = disabled;
    Q_EMIT changed();
}

void BreakpointSet::clear()
{
    if (m_breakpoints.isEmpty() && !m_allDisabled) return;
    m_breakpoints.clear();
    m_allDisabled = false;
    Q_EMIT changed();
}

QString BreakpointSet::sidecarPath(const QString &scriptPath)
{
    return scriptPath + QStringLiteral(".breakpoints");
}

QByteArray BreakpointSet::toJson() const
{
    QJsonArray list;
    for (const Breakpoint &b : m_breakpoints)
        list.append(QJsonObject{{QStringLiteral("node"), b.node},
                                {QStringLiteral("on"), onName(b.on)},
                                {QStringLiteral("enabled"), b.enabled}});
    const QJsonObject root{{QStringLiteral("version"), 1},
                           {QStringLiteral("allDisabled"), m_allDisabled},
                           {QStringLiteral("breakpoints"), list}};
    return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

bool BreakpointSet::read(const QString &path, QString *error)
{
    m_breakpoints.clear();
    m_allDisabled = false;
    auto fail = [&](const QString &why) {
        if (error)
            *error = tr("%1: %2. Its breakpoints are not used; the file is written anew when "
                        "you change a breakpoint.")
                         .arg(QDir::toNativeSeparators(path), why);
        m_breakpoints.clear();
        m_allDisabled = false;
        return false;
    };
    if (!QFileInfo::exists(path)) return true; // no breakpoints yet
    const formats::FileRead f = formats::readFileBounded(path, kMaxBytes);
    if (f.status == formats::FileRead::Status::TooLarge)
        return fail(formats::tooLargeMessage(kMaxBytes));
    if (!f.ok()) return fail(tr("cannot be read (%1)").arg(f.error));
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(f.bytes, &parseError);
    if (parseError.error != QJsonParseError::NoError)
        return fail(tr("%1: %2; a breakpoints file is JSON such as {\"version\": 1, "
                       "\"breakpoints\": [{\"node\": \"task:greet\", \"on\": \"start\"}]}")
                        .arg(lineColumn(f.bytes, parseError.offset), parseError.errorString()));
    if (!doc.isObject() || !doc.object().value(u"breakpoints").isArray())
        return fail(tr("it is not a breakpoints file (an object with a \"breakpoints\" list "
                       "is expected)"));
    const QJsonObject root = doc.object();
    if (const QJsonValue v = root.value(u"version"); !v.isUndefined() && v.toInt(-1) != 1)
        return fail(tr("version %1 is not known (this version of the studio reads version 1)")
                        .arg(v.toVariant().toString()));
    m_allDisabled = root.value(u"allDisabled").toBool(false);
    QStringList bad;
    const QJsonArray list = root.value(u"breakpoints").toArray();
    for (qsizetype i = 0; i < list.size(); ++i) {
        const QJsonObject o = list[i].toObject();
        const QString node = o.value(u"node").toString();
        const auto on = onOf(o.value(u"on").toString());
        if (!list[i].isObject() || node.isEmpty() || !on || !breakpointFits(node, *on)) {
            bad << tr("entry %1").arg(i + 1);
            continue;
        }
        if (find(node, *on)) continue; // written twice: once is enough
        m_breakpoints.append({node, *on, o.value(u"enabled").toBool(true)});
    }
    if (!bad.isEmpty()) {
        if (error)
            *error = tr("%1: %2 left out: each entry needs a \"node\" (\"task:NAME\" or "
                        "\"perception:NAME\") and an \"on\" that fits it (a task: \"start\" or "
                        "\"preempt\"; a perception: \"fire\").")
                         .arg(QDir::toNativeSeparators(path), bad.join(QStringLiteral(", ")));
        return false;
    }
    return true;
}

bool BreakpointSet::write(const QString &path, QString *error) const
{
    if (m_breakpoints.isEmpty() && !m_allDisabled) {
        if (QFileInfo::exists(path) && !QFile::remove(path)) {
            if (error) *error = tr("Could not remove %1.").arg(QDir::toNativeSeparators(path));
            return false;
        }
        return true;
    }
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || f.write(toJson()) < 0 || !f.commit()) {
        if (error)
            *error = tr("Could not write the breakpoints to %1: %2")
                         .arg(QDir::toNativeSeparators(path), f.errorString());
        return false;
    }
    return true;
}

} // namespace mpml3d::studio
